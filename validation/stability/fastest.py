#!/usr/bin/env python3
"""The fastest particle of each stage against the stage's imposed speed, from
LIGGGHTS runs' responses.json (stages[].figures.max_speed_m_s and
reference_speed_m_s): the impact speeds of the time-step limits
(src/deck/limits.rs, MEASURED).

    validation/stability/fastest.py LABEL[:KIND,KIND…]=DIR/responses.json ... > fastest-particles.tsv

(with :KIND,… only those stage kinds are taken from that run.)

Writes one row per run and stage kind (the yields: the fastest of them, with
the imposed speed of the first), then a `mean` row per kind."""
import json, statistics, sys

rows = []
for arg in sys.argv[1:]:
    label, path = arg.split("=", 1)
    label, _, only = label.partition(":")
    only = set(only.split(",")) if only else None
    stages = json.load(open(path))["stages"]
    kinds = {}
    for st in stages:
        f = st.get("figures") or {}
        if f.get("max_speed_m_s") is None:
            continue
        kind = "shear_yield" if st["name"].startswith("shear_yield") else st["name"]
        fastest, imposed = f["max_speed_m_s"], f["reference_speed_m_s"]
        if kind in kinds:
            kinds[kind] = (max(kinds[kind][0], fastest), kinds[kind][1])
        else:
            kinds[kind] = (fastest, imposed)
    for kind, (fastest, imposed) in kinds.items():
        if only is None or kind in only:
            rows.append((label, kind, fastest, imposed))

print("run\tkind\tfastest_m_s\timposed_m_s\tratio")
for label, kind, fastest, imposed in rows:
    print(f"{label}\t{kind}\t{fastest:.4f}\t{imposed:.4f}\t{fastest / imposed:.2f}")
by_kind = {}
for _, kind, fastest, imposed in rows:
    by_kind.setdefault(kind, []).append((fastest, imposed))
for kind, v in by_kind.items():
    f = statistics.mean(x for x, _ in v)
    i = v[0][1]
    print(f"mean\t{kind}\t{f:.4f}\t{i:.4f}\t{f / i:.2f}")
