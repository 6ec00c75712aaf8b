//! Laws of the statistics as property tests with fixed seeds: p-values are
//! probabilities, intervals contain their estimate and widen with confidence,
//! the tests are symmetric (negating every difference, swapping McNemar's
//! b and c) and rank tests ignore the scale of the differences.

use palpate_stats::binned::binned_rate;
use palpate_stats::paired::{mcnemar_exact, sign_test, wilcoxon_signed_rank};
use palpate_stats::{bootstrap, mean, proportion};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

fn config(cases: u32, seed: u64) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: RngSeed::Fixed(seed),
        ..ProptestConfig::default()
    }
}

/// Differences like iteration-count deltas (integers: ties and zeros) or
/// continuous ones, from 0 to 80 of them: every Wilcoxon branch is reached.
fn differences() -> impl Strategy<Value = Vec<f64>> {
    prop_oneof![
        prop::collection::vec((-6i32..=6).prop_map(f64::from), 0..80),
        prop::collection::vec(-10.0..10.0f64, 0..80),
    ]
}

fn confidence() -> impl Strategy<Value = f64> {
    0.5..0.999f64
}

fn is_probability(p: f64) -> bool {
    (0.0..=1.0).contains(&p)
}

proptest! {
    #![proptest_config(config(300, 0x5eed_0001))]

    #[test]
    fn p_values_are_probabilities(d in differences(), b in 0u64..400, c in 0u64..400) {
        prop_assert!(is_probability(mcnemar_exact(b, c)));
        prop_assert!(is_probability(sign_test(&d).p_value));
        let w = wilcoxon_signed_rank(&d);
        prop_assert!(is_probability(w.p_value), "{w:?}");
        let n = w.n as f64;
        prop_assert_eq!(w.w_plus + w.w_minus, n * (n + 1.0) / 2.0);
    }

    #[test]
    fn tests_are_symmetric_under_negation(d in differences()) {
        let negated: Vec<f64> = d.iter().map(|x| -x).collect();
        let (w, wn) = (wilcoxon_signed_rank(&d), wilcoxon_signed_rank(&negated));
        prop_assert_eq!((w.w_plus, w.w_minus), (wn.w_minus, wn.w_plus));
        prop_assert_eq!(w.statistic, wn.statistic);
        prop_assert_eq!(w.p_value, wn.p_value);
        prop_assert_eq!(w.z.map(|z| -z), wn.z);
        let (s, sn) = (sign_test(&d), sign_test(&negated));
        prop_assert_eq!((s.positive, s.negative, s.p_value), (sn.negative, sn.positive, sn.p_value));
    }

    #[test]
    fn mcnemar_falls_as_the_discordance_grows(b in 0u64..1000, extra in 0u64..1000) {
        // With b fixed and c >= b, one more discordant pair on c's side is
        // more evidence of a difference: the p-value cannot rise.
        let c = b + extra;
        prop_assert!(mcnemar_exact(b, c + 1) <= mcnemar_exact(b, c));
    }

    #[test]
    fn rank_tests_ignore_positive_scale(d in differences(), scale in 0.01..100.0f64) {
        // Scaling can merge or split near-ties of continuous values only
        // through rounding; powers of two scale exactly.
        let scale = scale.log2().round().exp2();
        let scaled: Vec<f64> = d.iter().map(|x| x * scale).collect();
        prop_assert_eq!(wilcoxon_signed_rank(&d), wilcoxon_signed_rank(&scaled));
        prop_assert_eq!(sign_test(&d), sign_test(&scaled));
    }

    #[test]
    fn wilson_contains_the_proportion_and_widens(
        (k, n) in (0u64..3000).prop_flat_map(|n| (0..=n, Just(n))),
        c in confidence(),
    ) {
        let i = proportion::wilson_interval(k, n, c);
        prop_assert!(0.0 <= i.lo && i.lo <= i.hi && i.hi <= 1.0, "{i:?}");
        if n > 0 {
            prop_assert!(i.contains(k as f64 / n as f64), "{k}/{n}: {i:?}");
        }
        let wider = proportion::wilson_interval(k, n, (c + 1.0) / 2.0);
        prop_assert!(wider.lo <= i.lo && i.hi <= wider.hi);
    }

    #[test]
    fn mean_interval_contains_the_mean_and_widens(
        values in prop::collection::vec(-1e3..1e3f64, 0..60),
        c in confidence(),
    ) {
        let e = mean::mean_interval(&values, c);
        prop_assert!(e.lo <= e.mean && e.mean <= e.hi, "{e:?}");
        prop_assert!(e.std_dev >= 0.0 && !e.lo.is_nan() && !e.hi.is_nan());
        let wider = mean::mean_interval(&values, (c + 1.0) / 2.0);
        prop_assert!(wider.lo <= e.lo && e.hi <= wider.hi);
    }

    #[test]
    fn binned_counts_every_point_in_range_once(
        points in prop::collection::vec((-1.0..6.0f64, any::<bool>()), 0..100),
        c in confidence(),
    ) {
        let edges = [0.0, 1.0, 2.5, 5.0];
        let bins = binned_rate(&points, &edges, c);
        let inside: Vec<_> = points.iter().filter(|(x, _)| (0.0..=5.0).contains(x)).collect();
        prop_assert_eq!(bins.iter().map(|b| b.trials).sum::<u64>(), inside.len() as u64);
        let successes = inside.iter().filter(|(_, s)| *s).count() as u64;
        prop_assert_eq!(bins.iter().map(|b| b.successes).sum::<u64>(), successes);
    }
}

proptest! {
    #![proptest_config(config(60, 0x5eed_0002))]

    #[test]
    fn bootstrap_stays_within_the_values_and_around_the_mean(
        values in prop::collection::vec(-50.0..50.0f64, 1..40),
        seed in any::<u64>(),
    ) {
        let i = bootstrap::mean_interval(&values, 300, 0.9, seed);
        let (min, max) = values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| (lo.min(v), hi.max(v)));
        let m = values.iter().sum::<f64>() / values.len() as f64;
        // Resample means lie in [min, max] up to the rounding of a sum.
        let slack = 1e-12 * (min.abs() + max.abs());
        prop_assert!(min - slack <= i.lo && i.lo <= i.hi && i.hi <= max + slack, "{i:?}");
        // A 90% percentile interval of 300 resamples around the sample mean:
        // the mean can fall outside only for tiny, skewed samples.
        if values.len() >= 10 {
            prop_assert!(i.lo <= m + slack && m - slack <= i.hi, "{i:?} vs mean {m}");
        }
    }
}
