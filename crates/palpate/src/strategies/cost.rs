//! A cost term made into the planner's query: the information-gain term
//! (the contact model and the sensed links) or the touch risk (a fresh
//! draw from the belief) on top of the plain reach query.

use palpate_belief::{Belief, BeliefError, draw_particles};
use palpate_geometry::math::{Pose, Real};
use palpate_geometry::rng::SeededRng;
use palpate_planner::reach::{InformationGain, ReachQuery, TouchRisk};

use super::spec::CostTerm;
use crate::world::World;

/// The query of a reach from `start` to the grasp at `goal`, `others`
/// the hypotheses J compares against, with `cost`'s term. The touch risk
/// takes one uniform draw of `rng`; the other terms none.
///
/// # Errors
/// When `belief` has no particles (the touch risk's draw).
pub fn reach_query(
    cost: CostTerm,
    world: &World,
    belief: &Belief,
    rng: &mut SeededRng,
    start: &[Real],
    goal: Pose,
    others: impl IntoIterator<Item = Pose>,
) -> Result<ReachQuery, BeliefError> {
    let touch_risk = match cost {
        CostTerm::TouchRisk => Some(touch_risk(world, belief, rng)?),
        CostTerm::Plain | CostTerm::InformationGain => None,
    };
    Ok(ReachQuery {
        information_gain: (cost == CostTerm::InformationGain).then(|| InformationGain {
            contact_model: world.contact_model().clone(),
            sensors: world.sensors().clone(),
        }),
        touch_risk,
        ..world.reach_query(start.to_vec(), goal, others, belief.covariance_diagonal())
    })
}

/// The touch risk: the scenario's `touch_risk` price against a draw of its
/// `touch_risk.particles` from `belief` by weight.
fn touch_risk(
    world: &World,
    belief: &Belief,
    rng: &mut SeededRng,
) -> Result<TouchRisk, BeliefError> {
    let spec = &world.scenario().touch_risk;
    let draw = draw_particles(belief, spec.particles, rng)?;
    Ok(TouchRisk {
        object: world.object().clone(),
        world_from_objects: draw.poses().to_vec(),
        metres_per_touch: spec.metres_per_touch,
    })
}
