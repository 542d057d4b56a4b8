#!/usr/bin/python3
"""Plots the JSON of `clshade bench lighting --json FILE` into one PNG:

  left:  Mpixel/s (log scale) of every model x light count, fragment and vertex shading,
         beside the copy kernel (the bandwidth floor) and the double-precision reference
         measured in the same run;
  right: time against error (max relative and RMSE) of the specular power's forms and of
         fast math, for blinn-phong with 4 lights.

Or the JSON of `clshade bench convergence --json FILE` (one or more files, one panel each):
RMSE against the truth versus wall-clock seconds, log-log, per sampler and sampling mode,
with the target RMSEs as horizontal lines.

Usage: /usr/bin/python3 scripts/plot_bench.py bench.json docs/images/bench_lighting.png
       /usr/bin/python3 scripts/plot_bench.py cornell.json glossy.json docs/images/convergence.png
(Debian's python3-matplotlib; a pyenv python3 may not have it.)
"""
import argparse
import json
import sys

import matplotlib

matplotlib.use("Agg")  # no display on build machines
import matplotlib.pyplot as plt  # noqa: E402

MODELS = ["lambert", "phong", "blinn-phong"]


def find(cases, model, shading, lights):
    for c in cases:
        if c["model"] == model and c["shading"] == shading and c["lights"] == lights:
            return c
    return None


def throughput_panel(ax, data):
    cases = data["cases"]
    light_counts = sorted({c["lights"] for c in cases})
    groups = [(m, n) for n in light_counts for m in MODELS]
    series = [
        ("copy as the pass (floor)", "#999999", lambda c: c["copy"]["mpixels_per_s"]),
        ("fragment", "#1f77b4", lambda c: c["kernel"]["mpixels_per_s"]),
        ("vertex", "#ff7f0e", None),
        ("reference (fp64, fragment)", "#2ca02c", lambda c: c["reference"]["mpixels_per_s"]),
    ]
    width = 0.2
    for k, (label, colour, value) in enumerate(series):
        heights = []
        for model, lights in groups:
            if label == "vertex":
                c = find(cases, model, "vertex", lights)
                heights.append(c["kernel"]["mpixels_per_s"] if c else 0)
            else:
                c = find(cases, model, "fragment", lights)
                heights.append(value(c) if c and (label != "reference (fp64, fragment)" or "reference" in c) else 0)
        xs = [g + (k - 1.5) * width for g in range(len(groups))]
        ax.bar(xs, heights, width, label=label, color=colour)
    fresh = data["copy_new_image"]["mpixels_per_s"]
    ax.axhline(fresh, color="#555555", linestyle="--", linewidth=1, label="copy into a new image each time")
    ax.set_xticks(range(len(groups)))
    ax.set_xticklabels([f"{m}\n{n} light{'s' if n != 1 else ''}" for m, n in groups], fontsize=7)
    ax.set_yscale("log")
    ax.set_ylabel("Mpixel/s over covered pixels (log)")
    ax.set_title(f"Direct lighting, {data['width']}x{data['height']}, median of {data['repeats']}", fontsize=10)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=5, frameon=False)
    ax.grid(axis="y", which="both", alpha=0.3)


def power_panel(ax, data):
    forms = data.get("power_forms", [])
    if not forms:
        ax.set_visible(False)
        return
    markers = {"max_relative": ("o", "max relative error"), "rmse": ("s", "RMSE")}
    for key, (marker, label) in markers.items():
        xs = [f["kernel"]["median_ms"] for f in forms]
        ys = [f["error"][key] if f["error"][key] is not None else float("nan") for f in forms]
        ax.scatter(xs, ys, marker=marker, label=label)
        if key != "max_relative":
            continue  # one label per form: its RMSE point sits straight below
        # Forms of about the same time and error would overlap: alternate above and below.
        for k, (f, x, y) in enumerate(zip(forms, xs, ys)):
            name = f["power"] + (" fast-math" if f["accuracy"] == "fast-math" else "")
            ax.annotate(name, (x, y), fontsize=7, xytext=(5, 5 if k % 2 == 0 and f["accuracy"] != "fast-math" else -11), textcoords="offset points")
    ax.set_yscale("log")
    ax.set_xlabel("kernel time, ms (median)")
    ax.set_ylabel("error against the fp64 reference (log)")
    ax.set_title(f"Power forms: blinn-phong, {forms[0]['lights']} lights", fontsize=10)
    ax.legend(fontsize=7)
    ax.grid(which="both", alpha=0.3)


STYLES = {("independent", False): ("#999999", "-"), ("independent", True): ("#999999", "--"),
          ("sobol", False): ("#1f77b4", "-"), ("sobol", True): ("#1f77b4", "--")}


def convergence_panel(ax, data):
    for mode in data["modes"]:
        curve = [c for c in mode["curve"] if c["rmse"] > 0]
        colour, line = STYLES[(mode["sampler"], mode["adaptive"])]
        label = f"{mode['sampler']}, {'adaptive' if mode['adaptive'] else 'uniform'}"
        ax.plot([c["seconds"] for c in curve], [c["rmse"] for c in curve], line, color=colour, label=label)
    for target in data["targets"]:
        ax.axhline(target, color="#d62728", linewidth=0.8, alpha=0.6)
        ax.annotate(f"RMSE {target}", (ax.get_xlim()[0], target), fontsize=7, color="#d62728",
                    xytext=(3, 2), textcoords="offset points")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall-clock seconds")
    ax.set_ylabel("RMSE against the truth")
    scene = data["modes"][0]["scene"] if data["modes"] else "?"
    ax.set_title(f"{scene}, {data['width']}x{data['height']}, {data['bounces']} bounces, "
                 f"adaptive threshold {data['noise_threshold']}", fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(which="both", alpha=0.3)


def plot_convergence(files, png):
    panels = []
    for name in files:
        with open(name) as f:
            panels.append(json.load(f))
        if panels[-1].get("benchmark") != "convergence":
            sys.exit(f"{name}: not a `clshade bench convergence` result")
    fig, axes = plt.subplots(1, len(panels), figsize=(6.5 * len(panels), 4.8), squeeze=False)
    for ax, data in zip(axes[0], panels):
        convergence_panel(ax, data)
    fig.suptitle(panels[0]["device"], fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=80)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("json", nargs="+", help="output of clshade bench lighting --json (or convergence)")
    parser.add_argument("png", help="image to write")
    args = parser.parse_args()
    with open(args.json[0]) as f:
        data = json.load(f)
    if data.get("benchmark") == "convergence":
        plot_convergence(args.json, args.png)
        return
    if data.get("benchmark") != "lighting" or len(args.json) != 1:
        sys.exit(f"{args.json[0]}: not one `clshade bench lighting` result")
    fig, (left, right) = plt.subplots(1, 2, figsize=(13, 5.0), gridspec_kw={"width_ratios": [2.2, 1]})
    throughput_panel(left, data)
    power_panel(right, data)
    fig.suptitle(data["device"], fontsize=8)
    fig.tight_layout()
    fig.savefig(args.png, dpi=80)


if __name__ == "__main__":
    main()
