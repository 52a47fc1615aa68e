#!/usr/bin/env python3
"""Per response: mean ± standard error per engine over the seeds of
runs.tsv (validation/native-agreement/run.sh), and the difference of the
means in combined standard errors, sqrt(se_a² + se_b²); per stage, the
median atom-steps per second per engine and their ratio. Markdown.

    python3 validation/native-agreement/summary.py OUT/runs.tsv
"""
import csv, math, statistics, sys

rows = list(csv.DictReader(open(sys.argv[1]), delimiter="\t"))
engines = sorted({r["engine"] for r in rows})
print("| response | " + " | ".join(f"{e} (mean ± SE, n)" for e in engines) + " | difference / combined SE |")
print("|---" * (len(engines) + 2) + "|")
keys = [k for k in rows[0] if k not in ("engine", "seed", "status") and not k.endswith("_rate")]
for key in keys:
    stats = []
    for e in engines:
        xs = [float(r[key]) for r in rows if r["engine"] == e and r[key] != ""]
        if not xs:
            stats.append((float("nan"), float("nan"), 0))
            continue
        m = statistics.mean(xs)
        se = statistics.stdev(xs) / math.sqrt(len(xs)) if len(xs) > 1 else float("nan")
        stats.append((m, se, len(xs)))
    cells = [f"{m:.4g} ± {se:.2g} ({n})" for m, se, n in stats]
    diff = ""
    if len(stats) == 2 and key not in ("wall_s",):
        (ma, sa, _), (mb, sb, _) = stats
        c = math.hypot(sa, sb)
        diff = f"{(mb - ma) / c:+.2f}" if c > 0 else "n/a"
    print(f"| {key} | " + " | ".join(cells) + f" | {diff} |")

print()
print("| stage | " + " | ".join(f"{e} median atom-steps/s" for e in engines) + " | native / liggghts |")
print("|---" * (len(engines) + 2) + "|")
for stage in [k[: -len("_rate")] for k in rows[0] if k.endswith("_rate")]:
    med = {e: statistics.median([float(r[stage + "_rate"]) for r in rows if r["engine"] == e and r[stage + "_rate"]] or [float("nan")]) for e in engines}
    ratio = med["native"] / med["liggghts"] if "native" in med and med.get("liggghts") else float("nan")
    print(f"| {stage} | " + " | ".join(f"{med[e]:.3g}" for e in engines) + f" | {ratio:.2f} |")
