#!/usr/bin/env python3
"""A scene for normal textures (docs/images/normal_textures.png): a wall and a sphere under a
normal map of round studs in rows (each stud a dome: its normal leans away from its centre),
lit by a point light from the upper left at a grazing angle, so that each stud is bright on
the light's side and dark on the other. Writes DIR/studs.gltf (with the normal map) and
DIR/plain.gltf (the same without it). The tangents are not in the file: clshade generates them.
Usage: scripts/make_normal_map_scene.py DIR
"""

import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from gltf_builder import GltfBuilder  # noqa: E402
from make_textured_scene import png, quad, sphere  # noqa: E402

CELL, RADIUS, HEIGHT = 16, 6.5, 1.6  # texels per stud, stud radius in texels, dome steepness


def studs(x, y):
    """The tangent-space normal of a dome at the centre of each 16 x 16 cell, encoded as glTF
    does ((n + 1) / 2 in 0..255; +x right, +y up the image, rows run down)."""
    dx = (x % CELL) + 0.5 - CELL / 2
    dy = (y % CELL) + 0.5 - CELL / 2
    r = math.hypot(dx, dy) / RADIUS
    if r >= 1.0:
        n = (0.0, 0.0, 1.0)
    else:
        slope = HEIGHT * r / math.sqrt(1.0 - 0.75 * r * r)  # steeper towards the rim
        n = (slope * dx / (r * RADIUS + 1e-9), -slope * dy / (r * RADIUS + 1e-9), 1.0)
    length = math.sqrt(sum(c * c for c in n))
    return tuple(int(round(255 * (c / length + 1) / 2)) for c in n)


def scene(path, with_map):
    g = GltfBuilder()
    bumps = g.texture(png(64, 64, studs)) if with_map else None
    wall = g.material("wall", (0.75, 0.55, 0.4), roughness=0.6, normal_texture=bumps)
    ball = g.material("ball", (0.35, 0.5, 0.8), roughness=0.35, normal_texture=bumps, normal_scale=0.8)
    p, n, i, uv = quad((-3, -1.5, 0), (6, 0, 0), (0, 3, 0), (6, 3))
    g.mesh("wall", p, n, i, wall, uv)
    p, n, i, uv = sphere((1.6, 0, 1.2), 0.9)
    g.mesh("ball", p, n, i, ball, uv)
    g.light({"name": "lamp", "type": "point", "color": [1, 0.95, 0.85], "intensity": 30}, translation=(-4, 2.5, 1.2))
    g.camera(0.8, 16 / 9, (0, 0, 5.5), (0, 0, 0, 1))
    g.write(path, ambient=[0.04, 0.04, 0.05])


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = Path(sys.argv[1])
    scene(out / "studs.gltf", True)
    scene(out / "plain.gltf", False)


if __name__ == "__main__":
    main()
