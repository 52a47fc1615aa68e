#!/usr/bin/env python3
"""Does the compressibility's diameter effect come from the zero of piston
travel? For every run of run.sh, the curve C(σ_k) = 100·(z0 − z̄_k)/z0 [%]
recomputed from the compression stage's series with other zeros z0: the
piston height where σ first reaches f × the first step (f = 0.1 is the
default `compress.contact_fraction`;
checked against the run's own `initial_bed_height_m`), and the rim (`initial_height = "rim"`).
z̄_k is the run's own hold mean of each step (H − travel_k).

Usage: python3 validation/thesis-none/compress-zero/analyse.py OUT
OUT holds dD-sS/ as run.sh leaves them (any run directory of a
compression test named so will do). Prints Markdown tables: the first step
and the top step per run and zero, the seed SD at the top step, and, with
runs at both 100 and 300 µm, the d half-effect (mean over seeds at 300 µm
minus at 100 µm, halved) of each.
"""
import glob, json, math, os, re, statistics, sys

FRACTIONS = [0.1, 0.3, 0.5, 1.0]


def series(path):
    with open(path) as f:
        header = f.readline().lstrip("#").split()
        rows = [dict(zip(header, map(float, line.split()))) for line in f if line.strip() and not line.startswith("#")]
    return rows


def curves(run_dir, fractions=FRACTIONS, own_fraction=0.1):
    """The run's responses and its compressibility curve [%] per zero:
    {"f=F": [C(σ_1), …], "rim": […]}, a zero the series never reaches left
    out. Exits when `own_fraction` (the `compress.contact_fraction` the run
    was made with: 0.1, the default, for every run here)
    does not give the run's own zero."""
    r = json.load(open(os.path.join(run_dir, "responses.json")))
    c = r["details"]["compress"]["curve"]
    g = r["details"]["geometry"]
    area = math.pi * g["tool_radius_m"] ** 2
    rows = series(os.path.join(run_dir, "compress", "series.txt"))
    target1 = rows[0]["target_pa"]
    h = c["initial_bed_height_m"]
    zbar = [h - p["travel_m"] for p in c["points"]]
    def zero(f):
        return next((row["z"] for row in rows if abs(row["fz"]) / area >= f * target1), None)

    own = zero(own_fraction)
    if own is None or abs(own - h) > 1e-12:
        sys.exit(f"{run_dir}: f = {own_fraction} gives z0 = {own}, the run's initial_bed_height_m is {h}: the recomputation does not reproduce the tool")
    zeros = {f"f={f:g}": zero(f) for f in fractions}
    zeros["rim"] = g["vessel_height_m"]
    return r, {k: [100 * (z0 - z) / z0 for z in zbar] for k, z0 in zeros.items() if z0 is not None}


def main(out):
    runs = []
    for d in sorted(glob.glob(os.path.join(out, "*-s*"))):
        m = re.search(r"([^/]+)-s(\d+)$", d)
        if not os.path.isdir(d) or not m:
            continue
        # dD-sS: diameter D µm (run.sh); any other NAME-sS groups by NAME.
        name, seed = m.group(1), int(m.group(2))
        dia = int(name[1:]) if re.fullmatch(r"d\d+", name) else name
        r, c = curves(d)
        runs.append({"d": dia, "seed": seed, "particles": r["details"]["bed"]["particles"], "curves": c})
    report(runs)


def report(runs):
    keys = list(runs[0]["curves"])
    print(f"{len(runs)} runs (the first and the top step of each as its curve has them)\n")
    print("| run | particles | " + " | ".join(f"{k}: first, top [%]" for k in keys) + " |")
    print("|---|---|" + "---|" * len(keys))
    for r in runs:
        label = f"d {r['d']} µm" if isinstance(r["d"], int) else r["d"]
        print(f"| {label}, seed {r['seed']} | {r['particles']} | " + " | ".join(f"{r['curves'][k][0]:.3f}, {r['curves'][k][-1]:.3f}" for k in keys) + " |")
    print("\nSeed scatter (SD over the seeds of each diameter) of the compressibility at the top step:\n")
    diameters = sorted({r["d"] for r in runs}, key=str)
    print("| zero | " + " | ".join(f"d {d} µm" if isinstance(d, int) else d for d in diameters) + " |")
    print("|---|" + "---|" * len(diameters))
    for k in keys:
        cells = []
        for d in diameters:
            top = [r["curves"][k][-1] for r in runs if r["d"] == d]
            cells.append(f"{statistics.stdev(top):.3f} ({len(top)} seeds)" if len(top) >= 2 else "–")
        print(f"| {k} | " + " | ".join(cells) + " |")
    if {100, 300} <= set(diameters):
        print("\nd half-effect (300 µm minus 100 µm, halved; seeds averaged):\n")
        print("| zero | first step | top step | top − first |")
        print("|---|---|---|---|")
        for k in keys:
            def mean(d, i):
                return statistics.mean(r["curves"][k][i] if i is not None else r["curves"][k][-1] - r["curves"][k][0] for r in runs if r["d"] == d)
            e = [(mean(300, i) - mean(100, i)) / 2 for i in (0, -1, None)]
            print(f"| {k} | {e[0]:+.3f} | {e[1]:+.3f} | {e[2]:+.3f} |")


if __name__ == "__main__":
    main(sys.argv[1])
