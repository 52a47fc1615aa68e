#!/usr/bin/env python3
"""Tables and a figure for README.md: the thesis-none centre point's shear
test with the pre-shear read over a travel (the default since this
directory: 3 d minimum travel, τ_pre the mean over its last 1.5 d), several
seeds at two bed sizes (DIR/nN-sS/responses.json as run.sh leaves them),
set beside the same beds' runs with the shipped 0.86 d and the steady
window (../bed-size/nN-sS/responses.json).

Usage: python3 validation/thesis-none/pre-shear-reading/summarize.py [DIR]
Prints Markdown tables; where DIR still holds the stage files
(nN-sS/shear_pre/series.txt) it draws pre-shear-reading.svg beside this
script: τ against the travel at mid-blade radius, seed by seed.
"""
import glob, json, math, os, re, statistics, sys

here = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
script_dir = os.path.dirname(os.path.abspath(__file__))
EQ14_CENTRE = 1.61  # kPa, Eq. 14 at the centre point (spec §6)


def named(pattern):
    """(responses.json, requested size, seed) of the nN-sS runs matching `pattern`."""
    return [(p, *map(int, re.search(r"n(\d+)-s(\d+)", p).groups())) for p in sorted(glob.glob(pattern))]


def centre_points(sweep):
    """(responses.json, requested size, seed) of a sweep's finished centre points."""
    design_path = os.path.join(sweep, "design.json")
    if not os.path.exists(design_path):
        return []
    found = []
    for run in json.load(open(design_path))["runs"]:
        path = os.path.join(sweep, "runs", f"run-{run['run']:03d}", "responses.json")
        if run["center"] and os.path.exists(path):
            found.append((path, 4000, run["seed"]))
    return found


def line(points):
    """Least-squares (slope, intercept) through (σ, τ) points."""
    xs, ys = [p[0] for p in points], [p[1] for p in points]
    mx, my = statistics.mean(xs), statistics.mean(ys)
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    return b, my - b * mx


def scaled_locus(shear):
    """(slope, τ0 [kPa]) of the locus with every yield τ scaled by the
    reading over the steady windows' τ (`shear.normalise_yields`), from the
    yield points as measured."""
    reading = shear.get("pre_shear_reading")
    if not reading:
        return None
    f = reading["shear"]["mean"] / shear["pre_shear"]["steady"]["mean"] / (shear.get("yield_scale") or 1.0)
    pts = [(y["point"]["normal_stress_pa"] / 1e3, f * y["point"]["shear_stress_pa"] / 1e3) for y in shear["yield_stages"]]
    return line(pts)


def load(found):
    runs = []
    for path, n, seed in found:
        r = json.load(open(path))
        if r["status"] != "ok":
            print(f"- {path}: {r['status']}, left out")
            continue
        sh = r["details"]["shear"]
        reading = sh.get("pre_shear_reading")
        runs.append({
            "n": n, "seed": seed, "dir": os.path.dirname(path), "particles": r["details"]["bed"]["particles"],
            "tau": r["responses"]["pre_shear_stress"], "slope": r["responses"]["yield_slope"],
            "tau0": r["responses"]["yield_intercept"],
            "steady": sh["pre_shear"]["steady"]["mean"] / 1e3,
            "scaled": scaled_locus(sh),
            "reading": reading,
            "head_radius_m": r["details"]["geometry"]["head_radius_m"],
            "inner_m": r["details"]["geometry"]["blade_inner_radius_m"],
            "d_m": 200e-6,
        })
    return runs


def stats(v):
    m = statistics.mean(v)
    sd = statistics.stdev(v) if len(v) > 1 else float("nan")
    return m, sd, sd / math.sqrt(len(v))


# The smoke-sized runs here, and the 4 000-particle centre points of the
# sweep (its scene has the centre point's diameter and restitution 1 ulp off
# 200 µm and 0.6, as the design computes them).
runs = load(named(os.path.join(here, "n*-s*", "responses.json")) + centre_points(os.path.join(here, "sweep")))
before = load(named(os.path.join(script_dir, "..", "bed-size", "n*-s*", "responses.json")))

print("## Runs (read over the last 1.5 d of at least 3 d)\n")
print("| requested | seed | particles | pre_shear_stress [kPa] ± batch-means SE | steady window's τ [kPa] | reading's signed drift ± SE | yield_slope | yield_intercept [kPa] |")
print("|---|---|---|---|---|---|---|---|")
for r in runs:
    g = r["reading"]["shear"]
    print(f"| {r['n']} | {r['seed']} | {r['particles']} | {r['tau']:.3f} ± {g['mean_se'] / 1e3:.3f} | {r['steady']:.3f} | "
          f"{100 * math.copysign(g['relative_drift'], g['drift_per_s']):+.1f} ± {100 * g['relative_drift_se']:.1f} % | "
          f"{r['slope']:.3f} | {r['tau0']:.3f} |")

print("\n## Per size: seed scatter (SD) of each reading\n")
print("| requested | runs | particles | pre_shear_stress [kPa] | SD | mean batch-means SE | mean signed drift of the readings | / Eq. 14 | SD of the steady window's τ, same runs | shipped before (0.86 d, steady window, `../bed-size/`): runs, mean, SD | yield_slope (SD) | scaled by the reading (SD) | before (SD) | yield_intercept [kPa] (SD) | scaled (SD) | before (SD) |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for n in sorted({r["n"] for r in runs}):
    g = [r for r in runs if r["n"] == n]
    b = [r for r in before if r["n"] == n]
    t, sd, se = stats([r["tau"] for r in g])
    within = statistics.mean(r["reading"]["shear"]["mean_se"] / 1e3 for r in g)
    drift, _, drift_se = stats([math.copysign(r["reading"]["shear"]["relative_drift"], r["reading"]["shear"]["drift_per_s"]) for r in g])
    _, sd_steady, _ = stats([r["steady"] for r in g])
    tb, sdb, _ = stats([r["tau"] for r in b]) if b else (float("nan"),) * 3
    s, ssd, _ = stats([r["slope"] for r in g])
    sb, ssdb, _ = stats([r["slope"] for r in b]) if b else (float("nan"),) * 3
    i0, isd, _ = stats([r["tau0"] for r in g])
    ns, nssd, _ = stats([r["scaled"][0] for r in g])
    ni, nisd, _ = stats([r["scaled"][1] for r in g])
    ib, isdb, _ = stats([r["tau0"] for r in b]) if b else (float("nan"),) * 3
    p = statistics.mean(r["particles"] for r in g)
    print(f"| {n} | {len(g)} | {p:.0f} | {t:.3f} ± {se:.3f} | {sd:.3f} | {within:.3f} | {100 * drift:+.1f} ± {100 * drift_se:.1f} % | {t / EQ14_CENTRE:.2f} | {sd_steady:.3f} | "
          f"{len(b)}, {tb:.3f}, {sdb:.3f} | {s:.3f} ({ssd:.3f}) | {ns:.3f} ({nssd:.3f}) | {sb:.3f} ({ssdb:.3f}) | {i0:.3f} ({isd:.3f}) | {ni:.3f} ({nisd:.3f}) | {ib:.3f} ({isdb:.3f}) |")


def trace(r):
    """τ [kPa] against travel at mid-blade radius [d] over the forward
    rotation, in bins of 0.05 d; None without the stage files."""
    path = os.path.join(r["dir"], "shear_pre", "series.txt")
    if not os.path.exists(path):
        return None
    rows = [list(map(float, l.split())) for l in open(path) if not l.startswith("#")]
    turning = [q for q in rows if q[6] > 0.0 and q[7] != 2.0]  # step time target fz tz z omega phase
    r_mid = 0.5 * (r["head_radius_m"] + r["inner_m"])
    travel, out, acc = 0.0, [], []
    for prev, q in zip(turning, turning[1:]):
        travel += q[6] * r_mid * (q[1] - prev[1]) / r["d_m"]
        acc.append(3 * abs(q[4]) / (2 * math.pi * r["head_radius_m"] ** 3) / 1e3)
        if travel >= 0.05 * (len(out) + 1):
            out.append((travel, statistics.mean(acc)))
            acc = []
    return out


traces = [(r, trace(r)) for r in runs]
traces = [(r, t) for r, t in traces if t]
if traces:
    sizes = sorted({r["n"] for r, _ in traces})
    W, PH, L, R, T, B = 640, 220, 60, 20, 24, 40
    H = T + len(sizes) * (PH + B) + 20
    xmax = max(t[-1][0] for _, t in traces) * 1.02
    ys = [y for _, t in traces for _, y in t]
    ymin, ymax = 0.4, max(ys) + 0.05
    colours = ["#036", "#c60", "#393", "#939", "#666", "#c33", "#099", "#996"]
    svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">']
    for k, n in enumerate(sizes):
        top = T + k * (PH + B)
        X = lambda x: L + (W - L - R) * x / xmax
        Y = lambda y, top=top: top + PH * (ymax - y) / (ymax - ymin)
        group = [(r, t) for r, t in traces if r["n"] == n]
        # The reading covers each run's last 1.5 d: shade from the earliest start.
        read_from = min(t[-1][0] for _, t in group) - group[0][0]["reading"]["travel_d"]
        svg.append(f'<rect x="{X(read_from):.1f}" y="{top}" width="{X(xmax) - X(read_from):.1f}" height="{PH}" fill="#eef"/>')
        svg.append(f'<rect x="{L}" y="{top}" width="{W - L - R}" height="{PH}" fill="none" stroke="black"/>')
        for v in (0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8):
            if ymin < v < ymax:
                svg.append(f'<line x1="{L - 4}" y1="{Y(v):.1f}" x2="{L}" y2="{Y(v):.1f}" stroke="black"/><text x="{L - 8}" y="{Y(v) + 4:.1f}" text-anchor="end">{v:.1f}</text>')
        for x in range(0, int(xmax) + 1):
            svg.append(f'<line x1="{X(x):.1f}" y1="{top + PH}" x2="{X(x):.1f}" y2="{top + PH + 4}" stroke="black"/><text x="{X(x):.1f}" y="{top + PH + 16}" text-anchor="middle">{x}</text>')
        for i, (r, t) in enumerate(group):
            c = colours[i % len(colours)]
            pts = " ".join(f"{X(x):.1f},{Y(y):.1f}" for x, y in t)
            svg.append(f'<polyline points="{pts}" fill="none" stroke="{c}" stroke-width="1.2"/>')
            end = t[-1][0]
            rd = r["reading"]["travel_d"]
            svg.append(f'<line x1="{X(end - rd):.1f}" y1="{Y(r["tau"]):.1f}" x2="{X(end):.1f}" y2="{Y(r["tau"]):.1f}" stroke="{c}" stroke-width="3"/>')
            svg.append(f'<circle cx="{X(end) + 4:.1f}" cy="{Y(r["steady"]):.1f}" r="3.5" fill="none" stroke="{c}" stroke-width="1.5"/>')
        svg.append(f'<text x="{L + 8}" y="{top + 16}">{statistics.mean(r["particles"] for r, _ in group):.0f} particles, {len(group)} seeds</text>')
        svg.append(f'<text transform="translate(16 {top + PH / 2}) rotate(-90)" text-anchor="middle">τ [kPa]</text>')
    svg.append(f'<text x="{(L + W - R) / 2}" y="{H - 24}" text-anchor="middle">travel at mid-blade radius [nominal diameters]</text>')
    svg.append(f'<text x="{(L + W - R) / 2}" y="{H - 6}" text-anchor="middle" font-size="11">τ in 0.05 d bins, a colour per seed; bar: its 1.5 d reading; ring: its steady windows\' τ</text>')
    svg.append("</svg>")
    open(os.path.join(script_dir, "pre-shear-reading.svg"), "w").write("\n".join(svg) + "\n")
