#!/usr/bin/env python3
"""Writes scenes/cornell.gltf: the Cornell box (Goral et al. 1984; the measured geometry of the
Cornell Program of Computer Graphics, in metres, mirrored into glTF's right-handed frame with
the camera looking down -z): white floor, ceiling and back wall, red left and green right
walls, a short and a tall block, and an area light under the ceiling (emissive, KHR_materials_
emissive_strength). Diffuse materials only. Deterministic; standard library only.
Usage: scripts/make_cornell.py [output path]
"""

import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from gltf_builder import GltfBuilder  # noqa: E402

S = 5.55  # box size, metres


def quad(a, b, c, d):
    """Two triangles, counter-clockwise as given (a, b, c, d around the quad)."""
    n = cross(sub(b, a), sub(d, a))
    length = math.sqrt(sum(x * x for x in n))
    n = tuple(x / length for x in n)
    return [a, b, c, d], [n] * 4, [0, 1, 2, 0, 2, 3]


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def merge(parts):
    positions, normals, indices = [], [], []
    for p, n, i in parts:
        base = len(positions)
        positions += p
        normals += n
        indices += [base + k for k in i]
    return positions, normals, indices


def block(cx, cz, size, height, angle):
    """A box standing on the floor, rotated by `angle` about y: four sides and the top."""
    c, s = math.cos(angle), math.sin(angle)
    h = size / 2
    corners = [(cx + c * x - s * z, cz + s * x + c * z) for x, z in ((-h, -h), (h, -h), (h, h), (-h, h))]
    top = [(x, height, z) for x, z in corners]
    bottom = [(x, 0.0, z) for x, z in corners]
    parts = [quad(top[3], top[2], top[1], top[0])]  # facing up
    for i in range(4):
        j = (i + 1) % 4
        parts.append(quad(bottom[i], bottom[j], top[j], top[i]))
    # Outward winding: the sides above go around counter-clockwise seen from outside only if
    # the corners run clockwise seen from above; flip every face that points inward.
    fixed = []
    centre = (cx, height / 2, cz)
    for p, n, i in parts:
        mid = tuple(sum(v[k] for v in p) / 4 for k in range(3))
        if sum(a * b for a, b in zip(n[0], sub(mid, centre))) < 0:
            p = [p[0], p[3], p[2], p[1]]
            n = [tuple(-x for x in n[0])] * 4
        fixed.append((p, n, i))
    return merge(fixed)


def main():
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parent.parent / "scenes" / "cornell.gltf"
    g = GltfBuilder()
    white = g.material("white", (0.73, 0.73, 0.73), {"ks": 0.0})
    red = g.material("red", (0.63, 0.065, 0.05), {"ks": 0.0})
    green = g.material("green", (0.14, 0.45, 0.09), {"ks": 0.0})
    light = g.material("light", (0.78, 0.78, 0.78), {"ks": 0.0})
    g.doc["materials"][light]["emissiveFactor"] = [1.0, 0.706, 0.235]
    g.doc["materials"][light]["extensions"] = {"KHR_materials_emissive_strength": {"emissiveStrength": 17.0}}
    g.doc.setdefault("extensionsUsed", []).append("KHR_materials_emissive_strength")
    # Walls face into the box.
    g.mesh("floor", *quad((0, 0, S), (S, 0, S), (S, 0, 0), (0, 0, 0)), white)
    g.mesh("ceiling", *quad((0, S, 0), (S, S, 0), (S, S, S), (0, S, S)), white)
    g.mesh("back", *quad((0, 0, 0), (S, 0, 0), (S, S, 0), (0, S, 0)), white)
    g.mesh("left", *quad((0, 0, S), (0, 0, 0), (0, S, 0), (0, S, S)), red)
    g.mesh("right", *quad((S, 0, 0), (S, 0, S), (S, S, S), (S, S, 0)), green)
    y = S - 0.01
    g.mesh("light", *quad((2.13, y, 2.23), (3.43, y, 2.23), (3.43, y, 3.28), (2.13, y, 3.28)), light)
    g.mesh("short_block", *block(3.70, 3.86, 1.65, 1.65, math.radians(-17)), white)
    g.mesh("tall_block", *block(1.87, 2.04, 1.65, 3.30, math.radians(17)), white)
    g.camera(math.radians(39.3), 1.0, (2.78, 2.73, S + 8.0), (0.0, 0.0, 0.0, 1.0))
    g.write(out)


if __name__ == "__main__":
    main()
