//! `cargo xtask object-scenarios`: a scenario for every object of the
//! family (`cargo xtask objects`, docs/objects.md) and each shipped robot,
//! written to `scenarios/family/<robot>_<object>.toml`: the robot's shipped
//! scenario (`extends`) with the object in its object's place and a
//! 20-trial study of initial errors of 2-5 cm, then its grasp from
//! `palpate grasp --write` (run through the release binary, as `cargo
//! xtask trials` runs the trials). A scenario whose object gets no grasp
//! is removed again (it would otherwise run with its base's grasp, made
//! for another object) and named in the task's output and exit code.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, bail};

/// Arguments of `cargo xtask object-scenarios`.
#[derive(Debug, clap::Args)]
pub struct ObjectScenariosArgs {
    /// Directory to write the scenarios into (relative paths are taken
    /// from the workspace root).
    #[arg(long, default_value = "scenarios/family")]
    out_dir: PathBuf,
    /// Write the scenario files only, without searching for their grasps.
    #[arg(long)]
    no_grasp: bool,
}

/// The shipped robots: a name for the file and the scenario extended.
const ROBOTS: [(&str, &str); 2] = [
    ("justin", "justin_mug.toml"),
    ("iiwa_barrett", "iiwa_barrett_bottle.toml"),
];

/// The study every scenario runs, 20 trials of 2-5 cm initial error.
const STUDY: &str = "[study]
count = 20
# A development set: tune on it, report on another seed.
seed = 1
linear_m = { min = 0.02, max = 0.05 }
angular = { min = 0.003, max = 0.03 }
";

/// The scenario text for `object` and the robot whose scenario is `base`
/// (both file names relative to `scenarios/`), written into `out_dir`.
fn scenario_text(robot: &str, base: &str, object: &str, what: &str) -> String {
    format!(
        "# {what} ({object}) for the {robot} robot: `{base}` with this object in its\n\
         # object's place, and a 20-trial study. Written by `cargo xtask\n\
         # object-scenarios`; the grasp block below by `palpate grasp --write`.\n\
         # The capture model is the base's, fitted on its own object.\n\n\
         extends = \"../{base}\"\n\
         trials = []\n\
         # The fit's particles set on the table (docs/belief.md).\n\
         rest_on_table = true\n\n\
         [object]\n\
         mesh = \"../objects/{object}.obj\"\n\n\
         {STUDY}"
    )
}

/// Runs the task.
pub fn run(args: &ObjectScenariosArgs) -> anyhow::Result<()> {
    let root = crate::workspace::project_root();
    let out = root.join(&args.out_dir);
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    let family = crate::objects::family()?;
    let mut written = Vec::new();
    for (robot, base) in ROBOTS {
        for object in &family {
            let path = out.join(format!("{robot}_{}.toml", object.name));
            std::fs::write(&path, scenario_text(robot, base, object.name, object.what))
                .with_context(|| format!("writing {}", path.display()))?;
            written.push(path);
        }
    }
    println!("wrote {} scenarios into {}", written.len(), out.display());
    if args.no_grasp {
        return Ok(());
    }
    let mut missing = Vec::new();
    for path in &written {
        if !grasp(&root, path)? {
            std::fs::remove_file(path).with_context(|| format!("removing {}", path.display()))?;
            missing.push(path.display().to_string());
        }
    }
    if !missing.is_empty() {
        bail!("no grasp found, scenario removed: {}", missing.join(", "));
    }
    Ok(())
}

/// `palpate grasp --write` on `scenario`; false when it found no grasp.
fn grasp(root: &Path, scenario: &Path) -> anyhow::Result<bool> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(&cargo)
        .args([
            "run",
            "--release",
            "--quiet",
            "-p",
            "palpate_cli",
            "--",
            "grasp",
            "--top",
            "1",
        ])
        .arg("--scenario")
        .arg(scenario)
        .arg("--write")
        .current_dir(root)
        .status()
        .with_context(|| format!("cannot run {}", cargo.to_string_lossy()))?;
    match status.code() {
        Some(0) => Ok(true),
        Some(1) => Ok(false),
        _ => bail!("palpate grasp failed on {} ({status})", scenario.display()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scenario_extends_its_robot_and_names_only_its_object() {
        let text = scenario_text("justin", "justin_mug.toml", "can", "a can");
        let table: toml::Table = text.parse().expect("TOML");
        assert_eq!(table["extends"].as_str(), Some("../justin_mug.toml"));
        assert_eq!(table["object"]["mesh"].as_str(), Some("../objects/can.obj"));
        assert_eq!(table["study"]["count"].as_integer(), Some(20));
        assert!(table["trials"].as_array().is_some_and(Vec::is_empty));
        assert_eq!(table["rest_on_table"].as_bool(), Some(true));
    }
}
