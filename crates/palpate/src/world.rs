//! Everything a trial shares, built once from a scenario: the robot model
//! and its parts, the object model and its contact model, the robot as the belief sees it,
//! the grasp as joint vectors, and the recipe of the testbed.
//!
//! The `World` is immutable and `Sync`: trials run in parallel against one
//! world, each with its own testbed, planner and belief.

use std::sync::Arc;

use palpate_belief::ObservedRobot;
use palpate_geometry::math::{Pose, Real};
use palpate_geometry::mesh::TriangleMesh;
use palpate_geometry::object_model::ObjectModel;
use palpate_geometry::symmetry::ObjectSymmetry;
use palpate_kinematics::{Model, RobotParts};
use palpate_observation::{ContactModel, SensorLinks};
use palpate_planner::reach::{Environment, HandGoal, ReachError, ReachPlanner, ReachQuery};
use palpate_testbed::{TableBox, Testbed, TestbedSetup};

use crate::scenario::{Scenario, ScenarioError, joint_pairs};

/// Why a world could not be built from a scenario. Each names the scenario
/// file.
#[derive(Debug, thiserror::Error)]
pub enum WorldError {
    /// The scenario, its URDF or its mesh is unusable.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A part could not be built from the scenario's values.
    #[error("{path}: {part}: {source}")]
    Part {
        /// The scenario file.
        path: std::path::PathBuf,
        /// Which part (section) failed.
        part: &'static str,
        /// The crate's own error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
}

/// The shared, immutable parts of every trial of a scenario.
#[derive(Debug)]
pub struct World {
    scenario: Scenario,
    model: Arc<Model>,
    parts: Arc<RobotParts>,
    object_mesh: TriangleMesh,
    object: Arc<ObjectModel>,
    symmetry: ObjectSymmetry,
    contact_model: ContactModel,
    sensors: SensorLinks,
    robot: ObservedRobot,
    start: Vec<Real>,
    pregrasp: Vec<(usize, Real)>,
    grasp: Vec<(usize, Real)>,
    table: TableBox,
}

impl World {
    /// Builds the world, checking everything a trial will need before any
    /// trial starts.
    ///
    /// # Errors
    /// [`WorldError`] naming the scenario file and the part at fault.
    pub fn from_scenario(scenario: Scenario) -> Result<Self, WorldError> {
        let part = |part: &'static str| {
            let path = scenario.source.clone();
            move |source: Box<dyn std::error::Error + Send + Sync>| WorldError::Part {
                path: path.clone(),
                part,
                source,
            }
        };
        let model = Arc::new(scenario.robot_model()?);
        let parts = Arc::new(scenario.robot_parts(&model)?);
        let object_mesh = scenario.object_mesh()?;
        if let Some(problem) = scenario.setup_problems(&object_mesh).into_iter().next() {
            return Err(problem.into());
        }
        let object = Arc::new(
            ObjectModel::from_mesh(
                object_mesh.clone(),
                &scenario.object.mesh,
                &palpate_geometry::object_model::SdfOptions::default(),
            )
            .map_err(|e| part("object")(e.into()))?,
        );
        let symmetry = scenario.object_symmetry(&object);
        let contact_model = ContactModel::new(object.clone(), scenario.observation.clone())
            .map_err(|e| part("observation")(e.into()))?;
        let robot = ObservedRobot::new(
            model.clone(),
            parts.clone(),
            scenario.belief.link_sample_spacing_m,
        )
        .map_err(|e| part("belief")(e.into()))?;
        // The observed robot's sensors are the parts' pads.
        let sensors = SensorLinks::resolve(&model, robot.sensors())
            .map_err(|e| part("robot.chains")(e.into()))?;
        let start = scenario.start_configuration(&model);
        let pregrasp = joint_pairs(&model, &scenario.grasp.pregrasp);
        let grasp = joint_pairs(&model, &scenario.grasp.grasp);
        let table = scenario.table.testbed_box();
        Ok(Self {
            scenario,
            model,
            parts,
            object_mesh,
            object,
            symmetry,
            contact_model,
            sensors,
            robot,
            start,
            pregrasp,
            grasp,
            table,
        })
    }

    /// The scenario the world was built from.
    #[must_use]
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The robot's kinematic model.
    #[must_use]
    pub fn model(&self) -> &Arc<Model> {
        &self.model
    }

    /// The robot's parts: chains, roles, pads, the palm.
    #[must_use]
    pub fn parts(&self) -> &Arc<RobotParts> {
        &self.parts
    }

    /// The object model (signed distance, surface), object frame.
    #[must_use]
    pub fn object(&self) -> &Arc<ObjectModel> {
        &self.object
    }

    /// The object's rotational symmetry (declared, or detected from the
    /// mesh).
    #[must_use]
    pub fn symmetry(&self) -> &ObjectSymmetry {
        &self.symmetry
    }

    /// Of the object poses equivalent to `goal` under the symmetry, the
    /// one whose grasp puts the palm nearest to where the scenario's grasp
    /// puts it at the object's nominal pose (which `palpate check`
    /// verifies the arm reaches): the equivalent grasp nearest to the
    /// hand's designed one (docs/scenarios.md, "Symmetry"). `goal` itself
    /// without symmetry.
    #[must_use]
    pub fn equivalent_goal(&self, goal: Pose) -> Pose {
        self.symmetry.nearest_equivalent(
            &goal,
            &self.scenario.grasp.object_from_palm.pose(),
            &self.scenario.world_from_grasp_palm(),
            self.object.bounding_radius(),
        )
    }

    /// The contact observation model.
    #[must_use]
    pub fn contact_model(&self) -> &ContactModel {
        &self.contact_model
    }

    /// The observed sensors resolved in the model.
    #[must_use]
    pub fn sensors(&self) -> &SensorLinks {
        &self.sensors
    }

    /// The robot as the belief update sees it.
    #[must_use]
    pub fn observed_robot(&self) -> &ObservedRobot {
        &self.robot
    }

    /// The start configuration the robot withdraws to.
    #[must_use]
    pub fn start(&self) -> &[Real] {
        &self.start
    }

    /// The pre-grasp hand joints as `(index in q, value)`.
    #[must_use]
    pub fn pregrasp(&self) -> &[(usize, Real)] {
        &self.pregrasp
    }

    /// The grasp hand joints as `(index in q, value)`.
    #[must_use]
    pub fn grasp(&self) -> &[(usize, Real)] {
        &self.grasp
    }

    /// A reach planner for the robot with the scenario's parameters.
    ///
    /// # Errors
    /// [`ReachError`] when the parameters or the robot's parts are invalid.
    pub fn new_planner(&self) -> Result<ReachPlanner, ReachError> {
        ReachPlanner::new(
            self.model().clone(),
            self.parts(),
            self.scenario.planner.clone(),
        )
    }

    /// The query of a reach from `start` to the grasp's pre-grasp with the
    /// object at `goal` (the palm at `goal * object_from_palm`, the fingers
    /// at the pre-grasp), with `goal` first among the hypotheses and
    /// `others` after it, and no information-gain term.
    #[must_use]
    pub fn reach_query(
        &self,
        start: Vec<Real>,
        goal: Pose,
        others: impl IntoIterator<Item = Pose>,
        covariance_diagonal: [Real; 6],
    ) -> ReachQuery {
        let mut hypotheses = vec![goal];
        hypotheses.extend(others);
        ReachQuery {
            start,
            world_from_palm_goal: goal * self.scenario.grasp.object_from_palm.pose(),
            pregrasp: HandGoal::Joints(self.pregrasp().to_vec()),
            hypotheses,
            covariance_diagonal,
            information_gain: None,
            touch_risk: None,
        }
    }

    /// The planner's obstacles with the object at `world_from_object` (the
    /// most likely pose `p1`, never the truth).
    #[must_use]
    pub fn environment(&self, world_from_object: Pose) -> Environment {
        Environment {
            world_from_table: self.table.world_from_table,
            table_half_extents: self.table.half_extents,
            object: self.object.clone(),
            world_from_object,
        }
    }

    /// A fresh testbed with the object at the scenario's nominal pose (the
    /// truth of the experiment), the robot at the start configuration.
    ///
    /// # Errors
    /// [`WorldError`] when the testbed cannot be built.
    pub fn new_testbed(&self) -> Result<Testbed, WorldError> {
        let mut testbed = Testbed::new(TestbedSetup {
            model: self.model.clone(),
            parts: self.parts.clone(),
            world_from_base: Pose::identity(),
            object_mesh: self.object_mesh.clone(),
            world_from_object_true: self.scenario.world_from_object(),
            table: self.table.clone(),
            params: self.scenario.testbed.clone(),
        })
        .map_err(|e| WorldError::Part {
            path: self.scenario.source.clone(),
            part: "testbed",
            source: e.into(),
        })?;
        testbed
            .set_configuration(&self.start)
            .map_err(|e| WorldError::Part {
                path: self.scenario.source.clone(),
                part: "robot.start",
                source: e.into(),
            })?;
        Ok(testbed)
    }
}
