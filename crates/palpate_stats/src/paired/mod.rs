//! Tests on paired trials: the same trial run under two strategies.

mod comparison;
mod mcnemar;
mod rank_sum_null;
mod sign;
mod wilcoxon;

pub use comparison::{BOOTSTRAP_CONFIDENCE, IterationComparison, OutcomeCounts, PairedComparison};
pub use mcnemar::mcnemar_exact;
pub use sign::{SignTest, sign_test};
pub use wilcoxon::{Wilcoxon, WilcoxonMethod, wilcoxon_signed_rank};
