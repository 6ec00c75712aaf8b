//! `cargo xtask figures [--out DIR]`: draws every figure the documentation
//! shows (`docs/img/*.svg`, docs/trace.md) from the shipped scenarios and
//! strategies, with their seeds, through the `palpate` library's
//! commands: the trace of trial 4 of `scenarios/justin_mug.toml` drawn for
//! ReGrasp+IG, and a study of the first [`STUDY_TRIALS`] trials of
//! `scenarios/justin_mug_study.toml`.
//!
//! The same seeds give the same bytes, so a test regenerates the figures in
//! a temporary directory and compares them with the committed ones: a
//! change that moves a figure fails it until `cargo xtask figures` is run
//! and the new figures are committed. The study is kept small
//! ([`STUDY_TRIALS`] trials) so that this test runs in the dev profile in
//! CI's time; docs/results.md holds the 200-trial report sets.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use anyhow::{Context, bail};
use palpate_cli::Outcome;
use palpate_cli::plot::PlotArgs;
use palpate_cli::trial::TrialArgs;
use palpate_cli::trials::TrialsArgs;

/// Trials of the study figure's study.
pub const STUDY_TRIALS: usize = 16;
/// The trial the trace figure tells, as in Table I.
const TRACED_TRIAL: &str = "4";
/// The strategy the trace figure draws.
const TRACED_STRATEGY: &str = "regrasp-ig";

/// Arguments of `cargo xtask figures`.
#[derive(Debug, Clone, PartialEq, Eq, clap::Args)]
pub struct FiguresArgs {
    /// Where to write the figures (relative to the workspace root).
    #[arg(long, default_value = "docs/img")]
    out: PathBuf,
}

/// The file names of the figures, in the order they are drawn.
pub fn figure_names() -> [String; 2] {
    [
        format!("trial-{TRACED_TRIAL}-{TRACED_STRATEGY}.svg"),
        format!("study-{STUDY_TRIALS}.svg"),
    ]
}

fn checked(
    result: Result<(String, Outcome), palpate_cli::CliError>,
    what: &str,
) -> anyhow::Result<()> {
    match result {
        Ok((_, Outcome::Ok)) => Ok(()),
        Ok((_, outcome)) => bail!("{what}: {outcome:?}"),
        Err(e) => bail!("{what}: {e}"),
    }
}

/// Draws the figures into `out`, with the trace and the report they are
/// drawn from written into `work`; returns the figures' paths.
pub fn draw(root: &Path, out: &Path, work: &Path) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    std::fs::create_dir_all(work).with_context(|| format!("cannot create {}", work.display()))?;
    let [trial_figure, study_figure] = figure_names().map(|name| out.join(name));

    let trace = work.join(format!("trial-{TRACED_TRIAL}.trace.json"));
    let trial = TrialArgs {
        scenario: root.join("scenarios/justin_mug.toml"),
        overrides: Vec::new(),
        packages: palpate_cli::package_path::PackagePathArgs::default(),
        seed: None,
        trace: Some(trace.clone()),
        trial: TRACED_TRIAL.into(),
    };
    checked(palpate_cli::trial::run(&trial), "palpate trial")?;
    let plot = PlotArgs {
        input: trace,
        out: trial_figure.clone(),
        strategies: vec![TRACED_STRATEGY.into()],
    };
    checked(palpate_cli::plot::run(&plot), "palpate plot (trace)")?;

    let report = work.join(format!("study-{STUDY_TRIALS}.json"));
    let count = format!("study.count={STUDY_TRIALS}")
        .parse()
        .map_err(|e| anyhow::anyhow!("study.count: {e}"))?;
    let study = TrialsArgs {
        overrides: vec![count],
        out: Some(report.clone()),
        ..TrialsArgs::for_scenario(root.join("scenarios/justin_mug_study.toml"))
    };
    checked(
        palpate_cli::trials::run(&study, &AtomicBool::new(false)),
        "palpate trials",
    )?;
    let plot = PlotArgs {
        input: report,
        out: study_figure.clone(),
        strategies: Vec::new(),
    };
    checked(palpate_cli::plot::run(&plot), "palpate plot (report)")?;
    Ok(vec![trial_figure, study_figure])
}

/// Draws the figures into `args.out` (the trace and the report beside
/// them in `target/figures`) and prints their paths.
pub fn run(args: &FiguresArgs) -> anyhow::Result<()> {
    let root = crate::workspace::project_root();
    let work = root.join("target/figures");
    for figure in draw(&root, &root.join(&args.out), &work)? {
        println!("{}", figure.display());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The figures docs/img holds are those `cargo xtask figures` draws now,
    /// byte for byte: same scenarios, same seeds, same code.
    #[test]
    fn the_committed_figures_are_current() {
        let root = crate::workspace::project_root();
        let tmp = std::env::temp_dir().join(format!("xtask-figures-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&tmp);
        let drawn =
            draw(&root, &tmp.join("img"), &tmp.join("work")).unwrap_or_else(|e| panic!("{e:#}"));
        let committed: Vec<String> = std::fs::read_dir(root.join("docs/img"))
            .expect("docs/img")
            .map(|e| {
                e.expect("an entry")
                    .file_name()
                    .to_string_lossy()
                    .into_owned()
            })
            .filter(|name| name.ends_with(".svg"))
            .collect();
        let mut names = figure_names().to_vec();
        let mut sorted = committed.clone();
        sorted.sort();
        names.sort();
        assert_eq!(
            sorted, names,
            "docs/img holds exactly the figures `cargo xtask figures` draws"
        );
        for figure in drawn {
            let name = figure
                .file_name()
                .expect("a file")
                .to_string_lossy()
                .into_owned();
            let now = std::fs::read(&figure).expect("drawn");
            let shipped = std::fs::read(root.join("docs/img").join(&name)).expect("committed");
            assert!(
                now == shipped,
                "docs/img/{name} is not what the code draws now: run `cargo xtask figures` and commit docs/img"
            );
        }
        let _ = std::fs::remove_dir_all(&tmp);
    }
}
