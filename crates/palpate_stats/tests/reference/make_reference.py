"""Reference values for palpate_stats, computed with scipy.stats.

Run from this folder (`python3 make_reference.py`, needs `pip install scipy`)
to rewrite reference.json beside it. The inputs are defined here and written
into the JSON next to the values, so the Rust test
(tests/against_scipy.rs) reads both and CI needs no Python.

Every value comes from scipy's own functions, not from a re-derivation of
the formulas: binomtest for McNemar, the sign test and the Wilson interval,
wilcoxon for the signed-rank test, ttest_1samp's confidence interval for the
mean. Inputs are exact in decimal (rounded or integer-valued) so that JSON
round-trips them to the same doubles in both languages.
"""

import json
import pathlib

import numpy as np
import scipy
from scipy import stats

RNG = np.random.default_rng(20261215)


def wilson(successes, trials, confidence):
    ci = stats.binomtest(successes, trials).proportion_ci(
        confidence_level=confidence, method="wilson"
    )
    return {
        "successes": successes,
        "trials": trials,
        "confidence": confidence,
        "lo": float(ci.low),
        "hi": float(ci.high),
    }


def mean_case(values, confidence):
    values = [float(v) for v in values]
    arr = np.asarray(values)
    ci = stats.ttest_1samp(arr, 0.0).confidence_interval(confidence_level=confidence)
    return {
        "values": values,
        "confidence": confidence,
        "mean": float(np.mean(arr)),
        "std_dev": float(np.std(arr, ddof=1)),
        "lo": float(ci.low),
        "hi": float(ci.high),
    }


def mcnemar_case(b, c):
    # McNemar's exact test is the binomial test of b among the b + c
    # discordant pairs at 1/2; scipy refuses n = 0 (the Rust side returns 1).
    return {"b": b, "c": c, "p_value": float(stats.binomtest(b, b + c, 0.5).pvalue)}


def sign_case(differences):
    d = np.asarray(differences, dtype=float)
    pos, neg = int(np.sum(d > 0)), int(np.sum(d < 0))
    # scipy's binomtest refuses n = 0; p = 1 for no non-zero difference is
    # palpate_stats' convention (docs/statistics.md), not a scipy value.
    p = 1.0 if pos + neg == 0 else float(stats.binomtest(pos, pos + neg, 0.5).pvalue)
    return {
        "differences": [float(x) for x in differences],
        "positive": pos,
        "negative": neg,
        "zeros": int(np.sum(d == 0)),
        "p_value": p,
    }


def auto_method(d):
    """The branch scipy 1.17's wilcoxon(method='auto') takes (see _wilcoxon.py).

    The size tested is the length INCLUDING zeros; zeros or ties in |d| rule
    out the exact distribution; below 14 observations scipy then runs an
    exact (all 2^n sign flips) permutation test, above it the normal
    approximation.
    """
    nonzero = d[d != 0]
    ties = len(np.unique(np.abs(nonzero))) < len(nonzero)
    zeros = len(nonzero) < len(d)
    if len(d) > 50:
        return "normal"
    if not (ties or zeros):
        return "exact"
    if len(d) <= 13:
        return "exact_permutation"
    return "normal"


def wilcoxon_case(differences):
    d = np.asarray(differences, dtype=float)
    res = stats.wilcoxon(d, zero_method="wilcox", correction=False, method="auto")
    nonzero = d[d != 0]
    ranks = stats.rankdata(np.abs(nonzero))
    w_plus = float(np.sum(ranks[nonzero > 0]))
    w_minus = float(np.sum(ranks[nonzero < 0]))
    method = auto_method(d)
    case = {
        "differences": [float(x) for x in differences],
        "n": int(len(nonzero)),
        "w_plus": w_plus,
        "w_minus": w_minus,
        "statistic": float(res.statistic),
        "p_value": float(res.pvalue),
        "method": method,
        "abs_z": None,
    }
    if method == "normal":
        asym = stats.wilcoxon(
            d, zero_method="wilcox", correction=False, method="asymptotic"
        )
        assert asym.pvalue == res.pvalue
        case["abs_z"] = float(abs(asym.zstatistic))
    return case


def paired_case(a_success, b_success, a_iter, b_iter):
    a_success, b_success = np.asarray(a_success), np.asarray(b_success)
    both = a_success & b_success
    only_a = a_success & ~b_success
    only_b = ~a_success & b_success
    neither = ~a_success & ~b_success
    diffs = (np.asarray(b_iter) - np.asarray(a_iter))[both]
    return {
        "a_success": a_success.tolist(),
        "b_success": b_success.tolist(),
        "a_iterations": [float(x) for x in a_iter],
        "b_iterations": [float(x) for x in b_iter],
        "both": int(both.sum()),
        "only_a": int(only_a.sum()),
        "only_b": int(only_b.sum()),
        "neither": int(neither.sum()),
        "mcnemar_p": mcnemar_case(int(only_a.sum()), int(only_b.sum()))["p_value"],
        "mean_difference": float(np.mean(diffs)),
        "wilcoxon": wilcoxon_case(diffs.tolist()),
        "sign": sign_case(diffs.tolist()),
    }


def tost_case(differences, margin, alpha):
    """TOST as two of scipy's one-sided t tests; the interval is the
    1 - 2 alpha t interval of the mean difference."""
    d = np.asarray(differences, dtype=float)
    lower = stats.ttest_1samp(d, -margin, alternative="greater")
    upper = stats.ttest_1samp(d, margin, alternative="less")
    ci = stats.ttest_1samp(d, 0.0).confidence_interval(confidence_level=1.0 - 2.0 * alpha)
    return {
        "differences": [float(x) for x in differences],
        "margin": margin,
        "alpha": alpha,
        "mean": float(np.mean(d)),
        "p_lower": float(lower.pvalue),
        "p_upper": float(upper.pvalue),
        "p_value": float(max(lower.pvalue, upper.pvalue)),
        "lo": float(ci.low),
        "hi": float(ci.high),
    }


def tost_cases():
    # A generator of its own, so that the other cases' inputs stay as they were.
    rng = np.random.default_rng(20261224)
    # Paired iterations of two near-identical runs: mostly zero, a few +-1, +-2.
    same = rng.choice([-2, -1, 0, 0, 0, 0, 0, 0, 1, 2], 400).tolist()
    # Two strategies' paired iterations: wide spread, small shift.
    strategies = rng.integers(-4, 5, 300).tolist()
    # Paired successes b - a in {-1, 0, 1}.
    successes = rng.choice([-1, 0, 0, 0, 0, 0, 0, 0, 0, 1], 500).tolist()
    return [
        tost_case(same, 0.15, 0.05),
        tost_case(strategies, 0.15, 0.05),
        tost_case(strategies, 0.5, 0.05),
        tost_case(rounded(rng.normal(0.1, 0.4, 120)), 0.15, 0.025),
        tost_case(rounded(rng.normal(-0.3, 1.0, 50)), 0.2, 0.05),
        tost_case(successes, 0.03, 0.05),
        tost_case([1.0, -1.0, 0.0], 1.0, 0.1),
    ]


def rounded(x, digits=4):
    return [round(float(v), digits) for v in x]


def main():
    wilson_cases = [
        wilson(k, n, c)
        for (k, n, c) in [
            (0, 10, 0.95),
            (10, 10, 0.95),
            (0, 1, 0.95),
            (1, 1, 0.90),
            (3, 7, 0.80),
            (50, 100, 0.95),
            (1, 1000, 0.99),
            (999, 1000, 0.999),
            (0, 500, 0.95),
            (500, 500, 0.99),
            (123, 456, 0.50),
            (7, 20, 0.68),
            (287, 300, 0.95),
        ]
    ]

    mean_cases = [
        mean_case([1.0, 2.0], 0.95),
        mean_case([3.0, 3.5, 10.0], 0.90),
        mean_case([4.0, 4.0, 4.0, 4.0], 0.95),
        mean_case(rounded(RNG.normal(5.0, 2.0, 30)), 0.95),
        mean_case(rounded(RNG.normal(-1.0, 0.1, 12)), 0.99),
        mean_case(rounded(RNG.exponential(3.0, 500)), 0.95),
        mean_case(RNG.integers(1, 40, 250).tolist(), 0.80),
        mean_case(rounded(RNG.normal(0.0, 1.0, 1000)), 0.999),
    ]

    mcnemar_cases = [
        mcnemar_case(b, c)
        for (b, c) in [
            (0, 1),
            (1, 0),
            (1, 1),
            (3, 5),
            (10, 0),
            (0, 25),
            (12, 13),
            (50, 50),
            (100, 150),
            (500, 520),
            (0, 1000),
            (7, 30),
            (40, 61),
        ]
    ]

    sign_cases = [
        sign_case(d)
        for d in [
            [0.0, 0.0, 0.0],
            [1.0],
            [-2.0, 0.0, 3.0, 4.0, 5.0],
            RNG.integers(-5, 8, 40).astype(float).tolist(),
            RNG.integers(-10, 10, 300).astype(float).tolist(),
            rounded(RNG.normal(0.3, 1.0, 120)),
        ]
    ]

    # Small and large n, with and without ties and zeros, crossing every
    # branch of scipy's rule: exact (n <= 50, no ties or zeros), exact
    # permutation (ties or zeros, n <= 13), normal otherwise.
    wilcoxon_inputs = [
        [2.0],
        [-1.5],
        [1.0, -2.0, 3.0, 4.0, 5.0],
        [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0],
        rounded(RNG.normal(0.5, 1.0, 10)),
        rounded(RNG.normal(0.2, 1.0, 25), 6),
        rounded(RNG.normal(0.3, 1.0, 50), 6),
        rounded(RNG.normal(0.3, 1.0, 51), 6),
        [1.0, -1.0, 2.0, 2.0, -3.0, 4.0],
        [0.0, 1.0, -2.0, 3.0, 4.0, 0.0, 5.0],
        [0.0, 1.0, 1.0, -1.0, 2.0, 3.0, 3.0, 3.0, -4.0, 5.0, 6.0, 7.0, 8.0],
        [0.0, 0.0, 0.0, 0.0, 0.0],
        RNG.integers(-3, 6, 20).astype(float).tolist(),
        [0.0] + rounded(RNG.normal(0.1, 1.0, 29), 6),
        RNG.integers(-8, 12, 200).astype(float).tolist(),
        rounded(RNG.normal(-0.05, 1.0, 400), 6),
        list(range(1, 40)),
    ]
    wilcoxon_cases = [wilcoxon_case(d) for d in wilcoxon_inputs]

    # A paired comparison like the orchestrator's: 300 trials, strategy b
    # succeeds more often and in fewer iterations.
    n = 300
    a_success = RNG.random(n) < 0.62
    b_success = RNG.random(n) < 0.71
    a_iter = RNG.integers(3, 30, n)
    b_iter = np.maximum(1, a_iter - RNG.integers(-4, 7, n))
    paired_cases = [paired_case(a_success, b_success, a_iter, b_iter)]

    out = {
        "generator": "make_reference.py",
        "scipy_version": scipy.__version__,
        "numpy_version": np.__version__,
        "wilson": wilson_cases,
        "mean": mean_cases,
        "mcnemar": mcnemar_cases,
        "sign": sign_cases,
        "wilcoxon": wilcoxon_cases,
        "paired": paired_cases,
        "tost": tost_cases(),
    }
    path = pathlib.Path(__file__).with_name("reference.json")
    path.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {path} with scipy {scipy.__version__}")


if __name__ == "__main__":
    main()
