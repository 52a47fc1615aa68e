#!/usr/bin/env python3
"""Tables and a figure for README.md: the thesis-none centre point's shear
test at several bed sizes, several seeds each (DIR/nN-sS/responses.json
as run.sh leaves them).

Usage: python3 validation/thesis-none/bed-size/summarize.py [DIR]
Writes DIR/bed-size.svg and prints Markdown tables.
"""
import csv, glob, json, math, os, re, statistics, sys

here = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
EQ14_CENTRE = 1.61  # kPa, Eq. 14 at the centre point (spec §6)

def gap_d(geometry):
    """The head–wall gap in smallest diameters."""
    return (geometry["vessel_radius_m"] - geometry["head_radius_m"]) / geometry["d_min_m"]

runs = []
for path in sorted(glob.glob(os.path.join(here, "n*-s*", "responses.json"))):
    n, seed = map(int, re.search(r"n(\d+)-s(\d+)", path).groups())
    r = json.load(open(path))
    if r["status"] != "ok":
        continue
    cond = next(s for s in r["stages"] if s["name"] == "condition")["figures"]
    d = r["details"]
    runs.append({
        "n": n, "seed": seed, "particles": d["bed"]["particles"],
        "vessel_d_mm": 2e3 * d["geometry"]["vessel_radius_m"],
        "gap_d": gap_d(d["geometry"]),
        "tau": r["responses"]["pre_shear_stress"], "slope": r["responses"]["yield_slope"],
        "tau0": r["responses"]["yield_intercept"], "rho": r["responses"]["bulk_density"],
        "pinch": cond["max_vessel_overlap_d"] or 0.0,
        "plateaus": sum(y["detection"]["kind"] == "plateau" for y in d["shear"]["yield_stages"]),
        "drop": max(y["detection"].get("post_peak_drop") or 0.0 for y in d["shear"]["yield_stages"]),
    })

print("## Runs\n")
print("| requested | seed | particles | vessel D [mm] | head–wall gap [d_min] | pre_shear_stress [kPa] | yield_slope | yield_intercept [kPa] | bulk_density [kg/m³] | deepest vessel overlap in conditioning [% d_min] | plateau yields | largest post-peak drop |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for r in runs:
    print(f"| {r['n']} | {r['seed']} | {r['particles']} | {r['vessel_d_mm']:.2f} | {r['gap_d']:.2f} | {r['tau']:.3f} | {r['slope']:.3f} | {r['tau0']:.3f} | {r['rho']:.1f} | {100 * r['pinch']:.1f} | {r['plateaus']} of 5 | {100 * r['drop']:.0f} % |")

def stats(v):
    m = statistics.mean(v)
    sd = statistics.stdev(v) if len(v) > 1 else float("nan")
    return m, sd, sd / math.sqrt(len(v))

print("\n## Per size (mean ± standard error over seeds; SD the seed scatter)\n")
print("| requested | runs | particles | pre_shear_stress [kPa] | median | SD | / Eq. 14 | yield_slope | bulk_density [kg/m³] |")
print("|---|---|---|---|---|---|---|---|---|")
sizes = sorted({r["n"] for r in runs})
points = []
for n in sizes:
    g = [r for r in runs if r["n"] == n]
    t, sd, se = stats([r["tau"] for r in g])
    s, _, sse = stats([r["slope"] for r in g])
    rho, _, rse = stats([r["rho"] for r in g])
    p = statistics.mean(r["particles"] for r in g)
    points.append((p, t, se))
    print(f"| {n} | {len(g)} | {p:.0f} | {t:.3f} ± {se:.3f} | {statistics.median(r['tau'] for r in g):.3f} | {sd:.3f} | {t / EQ14_CENTRE:.2f} | {s:.3f} ± {sse:.3f} | {rho:.1f} ± {rse:.1f} |")

# Least squares of τ_pre on N^(-1/3) (a boundary layer of fixed thickness
# in a vessel that scales as N^(1/3)), every run weighted alike: over all
# runs, and over the beds of 2 000 particles or more.
def fit(sel, label):
    xs = [r["particles"] ** (-1 / 3) for r in sel]
    ys = [r["tau"] for r in sel]
    if len(set(xs)) < 2 or len(xs) < 3:
        return
    mx, my = statistics.mean(xs), statistics.mean(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    a = my - b * mx
    s2 = sum((y - a - b * x) ** 2 for x, y in zip(xs, ys)) / (len(xs) - 2)
    se_b, se_a = math.sqrt(s2 / sxx), math.sqrt(s2 * (1 / len(xs) + mx * mx / sxx))
    print(f"- {label} ({len(xs)} runs): τ_pre = a + b·N^(-1/3), a (N → ∞) = {a:.3f} ± {se_a:.3f} kPa, "
          f"b = {b:.2f} ± {se_b:.2f} kPa; residual SD {math.sqrt(s2):.3f} kPa.")

print()
fit(runs, "all runs")
fit([r for r in runs if r["particles"] >= 2000], "beds of 2 000 particles or more")

# Variants on the same conditioned beds, seed by seed: hN-sS is the scene
# nN with a narrower head (`geometry.head_diameter_m`), tN-sS with a longer
# pre-shear (`shear.pre_shear_min_travel_d`), each with its fill and
# conditioning reused from nN-sS. Where the stage files are still in DIR, the
# pre-shear's τ = 3T/(2πR³) over tenths of its forward rotation and the head's
# height come from shear_pre/series.txt (step time target fz tz z omega phase).
VARIANTS = {"h": "narrower head", "t": "longer pre-shear"}

def trace(run_dir, head_radius_m):
    path = os.path.join(run_dir, "shear_pre", "series.txt")
    if not os.path.exists(path):
        return None
    rows = [list(map(float, l.split())) for l in open(path) if not l.startswith("#")]
    turning = [r for r in rows if r[6] != 0.0 and r[7] == 0.0]  # phase 0 turning (phase 2 turns back)
    tau = [3 * abs(r[4]) / (2 * math.pi * head_radius_m ** 3) / 1e3 for r in turning]
    k = max(1, len(tau) // 10)
    tenths = [statistics.mean(tau[i * k:(i + 1) * k]) for i in range(len(tau) // k)][:10]
    return tenths, 1e3 * turning[0][5], 1e3 * turning[-1][5], statistics.mean(tau[len(tau) // 2:])

def variant_row(n, seed, label, run_dir):
    r = json.load(open(os.path.join(run_dir, "responses.json")))
    g = r["details"]["geometry"]
    outcome = r["status"] + "".join(f": {f['message'][:60]}…" for f in r["failures"])
    tau = f"{r['responses']['pre_shear_stress']:.3f}" if "pre_shear_stress" in r["responses"] else "–"
    t = trace(run_dir, g["head_radius_m"])
    tenths, heights, half = (" ".join(f"{x:.2f}" for x in t[0]), f"{t[1]:.3f} → {t[2]:.3f}", f"{t[3]:.3f}") if t else ("(stage files not kept)", "", "")
    print(f"| {n} | {seed} | {label} | {gap_d(g):.2f} | {outcome} | {tau} | {half} | {tenths} | {heights} |")
    return t[3] if t else None

for prefix, title in VARIANTS.items():
    found = sorted(glob.glob(os.path.join(here, f"{prefix}*-s*", "responses.json")))
    if not found:
        continue
    print(f"\n## Variant on the same beds: {title}\n")
    print("| requested | seed | run | head–wall gap [d_min] | outcome | pre_shear_stress [kPa] | mean τ over the second half [kPa] | τ over the pre-shear's tenths [kPa] | head height, start → end [mm] |")
    print("|---|---|---|---|---|---|---|---|---|")
    halves = {"as shipped": [], title: []}
    for path in found:
        n, seed = map(int, re.search(prefix + r"(\d+)-s(\d+)", path).groups())
        base = os.path.join(here, f"n{n}-s{seed}")
        if os.path.exists(os.path.join(base, "responses.json")):
            for label, run_dir in (("as shipped", base), (title, os.path.dirname(path))):
                halves[label].append(variant_row(n, seed, label, run_dir))
    for label, v in halves.items():
        v = [x for x in v if x is not None]
        if len(v) > 1:
            m, sd, se = stats(v)
            print(f"\n{label}: mean τ over the second half of the forward rotation {m:.3f} ± {se:.3f} kPa, SD over seeds {sd:.3f}.")

# LIGGGHTS beside it, from the committed sweeps: the thesis-none centre
# points, and the 1 200-particle friction pair (μ 0.10 and 0.15, 8 seeds
# each; their mean stands for μ 0.125 if the effect is linear there).
script_dir = os.path.dirname(os.path.abspath(__file__))
def ok_rows(path):
    return [r for r in csv.DictReader(open(path)) if r["status"] == "ok"]
centre = {"young_pa": 25e6, "diameter_m": 200e-6, "friction": 0.125, "restitution": 0.6}
big = [r for r in ok_rows(os.path.join(script_dir, "..", "results.csv"))
       if all(abs(float(r[k]) - v) <= 1e-9 * v for k, v in centre.items())]
small = ok_rows(os.path.join(script_dir, "..", "friction-1200", "conditioned", "results.csv"))
liggghts = []
for label, rows in (("1 200 requested, μ 0.10 and 0.15 (`../friction-1200/conditioned/`)", small),
                    ("4 000 requested, the centre points (`../results.csv`)", big)):
    v = [float(r["pre_shear_stress"]) for r in rows]
    p = statistics.mean(float(r["particles"]) for r in rows)
    m, sd, se = stats(v)
    liggghts.append((p, m, se))
    print(f"- LIGGGHTS, {label}: {len(v)} runs, {p:.0f} particles, {m:.3f} ± {se:.3f} kPa (SD {sd:.3f}), {m / EQ14_CENTRE:.2f} of Eq. 14.")

# Figure: τ_pre against particles (log axis), each run and each size's mean ± SE.
W, H, L, R, T, B = 560, 360, 70, 20, 20, 50
pmin, pmax = min(r["particles"] for r in runs) / 1.3, max(r["particles"] for r in runs) * 1.3
ys = [r["tau"] for r in runs]
ymin = min(min(ys), EQ14_CENTRE) - 0.1
ymax = max(max(ys), EQ14_CENTRE) + 0.1
X = lambda p: L + (W - L - R) * (math.log(p) - math.log(pmin)) / (math.log(pmax) - math.log(pmin))
Y = lambda y: T + (H - T - B) * (ymax - y) / (ymax - ymin)
svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
       f'<rect x="{L}" y="{T}" width="{W - L - R}" height="{H - T - B}" fill="none" stroke="black"/>']
for k in range(int(ymin * 10) + 1, int(ymax * 10) + 1):
    y = k / 10
    if k % 2 == 0:
        svg.append(f'<line x1="{L - 4}" y1="{Y(y):.1f}" x2="{L}" y2="{Y(y):.1f}" stroke="black"/><text x="{L - 8}" y="{Y(y) + 4:.1f}" text-anchor="end">{y:.1f}</text>')
for p in (1000, 2000, 5000, 10000, 20000):
    if pmin < p < pmax:
        svg.append(f'<line x1="{X(p):.1f}" y1="{H - B}" x2="{X(p):.1f}" y2="{H - B + 4}" stroke="black"/><text x="{X(p):.1f}" y="{H - B + 18}" text-anchor="middle">{p}</text>')
svg.append(f'<line x1="{L}" y1="{Y(EQ14_CENTRE):.1f}" x2="{W - R}" y2="{Y(EQ14_CENTRE):.1f}" stroke="#c33" stroke-dasharray="6 4"/>'
           f'<text x="{W - R - 4}" y="{Y(EQ14_CENTRE) - 6:.1f}" text-anchor="end" fill="#c33">Eq. 14 at the centre, {EQ14_CENTRE} kPa</text>')
for r in runs:
    svg.append(f'<circle cx="{X(r["particles"]):.1f}" cy="{Y(r["tau"]):.1f}" r="3" fill="#999"/>')
for p, t, se in liggghts:
    svg.append(f'<line x1="{X(p) + 6:.1f}" y1="{Y(t - se):.1f}" x2="{X(p) + 6:.1f}" y2="{Y(t + se):.1f}" stroke="#c60" stroke-width="2"/>'
               f'<circle cx="{X(p) + 6:.1f}" cy="{Y(t):.1f}" r="4.5" fill="none" stroke="#c60" stroke-width="2"/>')
for p, t, se in points:
    svg.append(f'<line x1="{X(p):.1f}" y1="{Y(t - se):.1f}" x2="{X(p):.1f}" y2="{Y(t + se):.1f}" stroke="#036" stroke-width="2"/>'
               f'<rect x="{X(p) - 4:.1f}" y="{Y(t) - 4:.1f}" width="8" height="8" fill="#036"/>')
svg.append(f'<text x="{(L + W - R) / 2}" y="{H - 12}" text-anchor="middle">particles after the split (log)</text>')
svg.append(f'<text transform="translate(16 {(T + H - B) / 2}) rotate(-90)" text-anchor="middle">pre-shear stress at 3 kPa [kPa]</text>')
svg.append(f'<text x="{L + 8}" y="{T + 16}">grey: one native seed; blue: native mean ± SE; orange: LIGGGHTS</text>')
svg.append("</svg>")
open(os.path.join(here, "bed-size.svg"), "w").write("\n".join(svg) + "\n")
