//! How often the initial fit fails on the scenario's view of the mug, over
//! setups with calibration errors drawn uniformly in 2-7 cm and 0.003-0.06
//! (the range around Table I's errors), and how accurate it is when it
//! succeeds: the measurement behind docs/fit.md.
//!
//! Each setup is what `palpate trial` does before its strategies run: the
//! same seed derivation, error transform, capture and fit as
//! `trial::initial_belief` (without the calibration prior's spread, which
//! is not the fit's), so a failure here is a `setup: fit:` error there.
//!
//! Usage (release, from the workspace root):
//! `cargo run --release -p palpate --example fit_rate -- [SETUPS] [SEED]`
//! (defaults 300 and 1). Prints one line per failed setup and per setup
//! whose particles are more than 1 cm or 5 deg off, then the failure
//! rate, the spread over setups of the fits that explained the cloud and of
//! those accepted, and the particles' median error against the true pose.

use std::path::Path;
use std::time::Instant;

use palpate::calibration;
use palpate::scenario::{Scenario, TrialSpec};
use palpate::world::World;
use palpate_belief::fit::fit_particles;
use palpate_geometry::math::{Point3, Real};
use palpate_geometry::rng::{derive_seed, seeded_rng};
use rand::RngExt;

/// A setup whose particles' median error exceeds this (m) is listed.
const POOR_FIT_M: Real = 0.01;
/// Or this (rad, 5 deg).
const POOR_FIT_RAD: Real = 0.087;

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let setups: usize = args.next().map_or(Ok(300), |a| a.parse())?;
    let seed: u64 = args.next().map_or(Ok(1), |a| a.parse())?;
    let world = World::from_scenario(Scenario::load(Path::new("scenarios/justin_mug.toml"))?)?;
    let testbed = world.new_testbed()?;
    let scenario = world.scenario();
    let centroid = world.object().centroid();
    let mut draw = seeded_rng(seed);
    let mut failures = 0usize;
    let (mut explained, mut accepted) = (Vec::new(), Vec::new());
    let (mut linear_errors, mut angular_errors) = (Vec::new(), Vec::new());
    let started = Instant::now();
    for k in 0..setups {
        let spec = TrialSpec {
            linear_m: draw.random_range(0.02..0.07),
            angular: draw.random_range(0.003..0.06),
            seed: draw.random::<u64>(),
        };
        // The streams of trial::run_trial and initial_belief.
        let trial_seed = derive_seed(scenario.seed, spec.seed);
        let mut rng = seeded_rng(derive_seed(trial_seed, 0));
        let centre = scenario.world_from_object() * centroid;
        let error = calibration::error_transform(spec.linear_m, spec.angular, &centre, &mut rng);
        let camera = scenario.camera_with_seed(rng.random::<u64>());
        let capture = testbed.capture(&camera, &error)?;
        let cloud = capture
            .cloud_in_camera
            .transformed(&capture.world_from_camera_believed);
        let eye = Point3::from(capture.world_from_camera_believed.translation.vector);
        let fit = match fit_particles(
            &cloud,
            &eye,
            world.object().as_ref(),
            scenario.belief.particles,
            &scenario.fit,
            &mut rng,
        ) {
            Ok(fit) => fit,
            Err(e) => {
                failures += 1;
                println!(
                    "setup {k}: linear_m = {:.5}, angular = {:.6}, seed = {}: {e}",
                    spec.linear_m, spec.angular, spec.seed
                );
                continue;
            }
        };
        explained.push(fit.fits_explained as Real);
        accepted.push(fit.fits_accepted as Real);
        // The believed frame shows the object at error * world_from_object
        // (calibration's module doc): that is the pose the fit should find.
        let truth = error * scenario.world_from_object();
        let mut linear: Vec<Real> = fit
            .particles
            .iter()
            .map(|p| (p * centroid - truth * centroid).norm())
            .collect();
        let mut angular: Vec<Real> = fit
            .particles
            .iter()
            .map(|p| p.rotation.angle_to(&truth.rotation))
            .collect();
        let (linear, angular) = (median(&mut linear), median(&mut angular));
        // Worth a look: the belief is not on the pose the cloud shows.
        if linear > POOR_FIT_M || angular > POOR_FIT_RAD {
            println!(
                "setup {k}: linear_m = {:.5}, angular = {:.6}, seed = {}: median particle \
                 {:.1} mm, {:.1} deg off ({} explained, {} accepted)",
                spec.linear_m,
                spec.angular,
                spec.seed,
                linear * 1e3,
                angular.to_degrees(),
                fit.fits_explained,
                fit.fits_accepted
            );
        }
        linear_errors.push(linear);
        angular_errors.push(angular);
    }
    println!(
        "{failures} of {setups} setups failed ({:.1} %), {:.0} s",
        100.0 * failures as Real / setups as Real,
        started.elapsed().as_secs_f64()
    );
    println!(
        "of the {} that succeeded (min / median / max over setups):",
        explained.len()
    );
    for (what, values, scale) in [
        ("full fits explaining the cloud", &mut explained, 1.0),
        ("full fits accepted", &mut accepted, 1.0),
        ("particles' median error (mm)", &mut linear_errors, 1e3),
        (
            "particles' median error (deg)",
            &mut angular_errors,
            Real::to_degrees(1.0),
        ),
    ] {
        if values.is_empty() {
            continue;
        }
        values.sort_by(Real::total_cmp);
        println!(
            "  {what}: {:.1} / {:.1} / {:.1}",
            values[0] * scale,
            median(values) * scale,
            values[values.len() - 1] * scale
        );
    }
    Ok(())
}

/// The median of `values` (sorted in place); `values` is not empty.
fn median(values: &mut [Real]) -> Real {
    values.sort_by(Real::total_cmp);
    values[values.len() / 2]
}
