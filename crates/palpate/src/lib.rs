//! The palpate orchestrator: scenarios, the re-planning loop, the three strategies, and the palpate binary.

pub mod calibration;
pub mod report;
