#!/usr/bin/env python3
"""Writes scenes/textured.gltf: base colour textures, one per sampler setting clshade reads. A
ground plane with a checkerboard repeated eight times (NEAREST), a back wall with a colour
gradient clamped to its edges (LINEAR), and a sphere with stripes mirrored at each repeat
whose metallic-roughness texture makes each stripe its own surface (a rough dielectric, a
glossy metal, a satin metal, a glossy dielectric); a point and a directional light and a
camera. The PNGs are embedded as data: URIs. Deterministic; standard library only.
Usage: scripts/make_textured_scene.py [output path]
"""

import math
import struct
import sys
import zlib
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from gltf_builder import GltfBuilder  # noqa: E402

REPEAT, CLAMP, MIRROR = 10497, 33071, 33648
NEAREST, LINEAR = 9728, 9729


def png(width, height, pixel):
    """An 8-bit PNG; pixel(x, y) gives (r, g, b) or (r, g, b, a) in 0..255 (RGB or RGBA; every
    pixel the same kind), y = 0 the top row."""
    rows = b"".join(b"\0" + bytes(c for x in range(width) for c in pixel(x, y)) for y in range(height))
    colour_type = 6 if len(pixel(0, 0)) == 4 else 2

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    header = struct.pack(">IIBBBBB", width, height, 8, colour_type, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b"")


def checker(x, y):
    return (230, 230, 220) if (x + y) % 2 == 0 else (40, 60, 90)


def gradient(x, y):
    return (255 * x // 15, 255 * y // 15, 255 - 255 * x // 15)


def stripes(x, y):
    return [(220, 60, 40), (240, 200, 60), (40, 120, 200), (250, 250, 250)][x]


def finishes(x, y):
    """Per stripe (G roughness, B metallic; R unused): rough dielectric, glossy metal, satin
    metal, glossy dielectric. (In the direct pass a metal shows only its highlights: it has no
    diffuse lobe, and no reflections without path tracing.)"""
    return [(0, 230, 0), (0, 100, 255), (0, 160, 255), (0, 70, 0)][x]


def quad(corner, u, v, uv_scale):
    p = [corner, add(corner, u), add(add(corner, u), v), add(corner, v)]
    n = normalise(cross(u, v))
    uv = [(0, uv_scale[1]), (uv_scale[0], uv_scale[1]), (uv_scale[0], 0), (0, 0)]
    return p, [n] * 4, [0, 1, 2, 0, 2, 3], uv


def sphere(centre, radius, segments=64, rings=32):
    positions, normals, texcoords, indices = [], [], [], []
    for r in range(rings + 1):
        theta = math.pi * r / rings
        for s in range(segments + 1):
            phi = 2 * math.pi * s / segments
            n = (math.sin(theta) * math.cos(phi), math.cos(theta), math.sin(theta) * math.sin(phi))
            positions.append(add(centre, tuple(radius * c for c in n)))
            normals.append(n)
            texcoords.append((3.0 * s / segments, r / rings))  # the stripes three times around
    for r in range(rings):
        for s in range(segments):
            a, b = r * (segments + 1) + s, (r + 1) * (segments + 1) + s
            indices += [a, a + 1, b, a + 1, b + 1, b]
    return positions, normals, indices, texcoords


def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def normalise(a):
    length = math.sqrt(sum(x * x for x in a))
    return tuple(x / length for x in a)


def main():
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parent.parent / "scenes/textured.gltf"
    g = GltfBuilder()
    board = g.texture(png(2, 2, checker), REPEAT, REPEAT, NEAREST)
    ramp = g.texture(png(16, 16, gradient), CLAMP, CLAMP, LINEAR)
    bands = g.texture(png(4, 1, stripes), MIRROR, REPEAT, LINEAR)
    # The same sampler as the stripes (nearest here, so that each stripe keeps one finish).
    finish = g.texture(png(4, 1, finishes), MIRROR, REPEAT, NEAREST)
    ground = g.material("checkerboard", (1, 1, 1), texture=board, roughness=0.8)
    wall = g.material("gradient", (1, 1, 1), texture=ramp, roughness=0.9)
    ball = g.material("striped metals and dielectrics", (1, 1, 1), texture=bands, metallic=1.0, roughness=1.0,
                      metallic_roughness_texture=finish)
    p, n, i, uv = quad((-4, 0, 3), (8, 0, 0), (0, 0, -8), (8, 8))
    g.mesh("ground", p, n, i, ground, uv)
    # The gradient runs from u = -0.25 to 1.25: clamped, its edge colours fill the ends.
    p, n, i, uv = quad((-4, 0, -5), (8, 0, 0), (0, 4, 0), (1, 1))
    g.mesh("wall", p, n, i, wall, [(-0.25 + 1.5 * u, v) for u, v in uv])
    p, n, i, uv = sphere((0, 1.2, -0.5), 1.2)
    g.mesh("sphere", p, n, i, ball, uv)
    g.light({"name": "lamp", "type": "point", "color": [1, 0.95, 0.85], "intensity": 60}, translation=(2.5, 4.5, 3))
    sun = (-0.2705981, 0.6532815, 0.2705981, 0.6532815)  # a light travelling down and along -x
    g.light({"name": "sun", "type": "directional", "color": [0.8, 0.85, 1], "intensity": 1.5}, rotation=sun)
    # Looking from +z, a little above, down at the sphere (rotation about x by -0.2 rad).
    g.camera(0.75, 16 / 9, (0, 2.2, 6.5), (-0.0998334, 0, 0, 0.9950042))
    g.write(out, ambient=[0.05, 0.05, 0.06])


if __name__ == "__main__":
    main()
