#!/usr/bin/env python3
"""Writes scenes/default.gltf, clshade's default scene.

A ground plane and five UV spheres of increasing shininess (Phong exponent 4 to 512, set
through material `extras`, with matching glTF roughness for other viewers), one
directional and one point light (KHR_lights_punctual), a scene-level ambient term
(`extras.ambient`) and a 16:9 perspective camera looking at the spheres from slightly
above. The buffer is embedded as a base64 data: URI so the file stands alone.

Standard library only; the output is deterministic (run it again and diff: no change).
Usage: scripts/make_default_scene.py [output path]
"""

import base64
import json
import math
import struct
import sys
from pathlib import Path

SPHERE_SEGMENTS = 48   # around the equator
SPHERE_RINGS = 24      # pole to pole
SPHERE_RADIUS = 0.5
GROUND_CELLS = 16      # the ground is a grid, so per-vertex shading has vertices to use
GROUND_HALF_X, GROUND_HALF_Z = 4.0, 3.0

# (name, base colour, Phong exponent); specular colour is a neutral grey.
SPHERES = [
    ("red", (0.80, 0.15, 0.10), 4.0),
    ("orange", (0.85, 0.50, 0.10), 16.0),
    ("green", (0.20, 0.70, 0.25), 64.0),
    ("blue", (0.15, 0.35, 0.85), 128.0),
    ("purple", (0.60, 0.25, 0.75), 512.0),
]
SPHERE_KS = 0.5
AMBIENT = 0.05


def r6(x):
    """Rounds for the JSON text (binary data keeps full float precision)."""
    v = round(float(x), 6)
    return 0.0 if v == 0.0 else v


def sphere():
    positions, normals, indices = [], [], []
    for j in range(SPHERE_RINGS + 1):
        theta = math.pi * j / SPHERE_RINGS
        for i in range(SPHERE_SEGMENTS + 1):
            phi = 2.0 * math.pi * i / SPHERE_SEGMENTS
            n = (math.sin(theta) * math.cos(phi), math.cos(theta),
                 -math.sin(theta) * math.sin(phi))
            normals.append(n)
            positions.append(tuple(SPHERE_RADIUS * c for c in n))
    row = SPHERE_SEGMENTS + 1
    for j in range(SPHERE_RINGS):
        for i in range(SPHERE_SEGMENTS):
            a, b = j * row + i, j * row + i + 1
            c, d = (j + 1) * row + i, (j + 1) * row + i + 1
            # Counter-clockwise seen from outside; the pole rows need one triangle only.
            if j != 0:
                indices += [a, c, b]
            if j != SPHERE_RINGS - 1:
                indices += [b, c, d]
    return positions, normals, indices


def ground():
    positions, normals, indices = [], [], []
    n = GROUND_CELLS
    for j in range(n + 1):
        z = -GROUND_HALF_Z + 2.0 * GROUND_HALF_Z * j / n
        for i in range(n + 1):
            x = -GROUND_HALF_X + 2.0 * GROUND_HALF_X * i / n
            positions.append((x, 0.0, z))
            normals.append((0.0, 1.0, 0.0))
    for j in range(n):
        for i in range(n):
            a, b = j * (n + 1) + i, j * (n + 1) + i + 1
            c, d = (j + 1) * (n + 1) + i, (j + 1) * (n + 1) + i + 1
            indices += [a, c, b, b, c, d]   # counter-clockwise seen from +y
    return positions, normals, indices


def quat_from_to(a, b):
    """Unit quaternion (x, y, z, w) rotating unit vector a onto unit vector b."""
    cx = a[1] * b[2] - a[2] * b[1]
    cy = a[2] * b[0] - a[0] * b[2]
    cz = a[0] * b[1] - a[1] * b[0]
    w = 1.0 + sum(p * q for p, q in zip(a, b))
    n = math.sqrt(cx * cx + cy * cy + cz * cz + w * w)
    return [cx / n, cy / n, cz / n, w / n]


def normalize(v):
    n = math.sqrt(sum(c * c for c in v))
    return tuple(c / n for c in v)


def roughness_for(ns):
    """Inverse of the loader's ns = 2/alpha^2 - 2 with alpha = roughness^2."""
    return (2.0 / (ns + 2.0)) ** 0.25


class Blob:
    def __init__(self):
        self.data = bytearray()
        self.views = []
        self.accessors = []

    def add(self, fmt, items, components, component_type, gltf_type, target, minmax=False):
        while len(self.data) % 4:
            self.data.append(0)
        offset = len(self.data)
        for item in items:
            self.data += struct.pack("<" + fmt * components,
                                     *(item if components > 1 else (item,)))
        self.views.append({"buffer": 0, "byteOffset": offset,
                           "byteLength": len(self.data) - offset, "target": target})
        acc = {"bufferView": len(self.views) - 1, "componentType": component_type,
               "count": len(items), "type": gltf_type}
        if minmax:
            acc["min"] = [r6(min(p[k] for p in items)) for k in range(components)]
            acc["max"] = [r6(max(p[k] for p in items)) for k in range(components)]
        self.accessors.append(acc)
        return len(self.accessors) - 1

    def mesh_accessors(self, positions, normals, indices):
        return (self.add("f", positions, 3, 5126, "VEC3", 34962, minmax=True),
                self.add("f", normals, 3, 5126, "VEC3", 34962),
                self.add("H", indices, 1, 5123, "SCALAR", 34963))


def build():
    blob = Blob()
    g_pos, g_nrm, g_idx = blob.mesh_accessors(*ground())
    s_pos, s_nrm, s_idx = blob.mesh_accessors(*sphere())

    materials = [{
        "name": "ground",
        "pbrMetallicRoughness": {"baseColorFactor": [0.6, 0.6, 0.6, 1.0],
                                 "metallicFactor": 0.0, "roughnessFactor": 1.0},
        "extras": {"ks": 0.0, "ns": 1.0},
    }]
    meshes = [{"name": "ground", "primitives": [{
        "attributes": {"POSITION": g_pos, "NORMAL": g_nrm}, "indices": g_idx, "material": 0}]}]
    nodes = [{"name": "ground", "mesh": 0}]
    for k, (name, kd, ns) in enumerate(SPHERES):
        materials.append({
            "name": name,
            "pbrMetallicRoughness": {"baseColorFactor": [kd[0], kd[1], kd[2], 1.0],
                                     "metallicFactor": 0.0,
                                     "roughnessFactor": r6(roughness_for(ns))},
            "extras": {"ks": [SPHERE_KS] * 3, "ns": ns},
        })
        # Five meshes share one sphere's accessors; only the material differs.
        meshes.append({"name": "sphere_" + name, "primitives": [{
            "attributes": {"POSITION": s_pos, "NORMAL": s_nrm}, "indices": s_idx,
            "material": k + 1}]})
        x = -2.4 + 1.2 * k
        nodes.append({"name": "sphere_" + name, "mesh": k + 1,
                      "translation": [r6(x), SPHERE_RADIUS, 0.0]})

    sun_dir = normalize((0.4, -1.0, -0.6))
    nodes.append({"name": "sun", "rotation": [r6(c) for c in quat_from_to((0, 0, -1), sun_dir)],
                  "extensions": {"KHR_lights_punctual": {"light": 0}}})
    nodes.append({"name": "lamp", "translation": [-2.0, 4.0, 4.0],
                  "extensions": {"KHR_lights_punctual": {"light": 1}}})
    # Camera at (0, 2.2, 6.5) looking at (0, 0.4, 0): a pitch about x.
    eye, target = (0.0, 2.2, 6.5), (0.0, 0.4, 0.0)
    pitch = math.atan2(eye[1] - target[1], eye[2] - target[2])
    nodes.append({"name": "camera", "camera": 0, "translation": list(eye),
                  "rotation": [r6(-math.sin(pitch / 2)), 0.0, 0.0, r6(math.cos(pitch / 2))]})

    uri = "data:application/octet-stream;base64," + base64.b64encode(bytes(blob.data)).decode()
    return {
        "asset": {"version": "2.0", "generator": "clshade scripts/make_default_scene.py"},
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": {"KHR_lights_punctual": {"lights": [
            {"name": "sun", "type": "directional", "color": [1.0, 0.96, 0.9], "intensity": 0.55},
            {"name": "lamp", "type": "point", "color": [1.0, 1.0, 1.0], "intensity": 14.0},
        ]}},
        "scene": 0,
        "scenes": [{"name": "default", "nodes": list(range(len(nodes))),
                    "extras": {"ambient": AMBIENT}}],
        "nodes": nodes,
        "cameras": [{"name": "camera", "type": "perspective", "perspective": {
            "yfov": 0.7, "aspectRatio": r6(16.0 / 9.0), "znear": 0.1, "zfar": 100.0}}],
        "meshes": meshes,
        "materials": materials,
        "accessors": blob.accessors,
        "bufferViews": blob.views,
        "buffers": [{"byteLength": len(blob.data), "uri": uri}],
    }


def main():
    root = Path(__file__).resolve().parent.parent
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else root / "scenes" / "default.gltf"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(build(), indent=1) + "\n")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
