//! Conventions at the edges, where scipy raises or returns NaN and this crate
//! returns a documented value instead, plus the paired comparison's
//! bookkeeping (errors, composition, JSON).

use palpate_stats::binned::binned_rate;
use palpate_stats::paired::{
    PairedComparison, WilcoxonMethod, mcnemar_exact, sign_test, wilcoxon_signed_rank,
};
use palpate_stats::{Interval, StatsError, mean, proportion};

#[test]
fn wilson_without_trials_is_the_unit_interval() {
    assert_eq!(
        proportion::wilson_interval(0, 0, 0.95),
        Interval { lo: 0.0, hi: 1.0 }
    );
}

#[test]
fn wilson_touches_the_bound_at_extreme_proportions() {
    let none = proportion::wilson_interval(0, 40, 0.95);
    let all = proportion::wilson_interval(40, 40, 0.95);
    assert_eq!(none.lo, 0.0);
    assert_eq!(all.hi, 1.0);
    assert!(none.hi > 0.0 && all.lo < 1.0);
    assert!((none.hi - (1.0 - all.lo)).abs() < 1e-15, "symmetric");
}

#[test]
#[should_panic(expected = "confidence")]
fn confidence_must_be_inside_the_unit_interval() {
    proportion::wilson_interval(1, 2, 1.0);
}

#[test]
fn mean_of_fewer_than_two_values_is_nan_free() {
    let one = mean::mean_interval(&[3.5], 0.95);
    assert_eq!(
        (one.n, one.mean, one.std_dev, one.lo, one.hi),
        (1, 3.5, 0.0, 3.5, 3.5)
    );
    let none = mean::mean_interval(&[], 0.95);
    assert_eq!(
        (none.n, none.mean, none.std_dev, none.lo, none.hi),
        (0, 0.0, 0.0, 0.0, 0.0)
    );
}

#[test]
fn mcnemar_without_discordant_pairs_is_one() {
    assert_eq!(mcnemar_exact(0, 0), 1.0);
}

#[test]
fn sign_test_without_nonzero_differences_is_one() {
    for d in [&[][..], &[0.0, 0.0, -0.0][..]] {
        let s = sign_test(d);
        assert_eq!(
            (s.positive, s.negative, s.zeros as usize, s.p_value),
            (0, 0, d.len(), 1.0)
        );
    }
}

#[test]
fn wilcoxon_without_nonzero_differences_is_one() {
    // Up to 13 zeros scipy's permutation test gives 1 too; above, scipy's
    // normal branch divides by a zero variance and returns NaN.
    for (len, method) in [
        (0, WilcoxonMethod::Exact),
        (5, WilcoxonMethod::ExactPermutation),
        (20, WilcoxonMethod::Normal),
    ] {
        let w = wilcoxon_signed_rank(&vec![0.0; len]);
        assert!(w.w_plus.is_sign_positive() && w.w_minus.is_sign_positive());
        assert_eq!(
            (w.n, w.statistic, w.z, w.p_value, w.method),
            (0, 0.0, None, 1.0, method),
            "{len} zeros"
        );
    }
}

#[test]
fn wilcoxon_size_rule_counts_zeros() {
    // 50 untied non-zero differences plus one zero: 51 > 50, so normal.
    let mut d: Vec<f64> = (1..=50).map(f64::from).collect();
    assert_eq!(wilcoxon_signed_rank(&d).method, WilcoxonMethod::Exact);
    d.push(0.0);
    let w = wilcoxon_signed_rank(&d);
    assert_eq!((w.n, w.method), (50, WilcoxonMethod::Normal));
    assert!(
        w.z.is_some_and(|z| z > 0.0),
        "signed z: positive differences dominate"
    );
}

#[test]
#[should_panic(expected = "NaN")]
fn wilcoxon_refuses_nan() {
    wilcoxon_signed_rank(&[1.0, f64::NAN]);
}

#[test]
fn bins_are_half_open_and_ignore_points_outside() {
    let points = [
        (0.0, true),
        (0.5, false),
        (1.0, true),
        (2.0, true),
        (2.5, true),
        (-1.0, false),
        (f64::NAN, true),
    ];
    let bins = binned_rate(&points, &[0.0, 1.0, 2.0], 0.95);
    assert_eq!(bins.len(), 2);
    assert_eq!(
        (bins[0].lo, bins[0].hi, bins[0].successes, bins[0].trials),
        (0.0, 1.0, 1, 2)
    );
    assert_eq!(
        (bins[1].lo, bins[1].hi, bins[1].successes, bins[1].trials),
        (1.0, 2.0, 2, 2)
    );
    assert_eq!(bins[0].interval, proportion::wilson_interval(1, 2, 0.95));
    assert_eq!(
        binned_rate(&points, &[3.0, 4.0], 0.95)[0].interval,
        Interval { lo: 0.0, hi: 1.0 }
    );
    assert!(binned_rate(&points, &[1.0], 0.95).is_empty());
}

#[test]
#[should_panic(expected = "strictly increasing")]
fn bin_edges_must_increase() {
    binned_rate(&[], &[0.0, 1.0, 1.0], 0.95);
}

#[test]
fn paired_comparison_reports_which_length_is_wrong() {
    let ok = [true, false, true];
    let iters = [1.0, 2.0, 3.0];
    let short = [1.0, 2.0];
    let err = PairedComparison::new(&ok, &ok, &iters, &short, 100, 1).unwrap_err();
    assert_eq!(
        err,
        StatsError::LengthMismatch {
            name: "b_iterations",
            expected: 3,
            found: 2
        }
    );
    assert!(err.to_string().contains("b_iterations has 2 entries"));
    let err = PairedComparison::new(&ok, &[true], &iters, &iters, 100, 1).unwrap_err();
    assert_eq!(
        err,
        StatsError::LengthMismatch {
            name: "b_success",
            expected: 3,
            found: 1
        }
    );
}

#[test]
fn paired_comparison_uses_only_trials_both_solved_for_iterations() {
    let a = [true, true, false, false, true];
    let b = [true, false, true, false, true];
    let a_it = [10.0, 99.0, 99.0, 99.0, 6.0];
    let b_it = [7.0, 99.0, 1.0, 99.0, 5.0];
    let c = PairedComparison::new(&a, &b, &a_it, &b_it, 500, 3).unwrap();
    let o = &c.outcomes;
    assert_eq!(
        (c.trials, o.both, o.only_a, o.only_b, o.neither),
        (5, 2, 1, 1, 1)
    );
    assert_eq!(c.mcnemar_p, 1.0);
    let it = c.iterations.as_ref().unwrap();
    assert_eq!((it.n, it.mean_difference), (2, -2.0));
    assert_eq!(it.wilcoxon, wilcoxon_signed_rank(&[-3.0, -1.0]));
    assert_eq!(it.sign, sign_test(&[-3.0, -1.0]));
    assert_eq!(
        it.bootstrap,
        palpate_stats::bootstrap::mean_interval(&[-3.0, -1.0], 500, 0.95, 3)
    );
}

#[test]
fn paired_comparison_without_common_success_has_no_iterations() {
    let c = PairedComparison::new(
        &[true, false],
        &[false, false],
        &[1.0, 2.0],
        &[3.0, 4.0],
        0,
        0,
    )
    .unwrap();
    assert_eq!(c.iterations, None);
    assert_eq!(c.outcomes.only_a, 1);
}

#[test]
fn paired_comparison_round_trips_through_json() {
    let c = PairedComparison::new(
        &[true, true, true, false],
        &[true, true, false, true],
        &[5.0, 8.0, 1.0, 1.0],
        &[4.0, 6.0, 1.0, 1.0],
        200,
        11,
    )
    .unwrap();
    let json = serde_json::to_string(&c).unwrap();
    assert!(json.contains("\"method\":\"Exact\""), "{json}");
    assert!(json.contains("\"w_plus\":0.0,"), "no negative zero: {json}");
    let back: PairedComparison = serde_json::from_str(&json).unwrap();
    assert_eq!(back, c);
}
