//! Named chains: explicit base/tip chains and chains by joint-name prefix,
//! on the test hand and on the Justin robot of the scenarios.

mod common;

use std::path::PathBuf;

use palpate_kinematics::{KinematicsError, Model};

#[test]
fn chains_by_prefix_on_the_tree_hand() {
    let model = common::load("tree_hand.urdf");
    let index = model.chain_by_prefix("index").unwrap();
    let names: Vec<&str> = index.links.iter().map(|&l| model.link_name(l)).collect();
    assert_eq!(
        names,
        [
            "index_link_0",
            "index_link_1",
            "index_link_2",
            "index_link_3",
            "index_tip"
        ]
    );
    // index_joint_3 mimics index_joint_2: only the three actuated joints.
    let expected: Vec<usize> = (0..3)
        .map(|i| model.joint_index(&format!("index_joint_{i}")).unwrap())
        .collect();
    assert_eq!(index.joints, expected);
    assert_eq!(index.q_range(), Some(expected[0]..expected[2] + 1));
    assert!(index.contains_link(model.link_index("index_tip").unwrap()));

    let explicit = model.chain_between("index", "palm", "index_tip").unwrap();
    assert_eq!(explicit, index);
    // The arm from the base to the palm holds the lift and the wrist.
    let arm = model.chain_between("arm", "base_link", "palm").unwrap();
    assert_eq!(arm.joints, [0, 1]);
}

#[test]
fn chain_errors_name_the_chain() {
    let model = common::load("tree_hand.urdf");
    let err = model.chain_between("x", "index_tip", "palm").unwrap_err();
    assert!(matches!(err, KinematicsError::Chain { .. }) && err.to_string().contains("`x`"));
    assert!(
        model
            .chain_between("x", "palm", "nowhere")
            .unwrap_err()
            .to_string()
            .contains("nowhere")
    );
    assert!(model.chain_by_prefix("pinky").is_err());
}

#[test]
fn justin_chains_cover_the_configuration_in_contract_order() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/robots/justin.urdf");
    let model = Model::from_urdf_path(&path).unwrap();
    assert_eq!(model.dof(), 21);
    let chains = model
        .chains_by_prefix(&["torso", "arm", "thumb", "index", "middle", "ring"])
        .unwrap();
    let ranges: Vec<_> = chains.iter().map(|c| c.q_range().unwrap()).collect();
    assert_eq!(ranges, [0..2, 2..9, 9..12, 12..15, 15..18, 18..21]);
    for finger in &chains[2..] {
        let tip = model.link_name(*finger.links.last().unwrap());
        assert_eq!(tip, format!("{}_tip", finger.name));
    }
    let arm_links: Vec<&str> = chains[1]
        .links
        .iter()
        .map(|&l| model.link_name(l))
        .collect();
    assert_eq!(arm_links.first(), Some(&"arm_link_1"));
    assert_eq!(arm_links.last(), Some(&"arm_link_7"));
}
