//! palpate's end-to-end tests, one module per subject, in one test binary:
//! each would otherwise link the whole stack on its own, and linking is
//! most of what a clean build of these tests costs (docs/trials.md, "CI").
//! nextest still runs every test in a process of its own.

mod bad_values;
mod cli_errors;
mod cli_out;
mod family_trials;
mod faults;
mod golden;
mod grasp_synthesis;
mod registered_strategy;
mod replay;
mod scenarios;
mod second_scenario;
mod strategies;
mod studies;
mod trace;
mod withdraw;
