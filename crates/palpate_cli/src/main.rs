//! The `palpate` command line: `fk`, `check`, `grasp`, `quality`, `trial`, `trials`,
//! `merge`, `plot`, `compare` (see [`palpate_cli`]). Exit codes: 0 all well, 1 problems found,
//! 2 unusable input (the message on stderr), 3 an output could not be
//! written, 130 interrupted.
//!
//! SIGINT and SIGTERM set [`palpate_cli::STOP`]: a run starts no new trial,
//! lets those in flight finish and prints what it has. A second signal ends
//! the process at once (the journal still holds every finished trial).

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::Ordering;

use clap::{Parser, Subcommand};
use palpate_cli::{self as cli, CliError, Outcome};

/// palpate: dexterous grasping under object-pose uncertainty with tactile
/// re-planning (Zito et al.).
#[derive(Debug, Parser)]
#[command(name = "palpate", version, about)]
struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Print the world pose of every link for each joint vector of a JSON file.
    Fk {
        /// The robot's URDF.
        #[arg(long)]
        urdf: PathBuf,
        /// `{"joint_names": [...], "q": [[...], ...]}`.
        #[arg(long)]
        joints: PathBuf,
    },
    /// Load a scenario and report what is wrong with it.
    Check {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// Override a scenario field: `section.key=value` (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        overrides: Vec<palpate::scenario::ScenarioOverride>,
        /// Where the URDF's `package://` meshes are found.
        #[command(flatten)]
        packages: cli::package_path::PackagePathArgs,
    },
    /// Synthesise a grasp for the scenario's hand and object; `--write` puts
    /// the best into the scenario file.
    Grasp(cli::grasp::GraspArgs),
    /// Ferrari-Canny grasp quality of contacts given as JSON (file or `-`).
    Quality {
        /// The request file, or `-` for standard input.
        input: PathBuf,
    },
    /// Run one trial with each of the scenario's strategies; print its record as
    /// JSON.
    Trial(cli::trial::TrialArgs),
    /// Run the scenario's trials and print the table in the layout of Table I.
    Trials(cli::trials::TrialsArgs),
    /// Merge the reports of the shards of a study into one.
    Merge(cli::merge::MergeArgs),
    /// Draw a trial's trace or a study's report as SVG.
    Plot(cli::plot::PlotArgs),
    /// Compare two reports of the same trials, paired (say without and with
    /// sensing faults).
    Compare(cli::compare::CompareArgs),
}

/// First signal: stop starting trials. Second: exit now.
fn install_signal_handler() {
    let result = ctrlc::set_handler(|| {
        if cli::STOP.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
        eprintln!("palpate: stopping after the trials in flight (signal again to exit now)");
    });
    if let Err(e) = result {
        eprintln!("palpate: cannot handle signals ({e}); an interruption loses the table");
    }
}

fn main() -> ExitCode {
    install_signal_handler();
    let result: Result<(String, Outcome), CliError> = match Args::parse().command {
        Command::Fk { urdf, joints } => cli::fk::run(&urdf, &joints).map(|s| (s, Outcome::Ok)),
        Command::Check {
            scenario,
            overrides,
            packages,
        } => cli::check::run(&scenario, &overrides, &packages.search_path()),
        Command::Grasp(args) => cli::grasp::run(&args),
        Command::Quality { input } => cli::quality::run(&input).map(|s| (s, Outcome::Ok)),
        Command::Trial(args) => cli::trial::run(&args),
        Command::Trials(args) => cli::trials::run(&args, &cli::STOP),
        Command::Merge(args) => cli::merge::run(&args),
        Command::Plot(args) => cli::plot::run(&args),
        Command::Compare(args) => cli::compare::run(&args),
    };
    match result {
        Ok((output, outcome)) => {
            println!("{}", output.trim_end());
            ExitCode::from(outcome.exit_code())
        }
        Err(e) => {
            eprintln!("palpate: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
