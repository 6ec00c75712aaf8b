//! Where a touch is read (`BeliefParams::touch_reading`): a chain that
//! touched the object with the side of its link, the pad facing along the
//! surface, reads `h = 0` at its pad, so the pad reading (Section IV-A)
//! gives the pose that explains the touch the likelihood floor and moves
//! the weight to a pose the pad faces instead; read on the chain, both
//! poses explain it.

mod common;

use common::{HALF_BOX, INDEX, RADIUS, fixture, no_resampling, object_at, straight};
use palpate_belief::{Belief, BeliefParams, Evidence, TouchReading, update};
use palpate_geometry::math::Pose;
use palpate_geometry::rng::seeded_rng;

/// 20 poses about `centre`, 2.5 mm apart along z, any yaw (the cylinder is
/// symmetric about its axis).
fn column(centre: [f64; 3]) -> Vec<Pose> {
    (0..20)
        .map(|i| {
            let dz = f64::from(i) * 0.0025 - 0.025;
            object_at([centre[0], centre[1], centre[2] + dz], f64::from(i))
        })
        .collect()
}

/// The share of weight left on the first 20 particles after `evidence`.
fn share_of_first(poses: Vec<Pose>, evidence: &Evidence, touch_reading: TouchReading) -> f64 {
    let params = BeliefParams {
        touch_reading,
        ..no_resampling()
    };
    let mut belief = Belief::from_particles(poses).expect("particles");
    update(
        &mut belief,
        evidence,
        &fixture().robot,
        &fixture().contact_model,
        &params,
        &mut seeded_rng(3),
    )
    .expect("an update");
    belief.normalized_weights()[..20].iter().sum()
}

#[test]
fn a_touch_with_the_side_of_the_link_is_explained_when_read_on_the_chain() {
    // The box moves along +y and stops at y = 0 with its +y face on
    // cylinder A; its pad (the +x face) faces cylinder B, 1 mm away.
    let stop = [0.3, 0.0, 0.1];
    let side = [stop[0], stop[1] + HALF_BOX + RADIUS, stop[2]];
    let front = [stop[0] + HALF_BOX + RADIUS + 0.001, stop[1], stop[2]];
    let evidence = Evidence {
        traversed: straight([stop[0], stop[1] - 0.15, stop[2]], stop, 60),
        contacts: vec![INDEX],
    };
    let mut poses = column(side);
    poses.extend(column(front));
    let on_pad = share_of_first(poses.clone(), &evidence, TouchReading::Pad);
    let on_chain = share_of_first(poses, &evidence, TouchReading::Chain);
    assert!(
        on_pad < 1e-3,
        "the pad reading keeps {on_pad} on the side pose"
    );
    // Read on the chain, A touches (d = 0, h = eta) and B is 1 mm from
    // the pad: about equal.
    assert!(
        (0.3..0.7).contains(&on_chain),
        "the chain reading keeps {on_chain}"
    );
}

#[test]
fn a_touch_on_the_pad_reads_the_same_either_way() {
    // The box moves along +x and stops with its pad on cylinder B.
    let stop = [0.3, 0.0, 0.1];
    let front = [stop[0] + HALF_BOX + RADIUS, stop[1], stop[2]];
    let far = [stop[0] + HALF_BOX + RADIUS + 0.02, stop[1], stop[2]];
    let evidence = Evidence {
        traversed: straight([stop[0] - 0.15, stop[1], stop[2]], stop, 60),
        contacts: vec![INDEX],
    };
    let mut poses = column(front);
    poses.extend(column(far));
    let on_pad = share_of_first(poses.clone(), &evidence, TouchReading::Pad);
    let on_chain = share_of_first(poses, &evidence, TouchReading::Chain);
    assert!(on_pad > 0.9, "{on_pad}");
    assert!(
        (on_pad - on_chain).abs() < 0.05,
        "{on_pad} against {on_chain}"
    );
}
