//! A finger sweeping through a thin wall must remove the particles that put
//! the wall in its way. The first penetration test checked robot surface
//! samples for a signed distance below -3 mm; in a 4 mm wall no point is
//! ever more than 2 mm deep, so a finger could pass straight through the
//! mug's 5 mm walls unpenalised. The test now checks the object's surface
//! samples against the robot's swept volume; this fixture is the wall.

mod common;

use std::path::Path;
use std::sync::Arc;

use common::{fixture, no_resampling, object_at, straight};
use palpate_belief::{Belief, Evidence, update};
use palpate_geometry::object_model::{ObjectModel, SdfOptions, primitives};
use palpate_geometry::rng::seeded_rng;
use palpate_observation::{ContactModel, ObservationParams};

#[test]
fn a_sweep_through_a_thin_wall_removes_the_wall_in_its_way() {
    let f = fixture();
    // A 4 mm thick, 10 x 10 cm plate in the object's xz plane.
    let plate = primitives::cuboid([0.05, 0.002, 0.05]);
    let options = SdfOptions {
        cell_size_m: 0.002,
        margin_m: 0.05,
        ..SdfOptions::default()
    };
    let object = ObjectModel::from_mesh(plate, Path::new("<plate>"), &options).unwrap();
    let observation = ObservationParams::default();
    let contact_model = ContactModel::new(Arc::new(object), observation).unwrap();
    // Particle 0: the plate across the finger's path (y = 0.4); particle 1:
    // the same plate 20 cm to the side.
    let poses = vec![
        object_at([0.3, 0.4, 0.1], 0.0),
        object_at([0.3, 0.4, 0.3], 0.0),
    ];
    let mut belief = Belief::from_particles(poses).unwrap();
    // The finger moves along +y through y = 0.4, no contact.
    let evidence = Evidence {
        traversed: straight([0.3, 0.3, 0.1], [0.3, 0.5, 0.1], 40),
        contacts: vec![],
    };
    let report = update(
        &mut belief,
        &evidence,
        &f.robot,
        &contact_model,
        &no_resampling(),
        &mut seeded_rng(1),
    )
    .unwrap();
    assert!(!report.collapsed);
    let w = belief.normalized_weights();
    assert!(w[0] < 1e-6, "the wall in the way kept weight {}", w[0]);
}
