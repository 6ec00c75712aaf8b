//! Average ranks with tie groups, as `scipy.stats.rankdata(method="average")`.

/// Ranks of `values` (1-based, ties share the average of the ranks they
/// span) and the sizes of the tie groups, in ascending order of value.
///
/// # Panics
/// If a value is NaN: it has no place in the order.
pub(crate) fn average_ranks(values: &[f64]) -> (Vec<f64>, Vec<usize>) {
    assert!(values.iter().all(|v| !v.is_nan()), "cannot rank NaN");
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&i, &j| values[i].total_cmp(&values[j]));
    let mut ranks = vec![0.0; values.len()];
    let mut groups = Vec::new();
    let mut start = 0;
    while start < order.len() {
        let value = values[order[start]];
        let end = start
            + order[start..]
                .iter()
                .take_while(|&&i| values[i] == value)
                .count();
        // Positions start..end hold ranks start+1 ..= end; their mean:
        let rank = (start + 1 + end) as f64 / 2.0;
        for &i in &order[start..end] {
            ranks[i] = rank;
        }
        groups.push(end - start);
        start = end;
    }
    (ranks, groups)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ties_share_their_average_rank() {
        let (ranks, groups) = average_ranks(&[3.0, 1.0, 3.0, 2.0, 3.0, 0.5]);
        assert_eq!(ranks, vec![5.0, 2.0, 5.0, 3.0, 5.0, 1.0]);
        assert_eq!(groups, vec![1, 1, 1, 3]);
    }

    #[test]
    fn empty_input_has_no_ranks() {
        assert_eq!(average_ranks(&[]), (vec![], vec![]));
    }

    #[test]
    #[should_panic(expected = "NaN")]
    fn nan_is_refused() {
        average_ranks(&[1.0, f64::NAN]);
    }
}
