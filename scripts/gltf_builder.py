"""A minimal glTF 2.0 writer for clshade's generated scenes (standard library only).

Meshes with POSITION, NORMAL and indices are packed into one buffer, embedded as a base64
data: URI so every file stands alone; the output is deterministic.
"""

import base64
import json
import struct


class GltfBuilder:
    def __init__(self):
        self.doc = {"asset": {"version": "2.0", "generator": "clshade scripts"},
                    "scenes": [{"nodes": []}], "scene": 0, "nodes": [], "meshes": [],
                    "materials": [], "accessors": [], "bufferViews": [], "buffers": []}
        self.blob = bytearray()

    def _view(self, data, target):
        while len(self.blob) % 4:
            self.blob.append(0)
        self.doc["bufferViews"].append({"buffer": 0, "byteOffset": len(self.blob),
                                        "byteLength": len(data), "target": target})
        self.blob += data
        return len(self.doc["bufferViews"]) - 1

    def _accessor(self, view, component, count, kind, lo=None, hi=None):
        a = {"bufferView": view, "componentType": component, "count": count, "type": kind}
        if lo is not None:
            a["min"], a["max"] = lo, hi
        self.doc["accessors"].append(a)
        return len(self.doc["accessors"]) - 1

    def material(self, name, base_colour, extras=None, double_sided=False, texture=None, metallic=0.0,
                 roughness=0.5, metallic_roughness_texture=None, normal_texture=None, normal_scale=1.0,
                 alpha_mode=None, alpha_cutoff=None):
        m = {"name": name, "pbrMetallicRoughness": {"baseColorFactor": list(base_colour) + [1.0],
                                                    "metallicFactor": metallic, "roughnessFactor": roughness}}
        if texture is not None:
            m["pbrMetallicRoughness"]["baseColorTexture"] = {"index": texture}
        if metallic_roughness_texture is not None:
            m["pbrMetallicRoughness"]["metallicRoughnessTexture"] = {"index": metallic_roughness_texture}
        if normal_texture is not None:
            m["normalTexture"] = {"index": normal_texture, "scale": normal_scale}
        if alpha_mode is not None:
            m["alphaMode"] = alpha_mode
        if alpha_cutoff is not None:
            m["alphaCutoff"] = alpha_cutoff
        if extras:
            m["extras"] = extras
        if double_sided:
            m["doubleSided"] = True
        self.doc["materials"].append(m)
        return len(self.doc["materials"]) - 1

    def texture(self, png, wrap_s=10497, wrap_t=10497, mag_filter=9729, min_filter=None):
        """A texture of PNG bytes (embedded as a data: URI) with its own sampler (no minFilter
        unless given: the viewer's choice); its index."""
        self.doc.setdefault("images", []).append(
            {"uri": "data:image/png;base64," + base64.b64encode(png).decode("ascii")})
        sampler = {"wrapS": wrap_s, "wrapT": wrap_t, "magFilter": mag_filter}
        if min_filter is not None:
            sampler["minFilter"] = min_filter
        self.doc.setdefault("samplers", []).append(sampler)
        self.doc.setdefault("textures", []).append(
            {"source": len(self.doc["images"]) - 1, "sampler": len(self.doc["samplers"]) - 1})
        return len(self.doc["textures"]) - 1

    def mesh(self, name, positions, normals, indices, material, texcoords=None):
        pos = b"".join(struct.pack("<3f", *p) for p in positions)
        nrm = b"".join(struct.pack("<3f", *n) for n in normals)
        idx = b"".join(struct.pack("<I", i) for i in indices)
        lo = [min(p[k] for p in positions) for k in range(3)]
        hi = [max(p[k] for p in positions) for k in range(3)]
        p_acc = self._accessor(self._view(pos, 34962), 5126, len(positions), "VEC3", lo, hi)
        n_acc = self._accessor(self._view(nrm, 34962), 5126, len(normals), "VEC3")
        i_acc = self._accessor(self._view(idx, 34963), 5125, len(indices), "SCALAR")
        attributes = {"POSITION": p_acc, "NORMAL": n_acc}
        if texcoords is not None:
            uv = b"".join(struct.pack("<2f", *t) for t in texcoords)
            attributes["TEXCOORD_0"] = self._accessor(self._view(uv, 34962), 5126, len(texcoords), "VEC2")
        self.doc["meshes"].append({"name": name, "primitives": [{
            "attributes": attributes, "indices": i_acc, "material": material}]})
        return self.node({"name": name, "mesh": len(self.doc["meshes"]) - 1})

    def node(self, node):
        self.doc["nodes"].append(node)
        self.doc["scenes"][0]["nodes"].append(len(self.doc["nodes"]) - 1)
        return len(self.doc["nodes"]) - 1

    def light(self, light, translation=None, rotation=None):
        ext = self.doc.setdefault("extensions", {}).setdefault("KHR_lights_punctual", {"lights": []})
        ext["lights"].append(light)
        self.doc.setdefault("extensionsUsed", [])
        if "KHR_lights_punctual" not in self.doc["extensionsUsed"]:
            self.doc["extensionsUsed"].append("KHR_lights_punctual")
        node = {"name": light.get("name", "light"),
                "extensions": {"KHR_lights_punctual": {"light": len(ext["lights"]) - 1}}}
        if translation:
            node["translation"] = list(translation)
        if rotation:
            node["rotation"] = list(rotation)
        return self.node(node)

    def camera(self, yfov, aspect, translation, rotation, znear=0.05):
        self.doc.setdefault("cameras", []).append(
            {"type": "perspective", "perspective": {"yfov": yfov, "aspectRatio": aspect, "znear": znear}})
        return self.node({"name": "camera", "camera": len(self.doc["cameras"]) - 1,
                          "translation": list(translation), "rotation": list(rotation)})

    def write(self, path, ambient=None):
        if ambient is not None:
            self.doc["scenes"][0]["extras"] = {"ambient": ambient}
        self.doc["buffers"] = [{"byteLength": len(self.blob), "uri": "data:application/octet-stream;base64,"
                                + base64.b64encode(bytes(self.blob)).decode("ascii")}]
        with open(path, "w", encoding="utf-8") as f:
            json.dump(self.doc, f, indent=1, sort_keys=True)
            f.write("\n")
