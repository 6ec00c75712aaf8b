//! The scenario file: one TOML file holding everything a trial needs (robot,
//! object, table, camera, the object's nominal pose, the precomputed grasp,
//! the trials of Table I, and the parameter sections of the other crates).
//!
//! [`Scenario::load`] reads and checks the file: unknown fields and
//! malformed values are errors naming the file, the line and the field;
//! relative paths are resolved against the scenario's directory; values are
//! checked for their domain. [`Scenario::robot_model`] loads the URDF and
//! checks that every joint name the scenario uses exists and is actuated.
//! [`verify`] checks that the grasp is real (fingertips on the surface,
//! pre-grasp clear, IK reaches it, no table collision).
//!
//! A scenario may also generate its trials (`[study]`, [`StudySpec`]),
//! build on a base file (`extends = "base.toml"`), and be changed from the
//! command line ([`ScenarioOverride`], `--set key=value`):
//! [`Scenario::load_with_overrides`]; `docs/scenarios.md` describes all
//! three.
//!
//! `scenarios/justin_mug.toml` is the reference file; `docs/robot.md` and
//! `docs/mug.md` describe the robot and the object it names.

mod compose;
mod error;
mod overrides;
pub mod study;
pub mod verify;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use palpate_geometry::math::{Point3, Pose, Real};
use palpate_geometry::object_model::ObjectModel;
use palpate_geometry::symmetry::{ObjectSymmetry, Symmetry};
pub use palpate_kinematics::PackagePath;
use palpate_kinematics::{ChainSpec, Model, RobotParts};
use palpate_testbed::CameraParams;
use serde::{Deserialize, Serialize};

pub use error::ScenarioError;
pub use overrides::{OverrideSyntaxError, ScenarioOverride};
pub use palpate_geometry::pose_spec::PoseSpec;
pub use study::{ErrorDistribution, StudySpec};

use compose::Layers;

use crate::records::WithdrawPolicy;
use crate::records::strategy_names::DEFAULT_STRATEGIES;

fn default_retarget_within_m() -> Real {
    0.035
}

/// The touch-risk term of `regrasp-tr` (docs/information.md): its price
/// and the belief sample it is read against.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct TouchRiskSpec {
    /// `kappa`: metres of path one expected touch on the approach is worth
    /// (> 0). Default 2.
    pub metres_per_touch: Real,
    /// Particles drawn from the belief by weight for the term (>= 1).
    /// Default 32.
    pub particles: usize,
}

impl Default for TouchRiskSpec {
    fn default() -> Self {
        Self {
            metres_per_touch: 2.0,
            particles: 32,
        }
    }
}

/// The named default set, for a scenario without `strategies`.
fn default_strategies() -> Vec<String> {
    DEFAULT_STRATEGIES.iter().map(|&s| s.to_owned()).collect()
}

/// The capture model (`[capture]`): the probability that a grasp planned
/// with the object believed at a goal pose holds when the object is at
/// another pose, as a logistic function of the goal's error,
/// `1 / (1 + exp(-(intercept + per_metre * e_lin + per_angular * e_ang)))`
/// with `e_lin` the distance between the object's centroid at the goal
/// and at the pose (m) and `e_ang` their quaternion distance
/// `1 - |q1 . q2|` (the records' pose error). A goal choice that ranks
/// goals by their grasp (`regrasp-tr` after the first touch) reads it; it
/// is a property of the robot, the grasp and the object, fitted for each
/// scenario (`tools/fit_capture.py`, docs/scenarios.md).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CaptureSpec {
    /// Log-odds at zero error.
    pub intercept: Real,
    /// Log-odds per metre of centroid distance (< 0: a farther goal holds
    /// less often).
    pub per_metre: Real,
    /// Log-odds per unit of quaternion distance (<= 0).
    pub per_angular: Real,
    /// What it was fitted on, and by which command.
    pub provenance: String,
}

/// The fields holding paths, which resolve against the directory of the
/// file (or, for a `--set`, the scenario file) that wrote them.
const PATH_FIELDS: [&str; 2] = ["robot.urdf", "object.mesh"];

/// Largest translational error of a trial (m), written or generated: an
/// initial estimate farther than this from the truth is off the table and
/// out of the camera's view, not an error of a pose estimate.
pub const MAX_LINEAR_ERROR_M: Real = 1.0;

/// How far the object's lowest point may lie below the table top (m) at its
/// nominal pose: contact compliance and mesh rounding, not a pose inside
/// the table.
pub const TABLE_CONTACT_TOLERANCE_M: Real = 0.001;

/// Tolerance of the symmetry detection (m): far above a faceted round
/// mesh's deviation from its turned self (0.05 mm for 64 sides at a 4 cm
/// radius), far below any handle, lip or corner.
pub const SYMMETRY_TOLERANCE_M: Real = 0.0005;

/// Joint values by joint name (rad or m). Joints not named keep the value
/// of the configuration they are applied to.
pub type JointTable = BTreeMap<String, Real>;

/// The robot: its URDF and its start configuration.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// The URDF, relative to the scenario file (absolute after loading).
    pub urdf: PathBuf,
    /// The palm link: the frame the grasp's `object_from_palm` gives.
    pub palm: String,
    /// The robot's chains (`[[robot.chains]]`): each one's links, role, pad,
    /// guard and contact reporting; every actuated joint in one of them
    /// (docs/scenarios.md, "The robot's parts").
    pub chains: Vec<ChainSpec>,
    /// The start configuration: actuated joints by name; joints not named
    /// are 0. The robot returns here after every attempt (paper, Sec. V).
    pub start: JointTable,
}

/// The object: its mesh, its physical properties and its nominal pose.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectSpec {
    /// The object's mesh (OBJ or STL), relative to the scenario file
    /// (absolute after loading), in the object frame.
    pub mesh: PathBuf,
    /// Mass (kg), for a testbed that simulates the object as a free body.
    pub mass_kg: Real,
    /// Coulomb friction coefficient of the object's surface.
    pub friction: Real,
    /// The object's nominal pose on the table: where the grasp was
    /// computed, and the ground truth a trial's initial error is added to.
    pub world_from_object: PoseSpec,
    /// Its rotational symmetry about the upright axis: `"auto"` (the
    /// default: detected from the mesh), `"none"`, `"revolution"`, or an
    /// order `n >= 2` (docs/scenarios.md, "Symmetry").
    #[serde(default, skip_serializing_if = "SymmetrySpec::is_auto")]
    pub symmetry: SymmetrySpec,
}

/// `[object] symmetry` as the file writes it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(try_from = "SymmetryToml", into = "SymmetryToml")]
pub enum SymmetrySpec {
    /// Detected from the mesh when the world is built.
    #[default]
    Auto,
    /// Declared: no symmetry.
    None,
    /// Declared: a solid of revolution.
    Revolution,
    /// Declared: turns by multiples of `2 pi / n` keep the object.
    Order(u32),
}

impl SymmetrySpec {
    fn is_auto(&self) -> bool {
        *self == Self::Auto
    }
}

/// The two spellings of [`SymmetrySpec`]: a name or an order.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(untagged)]
enum SymmetryToml {
    Name(String),
    Order(i64),
}

impl TryFrom<SymmetryToml> for SymmetrySpec {
    type Error = String;

    fn try_from(value: SymmetryToml) -> Result<Self, String> {
        match value {
            SymmetryToml::Name(name) => match name.as_str() {
                "auto" => Ok(Self::Auto),
                "none" => Ok(Self::None),
                "revolution" => Ok(Self::Revolution),
                other => Err(format!(
                    "symmetry `{other}` is none of \"auto\", \"none\", \"revolution\" or an order n >= 2"
                )),
            },
            SymmetryToml::Order(n) => u32::try_from(n)
                .ok()
                .filter(|&n| n >= 2)
                .map(Self::Order)
                .ok_or_else(|| format!("symmetry order {n} is not an integer of at least 2")),
        }
    }
}

impl From<SymmetrySpec> for SymmetryToml {
    fn from(spec: SymmetrySpec) -> Self {
        match spec {
            SymmetrySpec::Auto => Self::Name("auto".into()),
            SymmetrySpec::None => Self::Name("none".into()),
            SymmetrySpec::Revolution => Self::Name("revolution".into()),
            SymmetrySpec::Order(n) => Self::Order(i64::from(n)),
        }
    }
}

/// The table: an axis-aligned box in the world frame.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TableSpec {
    /// Centre of the box (m, world frame).
    pub centre: [Real; 3],
    /// Half extents of the box along world x, y, z (m).
    pub half_extents: [Real; 3],
}

impl TableSpec {
    /// Height of the table top (m).
    #[must_use]
    pub fn top_z(&self) -> Real {
        self.centre[2] + self.half_extents[2]
    }

    /// The testbed's table box.
    #[must_use]
    pub fn testbed_box(&self) -> palpate_testbed::TableBox {
        palpate_testbed::TableBox {
            world_from_table: Pose::translation(self.centre[0], self.centre[1], self.centre[2]),
            half_extents: self.half_extents.into(),
        }
    }
}

/// The precomputed grasp, in the object frame (see `cargo xtask grasp`).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GraspSpec {
    /// Pose of the `palm` frame in the object frame.
    pub object_from_palm: PoseSpec,
    /// Finger joints before closing: the hand cages the object without
    /// touching it.
    pub pregrasp: JointTable,
    /// Finger joints of the grasp: the fingertips on the object's surface.
    pub grasp: JointTable,
}

/// One trial: the initial error of the pose estimate (a row of Table I)
/// and the seed of everything random in the trial.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TrialSpec {
    /// Translational error of the initial estimate (m), in `[0,
    /// MAX_LINEAR_ERROR_M]` ([`MAX_LINEAR_ERROR_M`], 1 m).
    pub linear_m: Real,
    /// Angular error of the initial estimate, `1 - |<q1, q2>|` of unit
    /// quaternions (`palpate_geometry::metrics::quaternion_distance`).
    pub angular: Real,
    /// Seed of the trial.
    pub seed: u64,
}

/// A scenario file.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Master seed (derives seeds that trials do not set themselves).
    pub seed: u64,
    /// Largest number of (re-)planning iterations of one trial.
    pub max_iterations: usize,
    /// A grasp succeeds when it is force closure with a Ferrari-Canny
    /// epsilon of at least this value.
    pub min_grasp_quality: Real,
    /// How the robot withdraws before re-planning. Missing: `teleport`, set
    /// back onto the start as every committed study was run (`start` is
    /// the paper's withdrawal, executed).
    #[serde(default)]
    pub withdraw: WithdrawPolicy,
    /// Under `withdraw = "retarget"`: the largest move of the goal (m, the
    /// object's centroid at the failed grasp's goal to the new `p1`) for
    /// which the next reach starts where the hand is. Missing: 0.035, the
    /// clearance of the shipped grasp's pre-grasp cage (docs/deviations.md,
    /// D-21): within it the object is still between the open fingers.
    #[serde(default = "default_retarget_within_m")]
    pub retarget_within_m: Real,
    /// `regrasp-tr`'s touch-risk term. Missing: its defaults.
    #[serde(default)]
    pub touch_risk: TouchRiskSpec,
    /// The strategies every trial runs, by name (the shipped ones are
    /// `single`, `regrasp`, `regrasp-ig` and `regrasp-tr`; a program may
    /// register more, `crate::strategies::Registry`), in the report's
    /// order; each once, at least one. Missing: the named default set
    /// (`crate::records::strategy_names::DEFAULT_STRATEGIES`). Every
    /// strategy runs from the same belief and random stream, so leaving
    /// one out changes no other's result.
    #[serde(default = "default_strategies")]
    pub strategies: Vec<String>,
    /// The capture model, for the strategies that rank goals by their
    /// grasp. Missing: such a strategy is refused when the scenario is
    /// resolved (`crate::strategies::Registry::resolve`).
    #[serde(default)]
    pub capture: Option<CaptureSpec>,
    /// Re-capture the scene after each withdrawal and move the belief by
    /// the object's motion the camera sees (docs/faults.md), for an object
    /// that is not glued. Missing: false, the paper's single capture.
    #[serde(default)]
    pub track_object: bool,
    /// Set every fitted particle on the table: moved vertically until the
    /// object's lowest point lies on the table top (docs/belief.md, "The
    /// support prior"). Missing: false, the fit as it came.
    #[serde(default, skip_serializing_if = "is_false")]
    pub rest_on_table: bool,
    /// The robot.
    pub robot: RobotSpec,
    /// The object.
    pub object: ObjectSpec,
    /// The table.
    pub table: TableSpec,
    /// The depth camera (the testbed's own params; its seed is each
    /// trial's).
    pub camera: CameraParams,
    /// The grasp.
    pub grasp: GraspSpec,
    /// The trials: the `[[trials]]` rows (Table I's initial errors), then,
    /// after loading, the trials the `[study]` generated
    /// ([`Self::generated_trials`]).
    #[serde(default)]
    pub trials: Vec<TrialSpec>,
    /// The generated trial set, if any; its trials follow the explicit
    /// rows in [`Self::trials`].
    #[serde(default)]
    pub study: Option<StudySpec>,
    /// The contact observation model (Section IV-A) and J (eq. 7).
    /// Missing: its defaults (the authors' values).
    #[serde(default)]
    pub observation: palpate_observation::ObservationParams,
    /// The particle belief. Missing: its defaults.
    #[serde(default)]
    pub belief: palpate_belief::BeliefParams,
    /// The reach-to-grasp planner. Missing: its defaults.
    #[serde(default)]
    pub planner: palpate_planner::reach::PlannerParams,
    /// The physics testbed. Missing: its defaults.
    #[serde(default)]
    pub testbed: palpate_testbed::TestbedParams,
    /// The initial fit of the belief from the point cloud. Missing: its
    /// defaults.
    #[serde(default)]
    pub fit: palpate_belief::fit::FitParams,
    /// How uncertain the camera calibration is known to be: spreads the
    /// fitted belief. Missing: its defaults.
    #[serde(default)]
    pub calibration: crate::calibration::CalibrationPrior,
    /// Where the scenario was loaded from (set by [`Scenario::load`]).
    #[serde(skip)]
    pub source: PathBuf,
    /// The base files it `extends`, nearest first, as resolved (empty when
    /// it extends none).
    #[serde(skip)]
    pub bases: Vec<PathBuf>,
    /// The `--set` overrides applied when loading, in order.
    #[serde(skip)]
    pub overrides: Vec<ScenarioOverride>,
    /// Where the URDF's `package://` mesh URIs resolve
    /// ([`Self::robot_model`]). Empty after loading: the caller sets it
    /// (the CLI from `--package-path` and `ROS_PACKAGE_PATH`). Where the
    /// files are found is not part of the scenario: it is in no record and
    /// not in the fingerprint, like [`Self::source`].
    #[serde(skip)]
    pub package_path: PackagePath,
}

impl Scenario {
    /// Reads, parses and checks a scenario file; relative paths in it become
    /// absolute (resolved against the file's directory). Does not load the
    /// URDF or the mesh: see [`Self::robot_model`] and [`Self::object_mesh`].
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        Self::load_with_overrides(path, &[])
    }

    /// [`Self::load`], then `overrides` applied in order over the composed
    /// document (the file over its bases) before it is deserialised and
    /// checked. An error caused by an override names it (`--set
    /// planner.global_nodes=abc`); a relative path set by an override
    /// resolves against the scenario file's directory.
    pub fn load_with_overrides(
        path: &Path,
        overrides: &[ScenarioOverride],
    ) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_toml_str_with_overrides(&text, path, overrides)
    }

    /// Parses and checks scenario text; `path` names the file in errors and
    /// its directory resolves relative paths and the base it `extends`.
    pub fn from_toml_str(text: &str, path: &Path) -> Result<Self, ScenarioError> {
        Self::from_toml_str_with_overrides(text, path, &[])
    }

    /// [`Self::from_toml_str`] with `overrides` (as in
    /// [`Self::load_with_overrides`]).
    pub fn from_toml_str_with_overrides(
        text: &str,
        path: &Path,
        overrides: &[ScenarioOverride],
    ) -> Result<Self, ScenarioError> {
        Self::from_toml_str_all_problems(text, path, overrides)
            .map_err(|problems| problems.into_iter().next().expect("at least one problem"))
    }

    /// [`Self::from_toml_str_with_overrides`], but a scenario that parses
    /// and has values out of their domain gives all of them
    /// ([`Self::problems`], each blamed on the file or `--set` that wrote
    /// it), not only the first: what `palpate check` lists. A file that does
    /// not parse gives its one parse error.
    pub fn from_toml_str_all_problems(
        text: &str,
        path: &Path,
        overrides: &[ScenarioOverride],
    ) -> Result<Self, Vec<ScenarioError>> {
        let layers = Layers::read(text, path, overrides).map_err(|e| vec![e])?;
        let mut scenario: Self = if layers.is_single_file() {
            toml::from_str(text)
                .map_err(|e| vec![ScenarioError::from_toml(path.to_path_buf(), text, &e)])?
        } else {
            layers.deserialize().map_err(|e| vec![e])?
        };
        scenario.source = path.to_path_buf();
        scenario.bases = layers.bases();
        scenario.overrides = overrides.to_vec();
        let [urdf, mesh] = PATH_FIELDS.map(|field| layers.dir_for(field));
        scenario.robot.urdf = urdf.join(&scenario.robot.urdf);
        scenario.object.mesh = mesh.join(&scenario.object.mesh);
        // The study is checked before generating: `count` is capped before
        // the trials are allocated, and an error names the study's fields.
        if let Some(study) = &scenario.study
            && scenario.validate_study().is_ok()
        {
            scenario.trials.extend(study.trials());
        }
        let problems = scenario.problems();
        if problems.is_empty() {
            Ok(scenario)
        } else {
            Err(problems.into_iter().map(|e| layers.blame(e)).collect())
        }
    }

    /// The indices in [`Self::trials`] of the trials the `[study]`
    /// generated (empty without a study): they follow the explicit rows.
    #[must_use]
    pub fn generated_trials(&self) -> std::ops::Range<usize> {
        let count = self.study.as_ref().map_or(0, |s| s.count);
        self.trials.len().saturating_sub(count)..self.trials.len()
    }

    /// Checks the `[study]` section, if any.
    fn validate_study(&self) -> Result<(), ScenarioError> {
        match &self.study {
            Some(study) => study.validate().map_err(|(field, reason)| {
                ScenarioError::invalid(&self.source, format!("study.{field}"), reason)
            }),
            None => Ok(()),
        }
    }

    /// Checks every value's domain and that referenced files exist: the
    /// first of [`Self::problems`].
    pub fn validate(&self) -> Result<(), ScenarioError> {
        match self.problems().into_iter().next() {
            Some(problem) => Err(problem),
            None => Ok(()),
        }
    }

    /// Every value out of its domain and every referenced file that is
    /// missing, in the order of the file's sections (empty when the
    /// scenario is fine). The sections of the other crates report their
    /// first bad field each.
    #[must_use]
    pub fn problems(&self) -> Vec<ScenarioError> {
        let path = self.source.as_path();
        let mut p = Problems {
            path,
            found: Vec::new(),
        };
        if self.strategies.is_empty() {
            p.invalid("strategies", "names no strategy".to_string());
        }
        for (i, s) in self.strategies.iter().enumerate() {
            if self.strategies[..i].contains(s) {
                p.invalid("strategies", format!("names `{s}` twice"));
            }
        }
        if let Err(reason) = self.calibration.validate() {
            p.invalid("calibration", reason.to_string());
        }
        let positive = |v: Real| v.is_finite() && v > 0.0;
        let non_negative = |v: Real| v.is_finite() && v >= 0.0;
        if self.max_iterations == 0 {
            p.check("max_iterations", 0.0, false, "at least 1");
        }
        p.check(
            "min_grasp_quality",
            self.min_grasp_quality,
            non_negative(self.min_grasp_quality),
            "finite and >= 0",
        );
        p.check(
            "retarget_within_m",
            self.retarget_within_m,
            non_negative(self.retarget_within_m),
            "finite and >= 0",
        );
        p.check(
            "touch_risk.metres_per_touch",
            self.touch_risk.metres_per_touch,
            positive(self.touch_risk.metres_per_touch),
            "finite and > 0",
        );
        if self.touch_risk.particles == 0 {
            p.check("touch_risk.particles", 0.0, false, "at least 1");
        }
        if let Some(capture) = &self.capture {
            p.check(
                "capture.intercept",
                capture.intercept,
                capture.intercept.is_finite(),
                "finite",
            );
            p.check(
                "capture.per_metre",
                capture.per_metre,
                capture.per_metre.is_finite() && capture.per_metre < 0.0,
                "finite and < 0",
            );
            p.check(
                "capture.per_angular",
                capture.per_angular,
                capture.per_angular.is_finite() && capture.per_angular <= 0.0,
                "finite and <= 0",
            );
            if capture.provenance.trim().is_empty() {
                p.invalid(
                    "capture.provenance",
                    "is empty: say what the model was fitted on".into(),
                );
            }
        }
        let tables = [
            ("robot.start", &self.robot.start),
            ("grasp.pregrasp", &self.grasp.pregrasp),
            ("grasp.grasp", &self.grasp.grasp),
        ];
        for (table, joints) in tables {
            for (name, &v) in joints.iter().filter(|(_, v)| !v.is_finite()) {
                p.invalid(&format!("{table}.{name}"), format!("{v} is not finite"));
            }
        }
        p.check(
            "object.mass_kg",
            self.object.mass_kg,
            positive(self.object.mass_kg),
            "finite and > 0",
        );
        p.check(
            "object.friction",
            self.object.friction,
            non_negative(self.object.friction),
            "finite and >= 0",
        );
        let poses = [
            ("object.world_from_object", &self.object.world_from_object),
            ("grasp.object_from_palm", &self.grasp.object_from_palm),
        ];
        for (field, pose) in poses {
            if !pose.is_finite() {
                p.invalid(field, "not finite".into());
            }
        }
        if self.table.centre.iter().any(|v| !v.is_finite()) {
            p.invalid("table.centre", "not finite".into());
        }
        for (i, &h) in self.table.half_extents.iter().enumerate() {
            p.check(
                &format!("table.half_extents[{i}]"),
                h,
                positive(h),
                "finite and > 0",
            );
        }
        for (field, reason) in self.camera.problems() {
            p.invalid(field, reason);
        }
        for (i, t) in self.trials.iter().enumerate() {
            p.check(
                &format!("trials[{i}].linear_m"),
                t.linear_m,
                t.linear_m.is_finite() && (0.0..=MAX_LINEAR_ERROR_M).contains(&t.linear_m),
                "in [0, 1] m (MAX_LINEAR_ERROR_M: farther, the object is off the table)",
            );
            p.check(
                &format!("trials[{i}].angular"),
                t.angular,
                t.angular.is_finite() && (0.0..=1.0).contains(&t.angular),
                "in [0, 1] (1 - |<q1, q2>|)",
            );
        }
        // The sections of the other crates check themselves; their errors
        // name the field inside the section.
        let sections = [
            (
                "observation",
                self.observation.validate().map_err(|e| e.to_string()),
            ),
            ("belief", self.belief.validate().map_err(|e| e.to_string())),
            (
                "planner",
                self.planner.validate().map_err(|e| e.to_string()),
            ),
            (
                "testbed",
                self.testbed.validate().map_err(|e| e.to_string()),
            ),
        ];
        for (name, result) in sections {
            if let Err(reason) = result {
                p.invalid(name, reason);
            }
        }
        if let Err(e) = self.validate_study() {
            p.found.push(e);
        } else if self.trials.is_empty() {
            p.invalid(
                "trials",
                "at least one trial is needed: give [[trials]] rows or a [study]".into(),
            );
        }
        for (field, file) in [
            ("robot.urdf", &self.robot.urdf),
            ("object.mesh", &self.object.mesh),
        ] {
            if !file.is_file() {
                p.found.push(ScenarioError::MissingFile {
                    path: path.to_path_buf(),
                    field: field.into(),
                    file: file.clone(),
                });
            }
        }
        p.found
    }

    /// The camera with its depth noise seeded by `seed` (each trial's own).
    #[must_use]
    pub fn camera_with_seed(&self, seed: u64) -> CameraParams {
        CameraParams {
            seed,
            ..self.camera.clone()
        }
    }

    /// The robot's parts (`robot.palm`, `[[robot.chains]]`) resolved in
    /// `model`.
    ///
    /// # Errors
    /// A part that does not fit the model, naming the field.
    pub fn robot_parts(&self, model: &Model) -> Result<RobotParts, ScenarioError> {
        RobotParts::resolve(model, &self.robot.palm, &self.robot.chains).map_err(|source| {
            ScenarioError::Robot {
                path: self.source.clone(),
                source,
            }
        })
    }

    /// Loads the robot's URDF (its `package://` meshes resolving through
    /// [`Self::package_path`] when a link's collision is first asked for)
    /// and checks that every joint the scenario names (start, pre-grasp,
    /// grasp) is an actuated joint of it and that the start configuration
    /// is within the joint limits.
    pub fn robot_model(&self) -> Result<Model, ScenarioError> {
        let model = Model::from_urdf_path_with_packages(&self.robot.urdf, &self.package_path)
            .map_err(|source| ScenarioError::Robot {
                path: self.source.clone(),
                source,
            })?;
        let tables = [
            ("robot.start", &self.robot.start),
            ("grasp.pregrasp", &self.grasp.pregrasp),
            ("grasp.grasp", &self.grasp.grasp),
        ];
        for (table, joints) in tables {
            for name in joints.keys() {
                if model.joint_index(name).is_none() {
                    let reason = if model.joint(name).is_some() {
                        "is not an actuated joint (fixed or mimic) of the robot"
                    } else {
                        "is not a joint of the robot"
                    };
                    return Err(ScenarioError::invalid(
                        &self.source,
                        format!("{table}.{name}"),
                        reason,
                    ));
                }
            }
        }
        let start = self.start_configuration(&model);
        for (i, &v) in start.iter().enumerate() {
            let limits = &model.actuated_joint(i).limits;
            if v < limits.lower || v > limits.upper {
                let name = &model.joint_names()[i];
                return Err(ScenarioError::invalid(
                    &self.source,
                    format!("robot.start.{name}"),
                    format!(
                        "{v} is outside the joint limits [{}, {}]",
                        limits.lower, limits.upper
                    ),
                ));
            }
        }
        Ok(model)
    }

    /// Loads the object's mesh.
    pub fn object_mesh(&self) -> Result<palpate_geometry::mesh::TriangleMesh, ScenarioError> {
        palpate_geometry::mesh::TriangleMesh::load(&self.object.mesh).map_err(|source| {
            ScenarioError::Object {
                path: self.source.clone(),
                source,
            }
        })
    }

    /// What a trial's setup would find wrong with the object at its nominal
    /// pose, given its `mesh` (the checks of [`crate::world::World`], which
    /// `palpate check` runs too): the object sunk into the table (its lowest
    /// vertex more than [`TABLE_CONTACT_TOLERANCE_M`] below the top), and a
    /// camera that sees none of it (no vertex in front of it, within its
    /// range and inside its image). Empty when both are fine.
    #[must_use]
    pub fn setup_problems(
        &self,
        mesh: &palpate_geometry::mesh::TriangleMesh,
    ) -> Vec<ScenarioError> {
        let mut p = Problems {
            path: &self.source,
            found: Vec::new(),
        };
        let world_from_object = self.world_from_object();
        let world: Vec<Point3<Real>> = mesh
            .vertices
            .iter()
            .map(|v| world_from_object * v)
            .collect();
        let lowest = world.iter().map(|v| v.z).fold(Real::INFINITY, Real::min);
        let top = self.table.top_z();
        if lowest < top - TABLE_CONTACT_TOLERANCE_M {
            p.invalid(
                "object.world_from_object",
                format!(
                    "the object is sunk into the table: its lowest point is at z = {lowest:.4} m, \
                     {:.4} m below the table top (z = {top:.4} m)",
                    top - lowest
                ),
            );
        }
        let c = &self.camera;
        let camera_from_world = c.world_from_camera.inverse();
        let (width, height) = (Real::from(c.width), Real::from(c.height));
        let seen = world.iter().any(|v| {
            let x = camera_from_world * v;
            let (u, w) = (c.fx * x.x / x.z + c.cx, c.fy * x.y / x.z + c.cy);
            (c.noise.min_range_m..=c.noise.max_range_m).contains(&x.z)
                && (0.0..width).contains(&u)
                && (0.0..height).contains(&w)
        });
        if !seen {
            p.invalid(
                "camera.world_from_camera",
                format!(
                    "the camera does not see the object: no point of it at its nominal pose \
                     lies in the image at a depth within [{}, {}] m (camera.noise.min_range_m, \
                     max_range_m)",
                    c.noise.min_range_m, c.noise.max_range_m
                ),
            );
        }
        p.found
    }

    /// The start configuration as a vector `q` of `model` (unnamed joints
    /// 0). Assumes [`Self::robot_model`] checked the names; unknown names
    /// are skipped.
    #[must_use]
    pub fn start_configuration(&self, model: &Model) -> Vec<Real> {
        let mut q = vec![0.0; model.dof()];
        apply_joints(model, &self.robot.start, &mut q);
        q
    }

    /// The object's nominal pose.
    #[must_use]
    pub fn world_from_object(&self) -> Pose {
        self.object.world_from_object.pose()
    }

    /// The palm pose of the grasp with the object at its nominal pose.
    #[must_use]
    pub fn world_from_grasp_palm(&self) -> Pose {
        self.world_from_object() * self.grasp.object_from_palm.pose()
    }

    /// The object's symmetry: as `[object] symmetry` declares it (about
    /// the vertical through `object`'s centroid), or detected from
    /// `object`'s mesh.
    #[must_use]
    pub fn object_symmetry(&self, object: &ObjectModel) -> ObjectSymmetry {
        let declared = |symmetry| ObjectSymmetry::new(symmetry, object.centroid());
        match self.object.symmetry {
            SymmetrySpec::Auto => ObjectSymmetry::detect(object, SYMMETRY_TOLERANCE_M),
            SymmetrySpec::None => ObjectSymmetry::none(),
            SymmetrySpec::Revolution => declared(Symmetry::Revolution),
            SymmetrySpec::Order(n) => declared(Symmetry::Order(n)),
        }
    }
}

/// The problems found by [`Scenario::problems`], each naming the file.
struct Problems<'a> {
    path: &'a Path,
    found: Vec<ScenarioError>,
}

impl Problems<'_> {
    fn invalid(&mut self, field: &str, reason: String) {
        self.found
            .push(ScenarioError::invalid(self.path, field, reason));
    }

    /// A problem `{v} must be {domain}` on `field` unless `ok`.
    fn check(&mut self, field: &str, v: Real, ok: bool, domain: &str) {
        if !ok {
            self.invalid(field, format!("{v} must be {domain}"));
        }
    }
}

/// Writes the values of `joints` into `q` (names unknown to `model` are
/// skipped).
pub fn apply_joints(model: &Model, joints: &JointTable, q: &mut [Real]) {
    for (name, &v) in joints {
        if let Some(i) = model.joint_index(name) {
            q[i] = v;
        }
    }
}

/// The values of `joints` as `(index in q, value)` (names unknown to
/// `model` are skipped), in the table's order.
#[must_use]
pub fn joint_pairs(model: &Model, joints: &JointTable) -> Vec<(usize, Real)> {
    joints
        .iter()
        .filter_map(|(name, &v)| model.joint_index(name).map(|i| (i, v)))
        .collect()
}

/// For `skip_serializing_if`: a switch left off is not written, so that
/// the fingerprint of a scenario that does not name it stays what it was.
#[allow(clippy::trivially_copy_pass_by_ref)] // serde passes a reference.
fn is_false(value: &bool) -> bool {
    !*value
}
