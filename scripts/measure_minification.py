#!/usr/bin/env python3
"""Measures what mip-mapping buys in the direct pass (docs/PERFORMANCE.md, "Minification"):
a ground plane to the horizon under a fine checkerboard (a 256 x 256 texture of 2 x 2-texel
squares, repeated 40 times), rendered with one and with 16 samples per pixel (--aa), trilinear
(minFilter LINEAR_MIPMAP_LINEAR) and without mip levels (minFilter LINEAR), each compared with the same
scene without mip levels at --aa 256 (the pixel's box-filtered average of the finest level:
what a minification filter approximates). Prints `clshade compare`'s figures and the kernel
times. Usage: scripts/measure_minification.py [path to clshade] [width height]
       scripts/measure_minification.py --scenes DIR   (writes DIR/mip.gltf and DIR/flat.gltf only)
"""

import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from gltf_builder import GltfBuilder  # noqa: E402
from make_textured_scene import png, quad  # noqa: E402

LINEAR, LINEAR_MIPMAP_LINEAR = 9729, 9987


def checker(x, y):
    return (235, 235, 225) if (x // 2 + y // 2) % 2 == 0 else (30, 50, 80)


def scene(path, min_filter):
    g = GltfBuilder()
    board = g.texture(png(256, 256, checker), 10497, 10497, LINEAR, min_filter)
    ground = g.material("checkerboard", (1, 1, 1), texture=board, roughness=0.9)
    p, n, i, uv = quad((-100, 0, 10), (200, 0, 0), (0, 0, -200), (40, 40))
    g.mesh("ground", p, n, i, ground, uv)
    sun = (-0.2705981, 0.6532815, 0.2705981, 0.6532815)
    g.light({"name": "sun", "type": "directional", "color": [1, 1, 1], "intensity": 2}, rotation=sun)
    # 1.5 above the ground, looking down by 0.15 rad: the horizon a little above the middle.
    g.camera(0.8, 16 / 9, (0, 1.5, 6), (-0.0749297, 0, 0, 0.9971888))
    g.write(path, ambient=[0.1, 0.1, 0.1])


def run(cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True)


def main():
    if len(sys.argv) == 3 and sys.argv[1] == "--scenes":
        scene(Path(sys.argv[2]) / "mip.gltf", LINEAR_MIPMAP_LINEAR)
        scene(Path(sys.argv[2]) / "flat.gltf", LINEAR)
        return
    clshade = sys.argv[1] if len(sys.argv) > 1 else str(Path(__file__).resolve().parent.parent / "build/clshade")
    width, height = (sys.argv[2], sys.argv[3]) if len(sys.argv) > 3 else ("480", "270")
    with tempfile.TemporaryDirectory() as d:
        d = Path(d)
        scene(d / "mip.gltf", LINEAR_MIPMAP_LINEAR)
        scene(d / "flat.gltf", LINEAR)
        size = ["--width", width, "--height", height]
        run([clshade, "render", str(d / "flat.gltf"), *size, "--aa", "256", "-o", str(d / "truth.exr")])
        for aa in ("1", "16"):
            for name in ("mip", "flat"):
                image = d / f"{name}_{aa}.exr"
                out = run([clshade, "render", str(d / f"{name}.gltf"), *size, "--aa", aa, "-o", str(image)])
                kernel = [s for s in (out.stdout + out.stderr).replace("\n", ", ").split(", ") if s.startswith("kernel")]
                label = "trilinear (mip levels)" if name == "mip" else "bilinear, finest level only"
                print(f"## --aa {aa}, {label}: {kernel[0] if kernel else ''}")
                print(run([clshade, "compare", str(image), str(d / "truth.exr")]).stdout)


if __name__ == "__main__":
    main()
