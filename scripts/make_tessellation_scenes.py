#!/usr/bin/env python3
"""Writes scenes/torus_low.gltf and scenes/torus_high.gltf: the same glossy torus, coarsely
(12 x 6 quads, like the source text's low-polygon horse) and finely (128 x 64) tessellated,
under one directional and one point light. docs/LIGHTING.md compares vertex and fragment
shading on them. Deterministic; standard library only.
Usage: scripts/make_tessellation_scenes.py [output folder]
"""

import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from gltf_builder import GltfBuilder  # noqa: E402

MAJOR, MINOR = 1.0, 0.42


def torus(segments, rings):
    positions, normals, indices = [], [], []
    for j in range(rings + 1):
        v = 2 * math.pi * j / rings
        for i in range(segments + 1):
            u = 2 * math.pi * i / segments
            n = (math.cos(v) * math.cos(u), math.sin(v), -math.cos(v) * math.sin(u))
            centre = (MAJOR * math.cos(u), 0.0, -MAJOR * math.sin(u))
            normals.append(n)
            positions.append(tuple(c + MINOR * k for c, k in zip(centre, n)))
    row = segments + 1
    for j in range(rings):
        for i in range(segments):
            a, b, c, d = j * row + i, j * row + i + 1, (j + 1) * row + i, (j + 1) * row + i + 1
            indices += [a, b, d, a, d, c]  # counter-clockwise seen from outside
    return positions, normals, indices


def build(segments, rings, path):
    g = GltfBuilder()
    m = g.material("glossy", (0.75, 0.35, 0.2), {"ks": 0.6, "ns": 40.0})
    g.mesh("torus", *torus(segments, rings), m)
    # The camera looks down at the torus from 35 degrees above, along -z.
    tilt = math.radians(-35) / 2
    g.camera(0.6, 4 / 3, (0.0, 2.2, 3.1), (math.sin(tilt), 0.0, 0.0, math.cos(tilt)))
    g.light({"name": "sun", "type": "directional", "intensity": 0.6},
            rotation=(-0.35, 0.3, 0.0, 0.888))
    g.light({"name": "lamp", "type": "point", "intensity": 3.5, "color": [1.0, 0.95, 0.9]},
            translation=(-1.2, 1.6, 1.4))
    g.write(path, ambient=0.04)


def main():
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parent.parent / "scenes"
    build(12, 6, out / "torus_low.gltf")
    build(128, 64, out / "torus_high.gltf")


if __name__ == "__main__":
    main()
