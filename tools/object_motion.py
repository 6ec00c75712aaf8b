#!/usr/bin/env python3
"""How far the object moved in a study run with a free object
(`[testbed] object = { mode = "dynamic", ... }`; docs/faults.md).

Reads a report (`palpate trials --out FILE.json`) and prints, per strategy,
quartiles (mm) of `scoring.object_displacement` at the end of the first
iteration and at the end of each run, split by success, and how many runs
turned the object by more than 0.3 (quaternion distance: knocked over).

    python3 tools/object_motion.py results/free.json
"""

import json
import statistics
import sys


def quartiles_mm(values):
    if len(values) < 4:
        return " ".join(f"{1000 * v:.1f}" for v in sorted(values)) or "-"
    return " ".join(f"{1000 * q:.1f}" for q in statistics.quantiles(values, n=4))


def main(path):
    with open(path, encoding="utf-8") as f:
        report = json.load(f)
    for name in report["strategies"]:
        final = {True: [], False: []}
        first = []
        knocked_over = 0
        for trial in report["trials"]:
            runs = [s for s in trial["strategies"] if s["strategy"] == name]
            if not runs or not runs[0]["iterations"]:
                continue
            run = runs[0]
            moves = [it["scoring"].get("object_displacement") for it in run["iterations"]]
            final[run["success"]].append(moves[-1]["linear_m"] if moves[-1] else 0.0)
            if moves[0]:
                first.append(moves[0]["linear_m"])
            if any(m and m["angular"] > 0.3 for m in moves):
                knocked_over += 1
        print(
            f"{name}: after iteration 1 {quartiles_mm(first)} mm; "
            f"end of a success {quartiles_mm(final[True])} mm; "
            f"end of a failure {quartiles_mm(final[False])} mm; "
            f"knocked over in {knocked_over} runs"
        )


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: object_motion.py REPORT.json")
    main(sys.argv[1])
