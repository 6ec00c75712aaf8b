//! `palpate quality FILE.json|-`: the Ferrari-Canny quality of a set of
//! contacts (the request format of `palpate_grasp::json`).

use std::path::Path;

use crate::{CliError, read_input};

/// Runs the command on a file, or standard input for `-`.
pub fn run(input: &Path) -> Result<String, CliError> {
    let text = read_input(input)?;
    palpate_grasp::json::evaluate_json(&text)
        .map_err(|e| CliError::BadInput(format!("{}: {e}", input.display())))
}
