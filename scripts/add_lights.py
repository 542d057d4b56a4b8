#!/usr/bin/env python3
"""Writes a copy of a .gltf scene with COUNT more punctual lights (KHR_lights_punctual), for
benchmarks and comparisons that need many lights: alternately point and spot lights in a row
above the scene, every third with a finite range (so the direct pass culls it).

    scripts/add_lights.py scenes/default.gltf 3 /tmp/five.gltf    # the default scene's 2 + 3

docs/PERFORMANCE.md uses it for the 5- and 8-light scenes of "Two lights at a time" and
"Punctual lights' shadow rays in pairs". The input must keep its buffers inline (data: URIs) or
next to the output, since their URIs are copied as they are."""
import json
import sys


def add_lights(scene, count):
    extensions = scene.setdefault("extensions", {})
    lights = extensions.setdefault("KHR_lights_punctual", {}).setdefault("lights", [])
    if "KHR_lights_punctual" not in scene.setdefault("extensionsUsed", []):
        scene["extensionsUsed"].append("KHR_lights_punctual")
    nodes = scene.setdefault("nodes", [])
    root = scene["scenes"][scene.get("scene", 0)].setdefault("nodes", [])
    for k in range(count):
        kind = ("point", "spot")[k % 2]
        light = {"name": f"extra{k}", "type": kind, "color": [1.0, 0.5 + 0.1 * k, 0.3], "intensity": 6.0 + k}
        if k % 3 == 0:
            light["range"] = 4.0 + k
        if kind == "spot":
            light["spot"] = {"innerConeAngle": 0.2, "outerConeAngle": 0.6 + 0.05 * k}
        lights.append(light)
        node = {"name": f"extra{k}", "translation": [-3.0 + 1.5 * k, 2.0 + 0.3 * k, 1.0 - 0.5 * k],
                "extensions": {"KHR_lights_punctual": {"light": len(lights) - 1}}}
        if kind == "spot":
            node["rotation"] = [-0.5, 0.0, 0.0, 0.866]  # tilted down towards the scene
        nodes.append(node)
        root.append(len(nodes) - 1)


def main(argv):
    if len(argv) != 4 or not argv[2].isdigit():
        sys.exit("usage: add_lights.py IN.gltf COUNT OUT.gltf")
    with open(argv[1]) as f:
        scene = json.load(f)
    add_lights(scene, int(argv[2]))
    with open(argv[3], "w") as f:
        json.dump(scene, f)


if __name__ == "__main__":
    main(sys.argv)
