//! `palpate grasp [--scenario FILE] [--set KEY=VALUE]... [--top K]
//! [--seed S] [--directions N] [--rolls N] [--write]`: synthesises a grasp for the scenario's hand and
//! object (`palpate::grasp_synthesis`, docs/grasp.md) and prints the best
//! `K`, ranked, with their robustness, reach, quality and clearance. `--write`
//! puts the best into the scenario file's grasp block, the rest of the file
//! byte for byte.
//!
//! Exit codes: 0 with a grasp that `palpate check` accepts; 1 when none is
//! found, saying why; 2 on bad input.

use std::fmt::Write;
use std::path::PathBuf;

use crate::package_path::PackagePathArgs;
use crate::trials::{DEFAULT_SCENARIO, load_scenario};
use crate::{CliError, Outcome};
use palpate::grasp_synthesis::{PoseGrid, SynthesisOptions, replace_block, synthesize};

/// The command's arguments.
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct GraspArgs {
    /// The scenario file (TOML): its robot, hand, object, table and start.
    #[arg(long, default_value = DEFAULT_SCENARIO)]
    pub scenario: PathBuf,
    /// Override a scenario field: `section.key=value` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub overrides: Vec<palpate::scenario::ScenarioOverride>,
    /// Where the URDF's `package://` meshes are found.
    #[command(flatten)]
    pub packages: PackagePathArgs,
    /// How many of the best grasps to print.
    #[arg(long, default_value_t = 5)]
    pub top: usize,
    /// Seed of the robustness draws (default: the scenario's `seed`).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Approach directions over the sphere (fewer: faster, coarser).
    #[arg(long, default_value_t = PoseGrid::default().directions)]
    pub directions: usize,
    /// Rolls of the hand about each approach.
    #[arg(long, default_value_t = PoseGrid::default().rolls)]
    pub rolls: usize,
    /// Write the best grasp into the scenario file's grasp block (between
    /// `# BEGIN grasp` and `# END grasp`; appended when the file has none).
    #[arg(long)]
    pub write: bool,
}

/// Runs the search; the ranked grasps as text.
pub fn run(args: &GraspArgs) -> Result<(String, Outcome), CliError> {
    let (scenario, _) =
        load_scenario(&args.scenario, &args.overrides, args.packages.search_path())?;
    if args.directions == 0 || args.rolls == 0 {
        return Err(CliError::BadInput(
            "--directions and --rolls: at least 1 each".into(),
        ));
    }
    let options = SynthesisOptions {
        poses: PoseGrid {
            directions: args.directions,
            rolls: args.rolls,
            ..PoseGrid::default()
        },
        seed: args.seed.unwrap_or(scenario.seed),
        ..SynthesisOptions::default()
    };
    let found = synthesize(&scenario, &options, args.top.max(1))
        .map_err(|e| CliError::BadInput(e.to_string()))?;
    let mut out = String::new();
    let _ = writeln!(out, "search: {}", found.tally.counts());
    let Some(best) = found.grasps.first() else {
        let _ = writeln!(
            out,
            "no grasp: {}: {}",
            args.scenario.display(),
            found.tally.why_none()
        );
        return Ok((out, Outcome::ProblemsFound));
    };
    let world = scenario.world_from_object().rotation;
    let _ = writeln!(
        out,
        "rank  robustness  reach   quality  clearance(m)  approach (world, unit)    roll(deg)  gap(m)  height"
    );
    for (rank, g) in found.grasps.iter().enumerate() {
        let a = world * g.palm.approach;
        let _ = writeln!(
            out,
            "{:>4}  {:>10.3}  {:>5.3}  {:>8.5}  {:>12.4}  [{:+.3}, {:+.3}, {:+.3}]  {:>9.1}  {:>6.3}  {:>6.2}",
            rank + 1,
            g.robustness,
            g.reach,
            g.epsilon,
            g.clearance_m,
            a.x,
            a.y,
            a.z,
            g.palm.roll_rad.to_degrees(),
            g.palm.gap_m,
            g.palm.height
        );
    }
    let block = best.block();
    if args.write {
        let text = std::fs::read_to_string(&scenario.source).map_err(|source| CliError::Read {
            path: scenario.source.clone(),
            source,
        })?;
        let written = replace_block(&text, &block)
            .map_err(|e| CliError::BadInput(format!("{}: {e}", scenario.source.display())))?;
        if let Err(e) = std::fs::write(&scenario.source, written) {
            eprintln!("palpate: {}: cannot write: {e}", scenario.source.display());
            return Ok((out, Outcome::OutputFailed));
        }
        let _ = writeln!(
            out,
            "wrote the best grasp into {}",
            scenario.source.display()
        );
    } else {
        let _ = write!(
            out,
            "\nthe best as the scenario's grasp block (--write puts it there):\n{block}"
        );
    }
    Ok((out, Outcome::Ok))
}
