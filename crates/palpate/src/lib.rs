//! The palpate orchestrator: scenarios, the re-planning loop, the
//! strategies, studies of many trials (typed records, statistics, journal,
//! shards), traces of trials and their figures, and the palpate binary.

pub mod attempt;
pub mod calibration;
pub mod fingerprint;
pub mod grasp_synthesis;
pub mod journal;
pub mod plot;
pub mod records;
pub mod report;
pub mod scenario;
pub mod scoring;
pub mod strategies;
pub mod study;
pub mod trace;
pub mod tracking;
pub mod trial;
pub mod trials;
pub mod withdraw;
pub mod world;
