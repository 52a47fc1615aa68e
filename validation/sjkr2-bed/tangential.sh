#!/bin/bash
# SJKR2 with and without `tangential_reduce`: the shipped smoke scene
# (60 kJ/m³, one conditioning cycle) with cohesion.tangential_reduce false
# or true, the shear and compressibility tests, on the native engine, seeds
# 1-3; and the compressibility of seed 1 with `tangential_reduce` in
# LIGGGHTS (plugin driver) as a check on the native one.
#
#   validation/sjkr2-bed/tangential.sh OUT        # about 25 core-minutes
#
# Writes OUT/<run>/ (whole `ft4cal run` folders) and prints one TSV line
# per run: engine, tangential_reduce, seed, status, the responses,
# particles (validation/sjkr2-bed/tangential/runs.tsv).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
out=${1:?usage: validation/sjkr2-bed/tangential.sh OUT}
ft4cal=${FT4CAL:-$root/target/release/ft4cal}
mkdir -p "$out"
for v in false true; do
  sed "s/^# tangential_reduce = false .*/tangential_reduce = $v/" "$root/examples/scenes/smoke.toml" >"$out/smoke-tr-$v.toml"
  grep -q "^tangential_reduce = $v" "$out/smoke-tr-$v.toml"
done
run() { # engine reduce seed tests
  "$ft4cal" run --runner "$1" --scene "$out/smoke-tr-$2.toml" --tests "$4" --seed "$3" --ranks 1 --quiet --out "$out/$1-$2-$3" >"$out/$1-$2-$3.log" 2>&1
}
for s in 1 2 3; do
  for v in false true; do RAYON_NUM_THREADS=1 run native $v $s shear,compress; done
done
run liggghts true 1 compress
printf 'engine\ttangential_reduce\tseed\tstatus\tpre_shear_stress\tyield_slope\tyield_intercept\tcompressibility\tbulk_density\tparticles\n'
for d in "$out"/*-*-?/; do
  python3 - "$d" <<'PY'
import json, os, sys
d = sys.argv[1].rstrip("/")
engine, reduce, seed = os.path.basename(d).split("-")
j = json.load(open(d + "/responses.json"))
r = j["responses"]
keys = ["pre_shear_stress", "yield_slope", "yield_intercept", "compressibility", "bulk_density"]
print("\t".join([engine, reduce, seed, j["status"]] + [f"{r[k]:.4g}" if k in r else "" for k in keys] + [str(j["provenance"].get("particle_count", ""))]))
PY
done
