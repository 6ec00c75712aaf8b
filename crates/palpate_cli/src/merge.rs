//! `palpate merge --out FILE SHARD.json...`: combines the reports of the
//! shards of one study (`palpate trials --shard I/N --out ...`) into the
//! report one process would have written: identical but for the timing
//! fields (the plan times, and a wall time that is the shards' sum).
//!
//! The shards must be of the same scenario (fingerprint), seed, selection
//! and shard count, complete, and together cover every shard exactly once;
//! anything else is refused, naming the file.

use std::path::{Path, PathBuf};

use crate::{CliError, Outcome, read_input};
use palpate::report::{SCHEMA_VERSION, TrialsReport};
use palpate::study::OutputFiles;
use palpate::trials::ReportHeader;

/// The command's arguments.
#[derive(Debug, Clone, PartialEq, Eq, clap::Args)]
pub struct MergeArgs {
    /// Where to write the merged report (JSON, and the CSV beside it).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// The shards' JSON reports.
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
}

/// Reads a report, checking its schema version.
///
/// # Errors
/// [`CliError`] naming the file and what is wrong.
pub fn load(path: &Path) -> Result<TrialsReport, CliError> {
    let text = read_input(path)?;
    let value: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| CliError::BadInput(format!("{}: not JSON: {e}", path.display())))?;
    let version = value
        .get("schema_version")
        .and_then(serde_json::Value::as_u64);
    if version != Some(u64::from(SCHEMA_VERSION)) {
        return Err(CliError::BadInput(format!(
            "{}: schema_version {} is not {SCHEMA_VERSION}, the version this palpate reads",
            path.display(),
            version.map_or("missing".into(), |v| v.to_string())
        )));
    }
    serde_json::from_value(value)
        .map_err(|e| CliError::BadInput(format!("{}: not a palpate report: {e}", path.display())))
}

/// Merges the shard reports.
///
/// # Errors
/// [`CliError::BadInput`] naming the shard file that does not fit.
pub fn merge(paths: &[PathBuf]) -> Result<TrialsReport, CliError> {
    let reports = paths
        .iter()
        .map(|p| load(p).map(|r| (p, r)))
        .collect::<Result<Vec<_>, _>>()?;
    let Some((_, first)) = reports.first() else {
        return Err(CliError::BadInput("merge: no shard given".into()));
    };
    let count = first.shard.map_or(1, |s| s.count);
    let mut seen = vec![None::<&PathBuf>; count];
    for (path, r) in &reports {
        let bad = |why: &str| Err(CliError::BadInput(format!("{}: {why}", path.display())));
        if r.scenario_fingerprint != first.scenario_fingerprint {
            return bad("is of another scenario (fingerprint differs)");
        }
        if r.seed != first.seed || r.selection != first.selection {
            return bad("is of another seed or trial selection");
        }
        if r.summary.nominal_quality != first.summary.nominal_quality {
            return bad("has another nominal quality (another palpate version?)");
        }
        let Some(shard) = r.shard.filter(|s| s.count == count) else {
            return bad(&format!("is not one of {count} shards"));
        };
        if !r.complete {
            return bad("is incomplete: finish it with --resume first");
        }
        if let Some(other) = seen[shard.index] {
            return bad(&format!(
                "is shard {}/{count}, as is {}",
                shard.index,
                other.display()
            ));
        }
        seen[shard.index] = Some(path);
    }
    if let Some(missing) = seen.iter().position(Option::is_none) {
        return Err(CliError::BadInput(format!(
            "merge: shard {missing}/{count} is missing"
        )));
    }
    let header = ReportHeader {
        scenario: first.scenario.clone(),
        scenario_fingerprint: first.scenario_fingerprint.clone(),
        seed: first.seed,
        selection: first.selection.clone(),
        shard: None,
        strategies: first.strategies.clone(),
    };
    let nominal = first.summary.nominal_quality.clone();
    let wall = reports.iter().map(|(_, r)| r.timing.wall_secs).sum();
    let trials = reports.into_iter().flat_map(|(_, r)| r.trials).collect();
    Ok(header.report(trials, nominal, wall))
}

/// The command: merges, writes `--out` (never over a shard), returns the
/// table.
pub fn run(args: &MergeArgs) -> Result<(String, Outcome), CliError> {
    let out = args
        .out
        .as_deref()
        .map(|json| OutputFiles::new(json, &args.shards, "--out"))
        .transpose()
        .map_err(CliError::BadInput)?;
    let report = merge(&args.shards)?;
    let table = report.to_table();
    if let Some(out) = out
        && let Err(e) = out.write(&report)
    {
        eprintln!("palpate: {e}");
        return Ok((table, Outcome::OutputFailed));
    }
    Ok((table, Outcome::Ok))
}
