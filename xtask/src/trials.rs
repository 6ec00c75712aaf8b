//! `cargo xtask trials [--scenario FILE] [--trials LIST] [--seed S] [--out
//! FILE]`: builds the `palpate` binary in release and runs `palpate trials`
//! with the same flags from the workspace root, forwarding its exit code.
//!
//! The trials are run by the binary, not by xtask itself, so that the
//! physics and planning run optimised whatever profile xtask was built in,
//! and so that `cargo xtask trials` and `palpate trials` are one program.
//! Relative paths are taken from the workspace root, as for every xtask
//! task.

use std::ffi::OsString;
use std::path::PathBuf;
use std::process::Command;

use anyhow::Context;

/// Arguments of `cargo xtask trials` (those of `palpate trials`).
#[derive(Debug, Clone, PartialEq, Eq, clap::Args)]
pub struct TrialsArgs {
    /// The scenario file (TOML).
    #[arg(long, default_value = "scenarios/justin_mug.toml")]
    scenario: PathBuf,
    /// The trials to run, 1-based as in Table I: `1,3,5-8` (default: all).
    #[arg(long, value_name = "LIST")]
    trials: Option<String>,
    /// Master seed (default: the scenario's `seed`).
    #[arg(long)]
    seed: Option<u64>,
    /// Write the report as JSON to this file and as CSV beside it.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

/// The arguments of `cargo`: `run --release -p palpate -- trials <flags>`.
fn cargo_arguments(args: &TrialsArgs) -> Vec<OsString> {
    let mut argv: Vec<OsString> = ["run", "--release", "-p", "palpate", "--", "trials"]
        .into_iter()
        .map(OsString::from)
        .collect();
    argv.push("--scenario".into());
    argv.push(args.scenario.clone().into());
    if let Some(list) = &args.trials {
        argv.push("--trials".into());
        argv.push(list.into());
    }
    if let Some(seed) = args.seed {
        argv.push("--seed".into());
        argv.push(seed.to_string().into());
    }
    if let Some(out) = &args.out {
        argv.push("--out".into());
        argv.push(out.clone().into());
    }
    argv
}

/// Builds and runs `palpate trials`; exits with its exit code when it is
/// not 0 (2: the scenario or a flag is unusable, with the reason on
/// standard error).
pub fn run(args: &TrialsArgs) -> anyhow::Result<()> {
    // The cargo that runs xtask (`CARGO`), so a toolchain chosen by rustup
    // for this invocation builds palpate too.
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(&cargo)
        .args(cargo_arguments(args))
        .current_dir(crate::project_root())
        .status()
        .with_context(|| format!("cannot run {}", cargo.to_string_lossy()))?;
    match status.code() {
        Some(0) => Ok(()),
        Some(code) => std::process::exit(code),
        None => anyhow::bail!("palpate trials was killed by a signal ({status})"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Debug, Parser)]
    struct Cli {
        #[command(flatten)]
        args: TrialsArgs,
    }

    fn argv(flags: &[&str]) -> Vec<String> {
        let cli = Cli::try_parse_from(std::iter::once("xtask").chain(flags.iter().copied()))
            .expect("flags parse");
        cargo_arguments(&cli.args)
            .into_iter()
            .map(|a| a.into_string().expect("utf-8"))
            .collect()
    }

    #[test]
    fn defaults_run_the_reference_scenario() {
        assert_eq!(
            argv(&[]),
            [
                "run",
                "--release",
                "-p",
                "palpate",
                "--",
                "trials",
                "--scenario",
                "scenarios/justin_mug.toml"
            ]
        );
    }

    #[test]
    fn every_flag_is_forwarded() {
        let a = argv(&[
            "--scenario",
            "s.toml",
            "--trials",
            "1,3-4",
            "--seed",
            "7",
            "--out",
            "r.json",
        ]);
        assert_eq!(
            a[6..],
            [
                "--scenario",
                "s.toml",
                "--trials",
                "1,3-4",
                "--seed",
                "7",
                "--out",
                "r.json"
            ]
        );
    }
}
