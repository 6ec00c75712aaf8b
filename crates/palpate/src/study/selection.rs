//! Which trials a study runs: a trial list such as `1,3,5-8` (1-based, as
//! in Table I) and a shard `I/N` of it, checked before anything runs.

use crate::report::Shard;

/// What is wrong with a trial list.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TrialListError {
    /// The list (or one of its comma-separated items) is empty.
    #[error("empty item in the trial list")]
    Empty,
    /// An item is neither a number nor a range `a-b` of numbers.
    #[error("`{0}` is not a trial number or a range `a-b`")]
    NotANumber(String),
    /// Trials are numbered from 1, as in Table I.
    #[error("trial numbers start at 1 (got 0)")]
    Zero,
    /// A range whose end comes before its start.
    #[error("range `{0}` is reversed")]
    Reversed(String),
    /// A trial number beyond the scenario's trials.
    #[error("trial {number} does not exist: the scenario has {count} trials")]
    OutOfRange {
        /// The 1-based trial number asked for.
        number: usize,
        /// The number of trials in the scenario.
        count: usize,
    },
    /// A trial named twice (directly or through overlapping ranges).
    #[error("trial {0} is listed twice")]
    Duplicate(usize),
}

/// Parses a trial list such as `1,3,5-8` (1-based, as in Table I) against
/// a scenario of `count` trials into sorted 0-based indices. Whitespace
/// around items is ignored; duplicates are an error rather than silently
/// merged, since they usually mean a typo in the list.
pub fn parse_trial_list(list: &str, count: usize) -> Result<Vec<usize>, TrialListError> {
    let number = |text: &str| -> Result<usize, TrialListError> {
        let text = text.trim();
        let n: usize = text
            .parse()
            .map_err(|_| TrialListError::NotANumber(text.to_owned()))?;
        match n {
            0 => Err(TrialListError::Zero),
            n if n > count => Err(TrialListError::OutOfRange { number: n, count }),
            n => Ok(n),
        }
    };
    let mut numbers = Vec::new();
    for item in list.split(',') {
        let item = item.trim();
        if item.is_empty() {
            return Err(TrialListError::Empty);
        }
        match item.split_once('-') {
            Some((a, b)) => {
                let (a, b) = (number(a)?, number(b)?);
                if b < a {
                    return Err(TrialListError::Reversed(item.to_owned()));
                }
                numbers.extend(a..=b);
            }
            None => numbers.push(number(item)?),
        }
    }
    numbers.sort_unstable();
    if let Some(w) = numbers.windows(2).find(|w| w[0] == w[1]) {
        return Err(TrialListError::Duplicate(w[0]));
    }
    Ok(numbers.into_iter().map(|n| n - 1).collect())
}

/// Parses a shard `I/N` (`0 <= I < N`); the message names `--shard`, as
/// the command line and the cluster scripts spell it.
pub fn parse_shard(text: &str) -> Result<Shard, String> {
    let (i, n) = text
        .split_once('/')
        .ok_or_else(|| format!("--shard {text}: expected I/N, e.g. 0/4"))?;
    let parse = |s: &str| {
        s.trim()
            .parse::<usize>()
            .map_err(|_| format!("--shard {text}: `{s}` is not a number"))
    };
    let (index, count) = (parse(i)?, parse(n)?);
    if count == 0 || index >= count {
        return Err(format!(
            "--shard {text}: needs 0 <= I < N (shards are numbered from 0, as JOB_COMPLETION_INDEX)"
        ));
    }
    Ok(Shard { index, count })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_and_ranges_become_sorted_zero_based_indices() {
        assert_eq!(parse_trial_list("1,3,5-8", 12), Ok(vec![0, 2, 4, 5, 6, 7]));
        assert_eq!(parse_trial_list(" 12 , 2-2 ", 12), Ok(vec![1, 11]));
        assert_eq!(parse_trial_list("9-10,1", 12), Ok(vec![0, 8, 9]));
        assert_eq!(
            parse_trial_list("1-12", 12),
            Ok((0..12).collect::<Vec<_>>())
        );
    }

    #[test]
    fn malformed_lists_are_errors() {
        use TrialListError::*;
        assert_eq!(parse_trial_list("", 12), Err(Empty));
        assert_eq!(parse_trial_list("1,,2", 12), Err(Empty));
        assert_eq!(parse_trial_list("1,x", 12), Err(NotANumber("x".into())));
        assert_eq!(parse_trial_list("-3", 12), Err(NotANumber("".into())));
        assert_eq!(parse_trial_list("1-2-3", 12), Err(NotANumber("2-3".into())));
        assert_eq!(parse_trial_list("0", 12), Err(Zero));
        assert_eq!(parse_trial_list("5-3", 12), Err(Reversed("5-3".into())));
        assert_eq!(
            parse_trial_list("13", 12),
            Err(OutOfRange {
                number: 13,
                count: 12
            })
        );
        assert_eq!(parse_trial_list("1-3,2", 12), Err(Duplicate(2)));
    }

    #[test]
    fn shards_parse_and_are_checked() {
        assert_eq!(parse_shard("0/3"), Ok(Shard { index: 0, count: 3 }));
        assert_eq!(parse_shard(" 2 / 3 "), Ok(Shard { index: 2, count: 3 }));
        for bad in ["3/3", "1/0", "x/2", "1", "-1/2"] {
            assert!(parse_shard(bad).is_err(), "{bad}");
        }
    }
}
