//! The records layer, at the bottom of the orchestrator: the serde schema
//! of what a trial gives ([`trial`]), the names strategies go by
//! ([`strategy_names`]), the withdraw policy and the tracking as records
//! hold them, and the shards of a study. Everything above (scenario, loop,
//! reports) builds on these types; they import nothing of the crate.

pub mod shard;
pub mod strategy_names;
pub mod tracking;
pub mod trial;
pub mod withdraw_policy;

/// Version of the report's JSON schema (`docs/records.md`). Raised whenever
/// a field changes meaning or disappears; a reader refuses other versions.
pub const SCHEMA_VERSION: u32 = 3;

pub use shard::{Shard, shard_of};
pub use tracking::{TrackedMotion, Tracking};
pub use trial::{
    BeliefSpread, ContactPhase, ContactRecord, Failure, GoalCandidate, GoalRefusal,
    IterationOutcome, IterationRecord, IterationScoring, IterationTiming, PlanRecord, PlanRefusal,
    PoseError, RetargetRecord, Setup, StrategyEnd, StrategyRecord, TrialRecord, TrialStep,
    UpdateRecord, WithdrawalRecord,
};
pub use withdraw_policy::WithdrawPolicy;
