#!/usr/bin/env python3
"""Fits a scenario's capture model, its `[capture]` block (docs/scenarios.md).

Reads study reports (`palpate trials --out X.json`) or their journals
(`X.jsonl`), takes every iteration whose hand closed at the pre-grasp
(outcome `grasped`) with its scoring-only goal error, and fits by maximum
likelihood (Newton's method, no dependencies)

    p(success) = 1 / (1 + exp(-(intercept + per_metre * e_lin + per_angular * e_ang)))

with e_lin the goal's centroid error (m) and e_ang its quaternion distance.

    python3 tools/fit_capture.py results/study_dev3.jsonl [more files]

Fit it on a development study of the scenario (a study seed that is never
reported on), with strategies whose grasps close at goals of varied error
(regrasp, regrasp-ig), and paste the printed block into the scenario.
"""

import json
import math
import sys


def grasps(path):
    """(e_lin, e_ang, success) of every closed grasp in a report or journal."""
    with open(path, encoding="utf-8") as f:
        text = f.read()
    if path.endswith(".jsonl"):
        trials = []
        for line in text.splitlines()[1:]:
            try:
                trials.append(json.loads(line))
            except json.JSONDecodeError:
                pass  # a torn last line
    else:
        trials = json.loads(text)["trials"]
    for trial in trials:
        for strategy in trial.get("strategies", []):
            for it in strategy["iterations"]:
                outcome = it["outcome"]
                error = it["scoring"].get("goal_error")
                if outcome["kind"] == "grasped" and error:
                    yield error["linear_m"], error["angular"], bool(outcome["success"])


def fit(data, iterations=50):
    """Maximum-likelihood logistic coefficients by Newton's method."""
    beta = [0.0, 0.0, 0.0]
    for _ in range(iterations):
        grad = [0.0] * 3
        hess = [[0.0] * 3 for _ in range(3)]
        for lin, ang, ok in data:
            x = (1.0, lin, ang)
            p = 1.0 / (1.0 + math.exp(-sum(b * v for b, v in zip(beta, x))))
            for i in range(3):
                grad[i] += (ok - p) * x[i]
                for j in range(3):
                    hess[i][j] += p * (1 - p) * x[i] * x[j]
        step = solve(hess, grad)
        beta = [b + s for b, s in zip(beta, step)]
        if max(abs(s) for s in step) < 1e-10:
            break
    return beta


def solve(a, b):
    """Solves the 3x3 system a x = b by Gaussian elimination."""
    m = [row[:] + [v] for row, v in zip(a, b)]
    n = len(m)
    for c in range(n):
        pivot = max(range(c, n), key=lambda r: abs(m[r][c]))
        m[c], m[pivot] = m[pivot], m[c]
        for r in range(n):
            if r != c:
                f = m[r][c] / m[c][c]
                m[r] = [x - f * y for x, y in zip(m[r], m[c])]
    return [m[i][n] / m[i][i] for i in range(n)]


def main():
    data = [g for path in sys.argv[1:] for g in grasps(path)]
    if not data:
        sys.exit("no closed grasps in " + " ".join(sys.argv[1:]))
    held = sum(ok for _, _, ok in data)
    intercept, per_metre, per_angular = fit(data)
    print(f"{len(data)} grasps, {held} held ({100 * held / len(data):.1f}%)")
    print("[capture]")
    print(f"intercept = {intercept:.3f}")
    print(f"per_metre = {per_metre:.2f}")
    print(f"per_angular = {per_angular:.2f}")
    sources = " ".join(sys.argv[1:])
    print(
        f'provenance = "maximum likelihood on the {len(data)} closed grasps of {sources} '
        f'({100 * held / len(data):.1f}% held), python3 tools/fit_capture.py"'
    )


if __name__ == "__main__":
    main()
