//! The likelihood on the real mug (`scenarios/objects/mug.obj`) through the
//! signed-distance grid, against the same formula evaluated with the exact
//! mesh distance and normal: pads near and far from the surface, facing it
//! at random tilts or facing away, with the mug at a random pose.

use std::path::Path;
use std::sync::Arc;

use palpate_geometry::math::{Pose, Real, Translation3, UnitQuaternion, Vector3};
use palpate_geometry::object_model::{ObjectModel, SdfOptions};
use palpate_geometry::rng::seeded_rng;
use palpate_observation::{ContactModel, ObservationParams};
use rand::RngExt;

#[test]
fn grid_likelihood_matches_the_exact_formula_on_the_mug() {
    let mug = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/objects/mug.obj");
    let object = Arc::new(ObjectModel::load(&mug, &SdfOptions::default()).unwrap());
    let params = ObservationParams {
        lambda: 20.0,
        ..ObservationParams::default()
    };
    let model = ContactModel::new(object.clone(), params.clone()).unwrap();
    let mut rng = seeded_rng(17);
    let world_from_object = Pose::new(Vector3::new(0.6, -0.1, 0.8), Vector3::new(0.3, -0.2, 1.1));

    let (mut agree, mut total, mut max_diff, mut nonzero) = (0usize, 0usize, 0.0 as Real, 0usize);
    for (p, n) in object.sample_surface(2000, &mut rng) {
        let offset = rng.random_range(-0.003..0.12);
        // Pad normal: -n tilted by up to 80 deg, or flipped to face away.
        let tilt = UnitQuaternion::new(Vector3::from_fn(|_, _| rng.random_range(-0.8..0.8)));
        let facing = if rng.random::<Real>() < 0.2 { n } else { -n };
        let pad_normal = tilt * facing;
        let rotation = UnitQuaternion::rotation_between(&Vector3::z(), &pad_normal)
            .unwrap_or_else(UnitQuaternion::identity);
        let object_from_pad =
            Pose::from_parts(Translation3::from((p + n * offset).coords), rotation);

        let grid =
            model.contact_likelihood(&(world_from_object * object_from_pad), &world_from_object);
        let (d, exact_n) = object.exact_distance_and_normal(&(p + n * offset));
        let exact = if d <= params.d_max_m && pad_normal.dot(&exact_n) < 0.0 {
            params.eta * (-params.lambda * d.max(0.0)).exp()
        } else {
            0.0
        };
        total += 1;
        if (grid > 0.0) == (exact > 0.0) {
            agree += 1;
            max_diff = max_diff.max((grid - exact).abs());
        }
        nonzero += usize::from(grid > 0.0);
    }
    let rate = agree as Real / total as Real;
    eprintln!(
        "mug: grid and exact agree on contact/no contact for {agree}/{total} pads ({nonzero} non-zero); \
         max |difference| where they agree {max_diff:.2e}"
    );
    assert!(
        nonzero > total / 3,
        "the sample must exercise the in-range branch"
    );
    assert!(rate > 0.99, "agreement {rate}");
    // lambda = 20 / m and a grid error below 1 mm: |delta p| <= 20 * 1e-3.
    assert!(max_diff < 0.02, "{max_diff}");
}
