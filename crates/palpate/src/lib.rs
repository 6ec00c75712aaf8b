//! The palpate orchestrator: scenarios, the re-planning loop, the
//! strategies, studies of many trials (typed records, statistics, journal,
//! shards), and the palpate binary.

pub mod calibration;
pub mod cli;
pub mod expected_success;
pub mod fingerprint;
pub mod journal;
pub mod report;
pub mod scenario;
pub mod scoring;
pub mod trial;
pub mod trials;
pub mod withdraw;
pub mod world;
