//! `palpate check [--set KEY=VALUE]... [--package-path DIRS]... SCENARIO`:
//! loads a scenario and reports what is wrong with it: schema and value
//! errors, missing files, a URDF or mesh that does not load (a `package://`
//! mesh not found on the package path among them), joint names the robot
//! lacks, and whether the grasp is real ([`palpate::scenario::verify`]):
//! fingertips on the surface, pre-grasp clear of the object, IK reaching
//! the palm pose from the start configuration, no link in the table at
//! start, pre-grasp or grasp; and the checks of a trial's setup
//! ([`Scenario::setup_problems`]: the object stands on the table, the
//! camera sees it). Every value out of its domain is listed, not only the
//! first.
//!
//! A file that cannot be read or is not TOML at all is unusable input
//! ([`CliError`], exit 2); everything else is reported as a problem
//! ([`Outcome::ProblemsFound`], exit 1).

use std::fmt::Write;
use std::path::Path;

use palpate_geometry::object_model::{ObjectModel, SdfOptions};
use palpate_geometry::symmetry::Symmetry;

use crate::{CliError, Outcome, read_input};
use palpate::scenario::verify::{GraspCheckOptions, check_grasp, fingertip_quality};
use palpate::scenario::{PackagePath, Scenario, ScenarioOverride, SymmetrySpec};
use palpate::strategies::Registry;

/// Runs the checks on the scenario with the `--set` overrides, its URDF's
/// `package://` meshes resolving through `package_path`; returns the
/// report text and the outcome.
pub fn run(
    path: &Path,
    overrides: &[ScenarioOverride],
    package_path: &PackagePath,
) -> Result<(String, Outcome), CliError> {
    let text = read_input(path)?;
    if let Err(e) = text.parse::<toml::Table>() {
        return Err(CliError::BadInput(format!(
            "{}: not a TOML file: {}",
            path.display(),
            e.message()
        )));
    }
    let mut report = String::new();
    let problem = |report: &mut String, what: &dyn std::fmt::Display| {
        let _ = writeln!(report, "problem: {what}");
        Ok((std::mem::take(report), Outcome::ProblemsFound))
    };
    let mut scenario = match Scenario::from_toml_str_all_problems(&text, path, overrides) {
        Ok(s) => s,
        Err(problems) => {
            // Every value out of its domain, not only the first; the files
            // are not loaded from a scenario that is not valid.
            for p in problems {
                let _ = writeln!(report, "problem: {p}");
            }
            return Ok((report, Outcome::ProblemsFound));
        }
    };
    scenario.package_path = package_path.clone();
    let strategies = match Registry::shipped().resolve(&scenario) {
        Ok(s) => s,
        Err(e) => return problem(&mut report, &e),
    };
    let _ = writeln!(
        report,
        "ok: {} parses ({} trials, strategies {})",
        path.display(),
        scenario.trials.len(),
        strategies
            .iter()
            .map(|s| s.name)
            .collect::<Vec<_>>()
            .join(", ")
    );
    let model = match scenario.robot_model() {
        Ok(m) => m,
        Err(e) => return problem(&mut report, &e),
    };
    let _ = writeln!(
        report,
        "ok: robot {} loads ({} actuated joints)",
        model.name(),
        model.dof()
    );
    let mesh = match scenario.object_mesh() {
        Ok(m) => m,
        Err(e) => return problem(&mut report, &e),
    };
    // The checks a trial's setup runs; reported with the grasp's, after it.
    let setup_problems = scenario.setup_problems(&mesh);
    // The checks use exact mesh distances only: a coarse grid keeps the
    // model cheap to build.
    let sdf = SdfOptions {
        cell_size_m: 0.005,
        margin_m: 0.01,
        ..SdfOptions::default()
    };
    let object = match ObjectModel::from_mesh(mesh, &scenario.object.mesh, &sdf) {
        Ok(o) => o,
        Err(e) => {
            return problem(
                &mut report,
                &format!("{}: field `object.mesh`: {e}", path.display()),
            );
        }
    };
    let _ = writeln!(
        report,
        "ok: object mesh loads ({} triangles, closed)",
        object.mesh().triangles.len()
    );
    let symmetry = scenario.object_symmetry(&object);
    let _ = writeln!(
        report,
        "info: object symmetry about its upright axis: {} ({})",
        match symmetry.symmetry() {
            Symmetry::None => "none".to_string(),
            Symmetry::Revolution => "revolution".to_string(),
            Symmetry::Order(n) => format!("order {n}"),
        },
        if scenario.object.symmetry == SymmetrySpec::Auto {
            "detected from the mesh"
        } else {
            "declared in `object.symmetry`"
        }
    );
    let options = GraspCheckOptions::default();
    let check = match check_grasp(&scenario, &model, &object, &options) {
        Ok(c) => c,
        Err(e) => return problem(&mut report, &format!("{}: {e}", path.display())),
    };
    for tip in &check.grasp_tips {
        let _ = writeln!(
            report,
            "info: grasp {} tip {:+.5} m from the surface, pad alignment {:.3}",
            tip.finger, tip.distance_m, tip.pad_alignment
        );
    }
    match &check.ik {
        palpate_kinematics::IkOutcome::Converged {
            position_error_m,
            angle_error_rad,
            ..
        } => {
            let _ = writeln!(
                report,
                "info: IK reaches the grasp palm pose from the start ({position_error_m:.1e} m, {angle_error_rad:.1e} rad)"
            );
        }
        palpate_kinematics::IkOutcome::Unreachable { .. } => {}
    }
    if let Some(c) = &check.grasp_clearance {
        let _ = writeln!(
            report,
            "info: grasp hand clearance {:+.5} m ({})",
            c.distance_m, c.link
        );
    }
    match fingertip_quality(&check.grasp_tips, &object, scenario.object.friction) {
        Ok(q) => {
            let _ = writeln!(
                report,
                "info: fingertip grasp at the nominal pose: force closure {}, epsilon {:.6} (mu {})",
                q.force_closure, q.epsilon, scenario.object.friction
            );
        }
        Err(e) => {
            let _ = writeln!(report, "info: fingertip grasp quality not computed: {e}");
        }
    }
    if let Some(c) = &check.pregrasp_clearance {
        let _ = writeln!(
            report,
            "info: pre-grasp hand clearance {:.4} m ({})",
            c.distance_m, c.link
        );
    }
    for (phase, c) in &check.table_clearance {
        if let Some(c) = c {
            let _ = writeln!(
                report,
                "info: {phase} table clearance {:.4} m ({})",
                c.distance_m, c.link
            );
        }
    }
    let problems: Vec<String> = setup_problems
        .iter()
        .map(ToString::to_string)
        .chain(check.problems(&options))
        .collect();
    if problems.is_empty() {
        let _ = writeln!(report, "ok: the grasp is real and reachable");
        return Ok((report, Outcome::Ok));
    }
    for p in problems {
        let _ = writeln!(report, "problem: {p}");
    }
    Ok((report, Outcome::ProblemsFound))
}
