#!/usr/bin/env python3
"""A scene for alpha masks (docs/images/alpha_mask.png): a double-sided fence board whose base
colour texture has round holes of alpha 0 (alphaMode MASK, cutoff 0.5), standing on a ground,
lit from behind and above by a point light: the holes show the ground behind the board, and
the light passes them, so the board's shadow on the ground in front has the holes too (shadow
rays and paths test the texture's alpha as the rasteriser does). Writes DIR/fence.gltf.
Usage: scripts/make_alpha_mask_scene.py DIR
"""

import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from gltf_builder import GltfBuilder  # noqa: E402
from make_textured_scene import checker, png, quad  # noqa: E402

CELL, RADIUS = 16, 5.5  # texels per hole, hole radius in texels


def board(x, y):
    """Wood-coloured grain with a round hole (alpha 0) in each 16 x 16 cell."""
    dx = (x % CELL) + 0.5 - CELL / 2
    dy = (y % CELL) + 0.5 - CELL / 2
    grain = 20 * math.sin(0.9 * y + 0.3 * math.sin(0.4 * x))
    alpha = 0 if math.hypot(dx, dy) < RADIUS else 255
    return (int(170 + grain), int(115 + grain * 0.6), int(60 + grain * 0.3), alpha)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = Path(sys.argv[1])
    g = GltfBuilder()
    wood = g.material("board", (1, 1, 1), roughness=0.7, double_sided=True, texture=g.texture(png(64, 48, board)),
                      alpha_mode="MASK", alpha_cutoff=0.5)
    tiles = g.material("ground", (1, 1, 1), roughness=0.9, texture=g.texture(png(2, 2, checker), mag_filter=9728))
    p, n, i, uv = quad((-4, 0, 4), (8, 0, 0), (0, 0, -7), (8, 7))
    g.mesh("ground", p, n, i, tiles, uv)
    p, n, i, uv = quad((-2, 0.2, 0), (4, 0, 0), (0, 3, 0), (1, 1))
    g.mesh("board", p, n, i, wood, uv)
    g.light({"name": "lamp", "type": "point", "color": [1, 0.95, 0.85], "intensity": 120}, translation=(0.6, 6.5, -2.5))
    pitch = math.radians(-18)
    g.camera(0.9, 16 / 9, (0, 2.4, 7), (math.sin(pitch / 2), 0, 0, math.cos(pitch / 2)))
    g.write(out / "fence.gltf", ambient=[0.05, 0.05, 0.06])


if __name__ == "__main__":
    main()
