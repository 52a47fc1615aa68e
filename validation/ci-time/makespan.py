"""The integration suite's wall time from its tests' times, as libtest runs
them: tests in name order, each taken by whichever of N test threads is
free first. Also the longest-first order, and the sum / N floor.

    python3 validation/ci-time/makespan.py validation/ci-time/integration-tests.tsv [COLUMN] [THREADS]
"""
import csv
import sys

path = sys.argv[1]
column = sys.argv[2] if len(sys.argv) > 2 else "spin_s"
threads = int(sys.argv[3]) if len(sys.argv) > 3 else 2
rows = list(csv.DictReader(open(path), delimiter="\t"))
t = {r["test"]: float(r[column]) for r in rows if r[column] not in ("", "skipped")}


def makespan(order):
    free = [0.0] * threads
    for k in order:
        i = free.index(min(free))
        free[i] += t[k]
    return max(free)


print(f"{len(t)} tests, column {column}, {threads} threads")
print(f"name order:    {makespan(sorted(t)):.0f} s")
print(f"longest first: {makespan(sorted(t, key=lambda k: -t[k])):.0f} s")
print(f"sum / threads: {sum(t.values()) / threads:.0f} s")
