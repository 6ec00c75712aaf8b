//! The palpate orchestrator: scenarios, the re-planning loop, the three strategies, and the palpate binary.

pub mod calibration;
pub mod cli;
pub mod report;
pub mod scenario;
pub mod trial;
pub mod trials;
pub mod world;
