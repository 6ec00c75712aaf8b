//! `palpate plot INPUT --out FILE.svg [--strategy NAME]...`: draws a trial's
//! trace (`palpate trial N --trace`, docs/trace.md) as panels like the
//! paper's Fig. 4, one per strategy run and iteration, or a study's report
//! (`palpate trials --out`) as success against initial error, iterations
//! and goal error against touches ([`palpate::plot`]). The kind of input is
//! read from the file (`format` of a trace, `schema_version` of a report).

use std::path::PathBuf;

use crate::{CliError, Outcome, read_input};
use palpate::plot::{report_figure, trace_figure};
use palpate::trace::{TRACE_FORMAT, TrialTrace};

/// The command's arguments.
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct PlotArgs {
    /// A trace (`palpate trial N --trace`) or a report (`palpate trials --out`).
    pub input: PathBuf,
    /// The SVG file to write.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Of a trace, draw only this strategy's runs (repeatable; default all).
    #[arg(long = "strategy", value_name = "NAME")]
    pub strategies: Vec<String>,
}

/// Reads the input, draws it, writes the SVG; returns a line saying what
/// was written.
///
/// # Errors
/// [`CliError`] naming the input and what is wrong with it (exit 2); an
/// SVG that cannot be written is [`Outcome::OutputFailed`] (exit 3).
pub fn run(args: &PlotArgs) -> Result<(String, Outcome), CliError> {
    let text = read_input(&args.input)?;
    let bad = |why: String| CliError::BadInput(format!("{}: {why}", args.input.display()));
    let value: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| bad(format!("not JSON: {e}")))?;
    let (figure, what) =
        if value.get("format").and_then(serde_json::Value::as_str) == Some(TRACE_FORMAT) {
            let trace = TrialTrace::parse(&text).map_err(bad)?;
            for name in &args.strategies {
                if !trace.strategies.iter().any(|s| &s.strategy == name) {
                    return Err(CliError::BadInput(format!(
                        "--strategy {name}: not in the trace {} (it has {})",
                        args.input.display(),
                        trace
                            .strategies
                            .iter()
                            .map(|s| s.strategy.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    )));
                }
            }
            let figure = trace_figure(&trace, &args.strategies);
            (figure, "trace")
        } else if value.get("schema_version").is_some() {
            if !args.strategies.is_empty() {
                return Err(CliError::BadInput(
                    "--strategy: only for a trace; a report's figure shows every strategy".into(),
                ));
            }
            let report = crate::merge::load(&args.input)?;
            (report_figure(&report), "report")
        } else {
            return Err(bad(format!(
                "neither a trace (`format` \"{TRACE_FORMAT}\") nor a report (`schema_version`)"
            )));
        };
    if let Err(e) = std::fs::write(&args.out, figure.to_svg()) {
        eprintln!("palpate: {}: cannot write: {e}", args.out.display());
        return Ok((String::new(), Outcome::OutputFailed));
    }
    Ok((
        format!(
            "{}: {} panels of the {what} {}",
            args.out.display(),
            figure.panels.len(),
            args.input.display()
        ),
        Outcome::Ok,
    ))
}
