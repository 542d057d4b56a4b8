#!/usr/bin/python3
"""The ratios issues 8 and 12 are judged by, from repeated runs of the two benchmarks.

Each run is one `clshade bench lighting --repeats 9 --json` and one
`clshade bench rays --no-reference --repeats 5`; every ratio is taken within its own run
(kernel over that run's floor, kernel over Embree in the same run), then the runs' medians
are printed beside the goals. Run it on a quiet machine: the host's load moves the kernels
and the floor by different amounts (docs/PERFORMANCE.md, "The judged ratios").

Usage: scripts/judged_ratios.py [--runs 3] [--clshade build/clshade]
"""
import argparse
import json
import statistics
import subprocess
import sys
import tempfile

# (label, goal, how the value compares with it)
LIGHTING = [
    ("Blinn-Phong fragment, 1 light / floor", 2.0, "<="),
    ("Blinn-Phong fragment, 16 lights / floor", 6.0, "<="),
    ("256 ranged lamps, culled / floor", 8.0, "<="),
]
RAYS = [
    ("diffuse bounce", "closest", "incoherent closest hit / Embree 2 threads", 0.8),
    ("diffuse bounce", "any", "incoherent any hit / Embree 2 threads", 0.8),
    ("camera", "closest", "camera closest hit / Embree 2 threads", 1.0),
]


def lighting_run(clshade):
    with tempfile.NamedTemporaryFile(suffix=".json") as out:
        subprocess.run([clshade, "bench", "lighting", "--repeats", "9", "--json", out.name], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        data = json.load(open(out.name))
    floor = data["copy"]["median_ms"]

    def case(lights):
        for c in data["cases"]:
            if (c["model"], c["shading"], c["lights"]) == ("blinn-phong", "fragment", lights):
                return c["kernel"]["median_ms"]
        sys.exit(f"bench lighting reported no blinn-phong fragment case with {lights} lights")

    culled = [c["kernel"]["median_ms"] for c in data["culling"] if c["lights"] == 256 and c["culled"]]
    if not culled:
        sys.exit("bench lighting reported no culled 256-lamp case")
    return floor, [case(1) / floor, case(16) / floor, culled[0] / floor], starved_launches(data)


def starved_launches(data):
    """Timed launches (copies and passes) that kept fewer than half of the device's compute units
    busy, and all of them, as bench lighting counts them: on this 2-core machine, the ones Linux
    ran on one CPU (docs/PERFORMANCE.md, "CPUs busy per launch, and PoCL's workers pinned")."""
    busy = data["busy_cpus"]
    return busy["below_half_the_compute_units"], busy["launches"]


def rays_run(clshade):
    text = subprocess.run([clshade, "bench", "rays", "--no-reference", "--repeats", "5"], check=True,
                          capture_output=True, text=True).stdout
    rows = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 8 and cells[0] == "spheres":
            rows.setdefault((cells[1], cells[2]), []).append((cells[3], float(cells[7])))
    ratios = []
    for rays, query, _, _ in RAYS:
        tracers = rows.get((rays, query), [])
        best = max((rate for name, rate in tracers if name.startswith("kernel")), default=None)
        embree = [rate for name, rate in tracers if name.startswith("embree") and name.endswith("2 threads")]
        if best is None or not embree:
            sys.exit(f"bench rays reported no kernel or two-threaded Embree row for {rays} / {query}")
        ratios.append(best / embree[0])
    return ratios


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--clshade", default="build/clshade")
    args = parser.parse_args()
    floors, lighting, rays, starved = [], [], [], []
    for run in range(args.runs):
        print(f"run {run + 1} of {args.runs} ...", file=sys.stderr, flush=True)
        floor, ratios, launches = lighting_run(args.clshade)
        floors.append(floor)
        lighting.append(ratios)
        starved.append(launches)
        rays.append(rays_run(args.clshade))
    print("| case | per run | median | goal |")
    print("|---|---|---:|---:|")
    print(f"| the floor (ms) | {', '.join(f'{f:.2f}' for f in floors)} | {statistics.median(floors):.2f} | — |")
    for k, (label, goal, sense) in enumerate(LIGHTING):
        values = [r[k] for r in lighting]
        print(f"| {label} | {', '.join(f'{v:.2f}' for v in values)} | {statistics.median(values):.2f} | {sense} {goal} |")
    for k, (_, _, label, goal) in enumerate(RAYS):
        values = [r[k] for r in rays]
        print(f"| {label} | {', '.join(f'{v:.2f}' for v in values)} | {statistics.median(values):.2f} | >= {goal} |")
    print("\nbench lighting launches with fewer than half the device's compute units busy, per run: " +
          ", ".join(f"{n} of {total}" for n, total in starved))


if __name__ == "__main__":
    main()
