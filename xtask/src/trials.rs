//! `cargo xtask trials [FLAGS]`: builds the `palpate` binary in release and
//! runs `palpate trials` with the same flags from the workspace root,
//! forwarding its exit code.
//!
//! The trials are run by the binary, not by xtask itself, so that the
//! physics and planning run optimised whatever profile xtask was built in,
//! and so that `cargo xtask trials` and `palpate trials` are one program.
//! Relative paths are taken from the workspace root, as for every xtask
//! task.

use std::ffi::OsString;
use std::process::Command;

use anyhow::Context;

/// Arguments of `cargo xtask trials`: those of `palpate trials`, forwarded
/// as given (`palpate trials --help` lists them), so that every flag the
/// binary gains works here too.
#[derive(Debug, Clone, PartialEq, Eq, clap::Args)]
pub struct TrialsArgs {
    /// Flags of `palpate trials` (`--scenario`, `--set`, `--trials`,
    /// `--seed`, `--shard`, `--out`, `--resume`).
    #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
    flags: Vec<OsString>,
}

/// The arguments of `cargo`: `run --release -p palpate -- trials <flags>`.
fn cargo_arguments(args: &TrialsArgs) -> Vec<OsString> {
    ["run", "--release", "-p", "palpate_cli", "--", "trials"]
        .into_iter()
        .map(OsString::from)
        .chain(args.flags.iter().cloned())
        .collect()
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
        .current_dir(crate::workspace::project_root())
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
        // palpate trials' own default scenario is the reference.
        assert_eq!(
            argv(&[]),
            ["run", "--release", "-p", "palpate_cli", "--", "trials"]
        );
    }

    #[test]
    fn every_flag_is_forwarded() {
        let flags = [
            "--scenario",
            "s.toml",
            "--set",
            "study.count=5",
            "--trials",
            "1,3-4",
            "--seed",
            "7",
            "--shard",
            "0/2",
            "--out",
            "r.json",
            "--resume",
        ];
        assert_eq!(argv(&flags)[6..], flags);
    }
}
