#!/usr/bin/env python3
"""What a study's first attempts did, what the touch risk predicted, and
the robot's simulated time against ReGrasp's.

Reads one study report (`palpate trials --out X.json`) and prints, per
strategy:

- how its first iteration ended: a grasp that held, a grasp that did not,
  a touch on the approach (or no plan);
- for `regrasp-tr`, the touch probability its first plans predicted
  (`plan.touch_rise`) against the share that touched, overall and by bins
  of the prediction;
- which chains the first attempts' touches on the approach were sensed on,
  and how far into the planned trajectory they stopped it (mean fraction
  of its duration);
- the mean simulated execution time per run (`simulated_secs`) and its
  paired difference to ReGrasp's over every trial, with a 95% bootstrap
  interval (10,000 resamples, seeded: the same figures on every run).

    python3 tools/first_attempts.py results/study_report_20140609.json
"""

import json
import random
import sys


def first_outcome(run):
    iterations = run["iterations"]
    if not iterations:
        return "none"
    outcome = iterations[0]["outcome"]
    kind = outcome["kind"]
    if kind == "grasped":
        return "grasp held" if outcome["success"] else "grasp failed"
    return kind


def bootstrap_mean(values, resamples=10_000, seed=1):
    rng = random.Random(seed)
    n = len(values)
    means = sorted(
        sum(values[rng.randrange(n)] for _ in range(n)) / n for _ in range(resamples)
    )
    return means[int(0.025 * resamples) - 1], means[int(0.975 * resamples) - 1]


def main(path):
    with open(path) as f:
        report = json.load(f)
    trials = [t for t in report["trials"] if t["strategies"]]
    names = [s["strategy"] for s in trials[0]["strategies"]]
    for k, name in enumerate(names):
        runs = [t["strategies"][k] for t in trials]
        counts = {}
        for run in runs:
            kind = first_outcome(run)
            counts[kind] = counts.get(kind, 0) + 1
        shown = ", ".join(f"{kind} {n}" for kind, n in sorted(counts.items()))
        print(f"{name}: first attempts: {shown}")
        chains, stopped = {}, []
        for run in runs:
            if first_outcome(run) != "contact_on_approach":
                continue
            first = run["iterations"][0]
            key = "+".join(sorted(first["outcome"].get("object_chains", []))) or "environment"
            chains[key] = chains.get(key, 0) + 1
            plan = first.get("plan")
            if plan and plan["duration_secs"] > 0:
                stopped.append(plan["executed_secs"] / plan["duration_secs"])
        if chains:
            shown = ", ".join(f"{c} {n}" for c, n in sorted(chains.items(), key=lambda x: -x[1]))
            print(f"  touched with: {shown}; stopped at {sum(stopped) / max(len(stopped), 1):.2f} of the trajectory")
        predicted = [
            (run["iterations"][0]["plan"]["touch_rise"], first_outcome(run) == "contact_on_approach")
            for run in runs
            if run["iterations"] and (run["iterations"][0].get("plan") or {}).get("touch_rise") is not None
        ]
        if predicted:
            mean_p = sum(p for p, _ in predicted) / len(predicted)
            touched = sum(t for _, t in predicted) / len(predicted)
            print(f"  predicted touch {mean_p:.3f}, touched {touched:.3f} ({len(predicted)} first plans)")
            for lo, hi in [(0.0, 0.1), (0.1, 0.3), (0.3, 0.6), (0.6, float("inf"))]:
                sel = [(p, t) for p, t in predicted if lo <= p < hi]
                if sel:
                    print(
                        f"    prediction in [{lo}, {hi}): {len(sel)} plans, predicted "
                        f"{sum(p for p, _ in sel) / len(sel):.2f}, touched {sum(t for _, t in sel) / len(sel):.2f}"
                    )
        seconds = [run["simulated_secs"] for run in runs]
        print(f"  simulated time per run {sum(seconds) / len(seconds):.2f} s")
        if name != "regrasp" and "regrasp" in names:
            base = names.index("regrasp")
            d = [t["strategies"][k]["simulated_secs"] - t["strategies"][base]["simulated_secs"] for t in trials]
            lo, hi = bootstrap_mean(d)
            print(f"  against ReGrasp {sum(d) / len(d):+.2f} s [{lo:+.2f}, {hi:+.2f}] ({len(d)} trials)")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
