//! Criterion benches of the Justin-like robot (`scenarios/robots/justin.urdf`,
//! 21 DoF): forward kinematics of every link, the geometric Jacobian of the
//! index fingertip, and an arm IK solve for a reachable palm pose.
//!
//! Run: `cargo bench -p palpate_kinematics --bench kinematics`.

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Matrix6xX;
use palpate_geometry::math::{Point3, Pose};
use palpate_geometry::rng::seeded_rng;
use palpate_kinematics::{IkOptions, IkProblem, Model, solve_ik};

fn justin() -> Model {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/robots/justin.urdf");
    Model::from_urdf_path(&path).expect("justin.urdf loads")
}

fn benches(c: &mut Criterion) {
    let model = justin();
    let mut q = vec![0.0; model.dof()];
    model.random_configuration(&mut seeded_rng(1), &mut q);
    let mut scratch = model.new_scratch();
    let tip = model.link_index("index_tip").expect("index_tip");

    c.bench_function("justin_fk_all_links", |b| {
        b.iter(|| {
            model
                .forward_kinematics(black_box(&q), &mut scratch)
                .expect("finite q");
            black_box(scratch.world_from_link(tip));
        });
    });

    model
        .forward_kinematics(&q, &mut scratch)
        .expect("finite q");
    let mut jacobian = Matrix6xX::zeros(model.dof());
    c.bench_function("justin_jacobian_index_tip", |b| {
        b.iter(|| {
            model.jacobian(&scratch, black_box(tip), &Point3::origin(), &mut jacobian);
            black_box(&jacobian);
        });
    });

    c.bench_function("justin_fk_and_jacobian_index_tip", |b| {
        b.iter(|| {
            model
                .forward_kinematics(black_box(&q), &mut scratch)
                .expect("finite q");
            model.jacobian(&scratch, tip, &Point3::origin(), &mut jacobian);
            black_box(&jacobian);
        });
    });

    // IK of the palm on the arm joints, from q towards the pose of another
    // random configuration (reachable by construction).
    let palm = model.link_index("palm").expect("palm");
    let arm = model.chain_by_prefix("arm").expect("arm chain");
    let mut goal = q.clone();
    let mut other = vec![0.0; model.dof()];
    model.random_configuration(&mut seeded_rng(2), &mut other);
    for &j in &arm.joints {
        goal[j] = other[j];
    }
    let problem = IkProblem {
        link: palm,
        link_from_tool: Pose::identity(),
        world_from_target: model.world_from_link(&goal, palm).expect("finite q"),
        active_joints: arm.joints.clone(),
        seed: q.clone(),
    };
    let options = IkOptions::default();
    c.bench_function("justin_ik_palm_arm", |b| {
        b.iter(|| {
            let outcome = solve_ik(&model, black_box(&problem), &options, &mut seeded_rng(3));
            black_box(outcome.expect("well-formed problem"));
        });
    });
}

criterion_group!(kinematics, benches);
criterion_main!(kinematics);
