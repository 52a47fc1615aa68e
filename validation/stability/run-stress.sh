#!/usr/bin/env bash
# The stress cases of issue 13: the smoke scene at the edges of the spec §6
# ranges and beyond (stress/*.toml), each run once in real LIGGGHTS; prints
# one line per case with its outcome and numerical figures and writes
# stress.json. Usage: validation/stability/run-stress.sh OUT_DIR [JOBS]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
out="${1:?usage: run-stress.sh OUT_DIR [JOBS]}"
jobs="${2:-1}"
ft4cal="${FT4CAL:-$here/../../target/release/ft4cal}"
mkdir -p "$out"
for scene in "$here"/stress/*.toml; do
  name="$(basename "$scene" .toml)"
  # A refused scene is an outcome too: keep its message. An earlier run's
  # responses.json must not stand in for this one (its stages are reused).
  rm -f "$out/$name/responses.json"
  if ! "$ft4cal" run --scene "$scene" --runner liggghts --out "$out/$name" --jobs "$jobs" --quiet > "$out/$name.stdout" 2> "$out/$name.stderr"; then
    echo "$name: ft4cal exited with an error: $(tail -n 3 "$out/$name.stderr" | tr '\n' ' ')"
  fi
done
python3 - "$out" "$here"/stress/*.toml <<'PY'
import json, os, sys
out, scenes = sys.argv[1], sys.argv[2:]
rows = []
for s in scenes:
    name = os.path.basename(s)[:-5]
    p = os.path.join(out, name, "responses.json")
    if not os.path.exists(p):
        err = open(os.path.join(out, name + ".stderr")).read().strip().splitlines()
        rows.append({"case": name, "outcome": "refused", "message": err[-1] if err else ""})
        continue
    r = json.load(open(p))
    stages = []
    for st in r["stages"]:
        f = st.get("figures") or {}
        stages.append({"stage": st["name"], "status": st["status"], "max_overlap_d": f.get("max_overlap_d"),
                       "mean_overlap_d": f.get("mean_overlap_d"), "max_speed_ratio": f.get("max_speed_ratio"),
                       "lost_particles": f.get("lost_particles"), "wall_time_s": st["wall_time_s"]})
    rows.append({"case": name, "outcome": r["status"], "responses": r["responses"], "stages": stages,
                 "failures": [f"{x['stage']}: {x['kind']} {x['message']}" for x in r["failures"]],
                 "warnings": len(r["warnings"]), "dt_s": r["details"].get("timestep", {}).get("dt_s") if r["details"].get("timestep") else None})
json.dump(rows, open(os.path.join(out, "stress.json"), "w"), indent=1)
for row in rows:
    if row["outcome"] == "refused":
        print(f"{row['case']:<14} refused: {row['message']}")
        continue
    worst = max((s for s in row["stages"] if s["max_overlap_d"] is not None), key=lambda s: s["max_overlap_d"], default=None)
    fast = max((s for s in row["stages"] if s["max_speed_ratio"] is not None), key=lambda s: s["max_speed_ratio"], default=None)
    resp = ", ".join(f"{k} {v:.4g}" for k, v in row["responses"].items())
    figs = (f"deepest overlap {100*worst['max_overlap_d']:.2f} % d_min ({worst['stage']}), fastest {fast['max_speed_ratio']:.1f}× ({fast['stage']})"
            if worst and fast else "no figures")
    print(f"{row['case']:<14} {row['outcome']:<7} {figs}; {resp}; {'; '.join(row['failures'])}")
PY
