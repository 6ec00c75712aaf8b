//! The setup of a trial fits its belief on an ordinary view of the mug
//! (docs/fit.md): a calibration error of Table I's size whose seed once
//! made the fit report "only 20 of 200 fits explained the cloud", although
//! the 20 fits that found the pose agreed on it to half a degree.

use std::path::Path;

use palpate::calibration;
use palpate::scenario::{Scenario, TrialSpec};
use palpate::trial::initial_belief;
use palpate::world::World;
use palpate_geometry::rng::{derive_seed, seeded_rng};

#[test]
fn a_view_with_few_fits_on_the_handle_still_fits() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/justin_mug.toml");
    let mut scenario = Scenario::load(&path).unwrap();
    // Trial 2's error with another seed, as a 13th trial (the scenario's
    // own table stays Table I's twelve).
    scenario.trials.push(TrialSpec {
        linear_m: 0.05343,
        angular: 0.012268,
        seed: 113,
    });
    // 200 particles are the 200 full fits the failure was about, without
    // the refits that 10,000 would add (too slow for a dev-profile test).
    scenario.belief.particles = 200;
    let index = scenario.trials.len() - 1;
    let world = World::from_scenario(scenario).unwrap();
    let scenario = world.scenario();
    let testbed = world.new_testbed().unwrap();
    // The stream run_trial hands to initial_belief; its first draws are the
    // error transform, repeated here to know where the object appears.
    let mut rng = seeded_rng(derive_seed(derive_seed(scenario.seed, 113), 0));
    let centroid = world.object().centroid();
    let error = calibration::error_transform(
        0.05343,
        0.012268,
        &(scenario.world_from_object() * centroid),
        &mut rng.clone(),
    );
    let (belief, _) =
        initial_belief(&world, &testbed, index, &mut rng).unwrap_or_else(|e| panic!("{e:?}"));

    // The believed frame shows the mug at error * world_from_object; the
    // calibration prior spreads the particles by 3 cm and 0.3 rad, so their
    // mean is within a few millimetres and hundredths of a radian of it. A
    // belief seeded by fits that turned the seen handle away would be tens
    // of degrees off.
    let truth = error * scenario.world_from_object();
    let mean = belief.mean_pose();
    let linear = (mean * centroid - truth * centroid).norm();
    let angular = mean.rotation.angle_to(&truth.rotation);
    assert!(linear < 0.01, "mean {linear} m from the truth");
    assert!(angular < 0.1, "mean {angular} rad from the truth");
}
