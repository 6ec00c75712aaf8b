//! The bootstrap draws differ from scipy's (another generator), so instead of
//! reference digits: determinism per seed, an interval around the mean, and
//! agreement with the t interval where the mean is close to normal.

use palpate_stats::{bootstrap, mean};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// `n` roughly normal values (Irwin-Hall: a sum of 12 uniforms, minus 6),
/// mean `mu`, standard deviation `sigma`, from `seed`.
fn normalish(n: usize, mu: f64, sigma: f64, seed: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| mu + sigma * ((0..12).map(|_| rng.random::<f64>()).sum::<f64>() - 6.0))
        .collect()
}

#[test]
fn same_seed_same_interval_other_seed_other_interval() {
    let values = normalish(80, 3.0, 2.0, 1);
    let first = bootstrap::mean_interval(&values, 1000, 0.95, 42);
    assert_eq!(first, bootstrap::mean_interval(&values, 1000, 0.95, 42));
    assert_ne!(first, bootstrap::mean_interval(&values, 1000, 0.95, 43));
}

#[test]
fn interval_contains_the_mean_and_grows_with_confidence() {
    let values = normalish(60, -1.0, 0.5, 2);
    let m = values.iter().sum::<f64>() / values.len() as f64;
    let narrow = bootstrap::mean_interval(&values, 2000, 0.5, 9);
    let wide = bootstrap::mean_interval(&values, 2000, 0.99, 9);
    assert!(narrow.contains(m) && wide.contains(m));
    assert!(wide.lo < narrow.lo && narrow.hi < wide.hi);
}

#[test]
fn a_single_value_gives_a_point() {
    let i = bootstrap::mean_interval(&[2.5], 100, 0.95, 0);
    assert_eq!((i.lo, i.hi), (2.5, 2.5));
}

#[test]
fn approaches_the_t_interval_on_a_large_normalish_sample() {
    let values = normalish(2000, 10.0, 3.0, 3);
    let t = mean::mean_interval(&values, 0.95);
    let boot = bootstrap::mean_interval(&values, 4000, 0.95, 4);
    let half_width = t.hi - t.mean;
    // The Monte Carlo error of each end is ~2% of the half-width with 4000
    // resamples; 10% leaves room while still failing a wrong quantile
    // (e.g. a 90% interval would be 16% narrower).
    assert!(
        (boot.lo - t.lo).abs() < 0.1 * half_width,
        "{boot:?} vs {t:?}"
    );
    assert!(
        (boot.hi - t.hi).abs() < 0.1 * half_width,
        "{boot:?} vs {t:?}"
    );
}

#[test]
#[should_panic(expected = "no values")]
fn no_values_is_refused() {
    bootstrap::mean_interval(&[], 10, 0.95, 0);
}
