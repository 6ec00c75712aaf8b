//! Shares of a study: which trials of a selection one process runs.

use serde::{Deserialize, Serialize};

/// One share of a study: the trials whose position in the selection is
/// `index` modulo `count` (0-based, as Kubernetes' `JOB_COMPLETION_INDEX`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shard {
    /// This shard, `0..count`.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

/// The trials of `selection` (any order) that belong to `shard`: those
/// whose position in the ascending selection is `shard.index` modulo
/// `shard.count`. Round robin rather than blocks, so that every shard gets
/// a similar mix when the selection is ordered by difficulty.
#[must_use]
pub fn shard_of(selection: &[usize], shard: Shard) -> Vec<usize> {
    let mut sorted = selection.to_vec();
    sorted.sort_unstable();
    sorted
        .into_iter()
        .enumerate()
        .filter(|(position, _)| position % shard.count == shard.index)
        .map(|(_, trial)| trial)
        .collect()
}
