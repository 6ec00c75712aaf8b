//! The robot's parts as the scenario names them: its chains (torso, arm,
//! fingers, palm, or whatever a robot has), what each one does, the palm
//! link and the fingertip pad frames, resolved once against a [`Model`]
//! into a typed map that every crate takes instead of matching link or
//! joint names.
//!
//! A chain is the path from a `base` link (excluded) down to a `tip` link
//! (included), as [`Model::chain_between`] forms it. Its role decides its
//! gains, its torque guard and which roadmap plans it (torso and arm in the
//! arm's roadmap, fingers in the hand's). Every actuated joint belongs to
//! exactly one chain and every link to at most one; a link in no chain
//! counts as the chain of the nearest moving joint above it, and links fixed
//! to the root (the base) cannot report a contact.

use serde::{Deserialize, Serialize};

use crate::chain::Chain;
use crate::error::KinematicsError;
use crate::model::{JointMotion, LinkId, Model};

/// Index of a chain in a [`RobotParts`] (the order of the scenario's
/// `[[robot.chains]]`). Contacts and evidence carry it; reports turn it into
/// the chain's name with [`RobotParts::name`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct ChainId(pub usize);

/// What a chain is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ChainRole {
    /// A torso: planned with the arm, torso gains and guard.
    Torso,
    /// An arm: planned in the arm's roadmap, arm gains and guard.
    Arm,
    /// A finger: planned in the hand's roadmap, finger gains and guard,
    /// closed by the grasp.
    Finger,
    /// The palm: rigid (no actuated joint); a contact source of its own.
    Palm,
}

impl ChainRole {
    /// True for the roles the arm's roadmap plans (torso and arm).
    #[must_use]
    pub fn is_arm(self) -> bool {
        matches!(self, Self::Torso | Self::Arm)
    }

    /// True for the parts of the hand (fingers and palm).
    #[must_use]
    pub fn is_hand(self) -> bool {
        matches!(self, Self::Finger | Self::Palm)
    }
}

fn yes() -> bool {
    true
}

/// One chain as the scenario writes it (`[[robot.chains]]`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChainSpec {
    /// The chain's name, unique; reports and records use it.
    pub name: String,
    /// The link above the chain (not part of it).
    pub base: String,
    /// The chain's last link.
    pub tip: String,
    /// What the chain is for.
    pub role: ChainRole,
    /// The fingertip pad frame the observation model reads (a link of the
    /// chain whose origin is the pad and whose +z is the pad's outward
    /// normal), if the chain carries one. Default none.
    #[serde(default)]
    pub pad: Option<String>,
    /// True when the chain's joints carry torque guards (the testbed stops
    /// on them). Default true.
    #[serde(default = "yes")]
    pub guarded: bool,
    /// True when a touch on the chain is reported as a contact with the
    /// chain's name. Default true.
    #[serde(default = "yes")]
    pub contact: bool,
}

/// One resolved chain.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Part {
    /// Its id.
    pub id: ChainId,
    /// Its name.
    pub name: String,
    /// Its role.
    pub role: ChainRole,
    /// Its joints (indices in `q`) and links.
    pub chain: Chain,
    /// Its pad frame, if any.
    pub pad: Option<LinkId>,
    /// True when its joints carry torque guards.
    pub guarded: bool,
    /// True when a touch on it is reported as a contact.
    pub contact: bool,
}

/// The robot's parts resolved against one [`Model`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RobotParts {
    palm: LinkId,
    parts: Vec<Part>,
    chain_of_link: Vec<Option<ChainId>>,
    chain_of_joint: Vec<ChainId>,
}

impl RobotParts {
    /// Resolves the palm link and the chain specs in `model`.
    ///
    /// # Errors
    /// [`KinematicsError::Part`] naming the field (`robot.palm`,
    /// `robot.chains[2].tip`, ...): an unknown link, a tip not below its
    /// base, a duplicate name, a link or joint in two chains, an actuated
    /// joint in none, a rigid chain with joints or a moving one without, a
    /// pad outside its chain.
    pub fn resolve(
        model: &Model,
        palm: &str,
        specs: &[ChainSpec],
    ) -> Result<Self, KinematicsError> {
        let err = |field: String, reason: String| KinematicsError::Part {
            file: model.source().to_owned(),
            field,
            reason,
        };
        let link = |field: String, name: &str| {
            model
                .link_index(name)
                .ok_or_else(|| err(field, format!("no link named `{name}`")))
        };
        let palm = link("robot.palm".into(), palm)?;
        let mut parts: Vec<Part> = Vec::with_capacity(specs.len());
        let mut chain_of_link: Vec<Option<ChainId>> = vec![None; model.link_count()];
        let mut chain_of_joint: Vec<Option<ChainId>> = vec![None; model.dof()];
        for (i, spec) in specs.iter().enumerate() {
            let field = |f: &str| format!("robot.chains[{i}].{f}");
            let id = ChainId(i);
            if parts.iter().any(|p| p.name == spec.name) {
                return Err(err(
                    field("name"),
                    format!("`{}` is named twice", spec.name),
                ));
            }
            link(field("base"), &spec.base)?;
            link(field("tip"), &spec.tip)?;
            let chain = model
                .chain_between(&spec.name, &spec.base, &spec.tip)
                .map_err(|e| err(field("tip"), e.to_string()))?;
            match (spec.role, chain.joints.is_empty()) {
                (ChainRole::Palm, false) => {
                    return Err(err(
                        field("role"),
                        "a palm chain has no actuated joint".into(),
                    ));
                }
                (ChainRole::Torso | ChainRole::Arm | ChainRole::Finger, true) => {
                    return Err(err(
                        field("role"),
                        format!("a {:?} chain needs an actuated joint", spec.role),
                    ));
                }
                _ => {}
            }
            for &l in &chain.links {
                if let Some(other) = chain_of_link[l.0] {
                    return Err(err(
                        field("tip"),
                        format!(
                            "link `{}` is already in chain `{}`",
                            model.link_name(l),
                            parts[other.0].name
                        ),
                    ));
                }
                chain_of_link[l.0] = Some(id);
            }
            // Only the joints between the chain's links belong to it: a
            // mimic joint's leader elsewhere is not this chain's joint.
            for &l in &chain.links {
                let joint = model
                    .parent_joint(l)
                    .expect("a chain link has a parent joint");
                if let JointMotion::Actuated { index } = joint.motion {
                    chain_of_joint[index] = Some(id);
                }
            }
            let pad = match &spec.pad {
                None => None,
                Some(name) => {
                    let pad = link(field("pad"), name)?;
                    if !chain.contains_link(pad) {
                        return Err(err(
                            field("pad"),
                            format!("link `{name}` is not in the chain"),
                        ));
                    }
                    Some(pad)
                }
            };
            parts.push(Part {
                id,
                name: spec.name.clone(),
                role: spec.role,
                chain,
                pad,
                guarded: spec.guarded,
                contact: spec.contact,
            });
        }
        let chain_of_joint = chain_of_joint
            .iter()
            .enumerate()
            .map(|(q, c)| {
                c.ok_or_else(|| {
                    err(
                        "robot.chains".into(),
                        format!("actuated joint `{}` is in no chain", model.joint_names()[q]),
                    )
                })
            })
            .collect::<Result<Vec<ChainId>, _>>()?;
        let chain_of_link = inherit_chains(model, chain_of_link, &chain_of_joint);
        Ok(Self {
            palm,
            parts,
            chain_of_link,
            chain_of_joint,
        })
    }

    /// The palm link: the frame the grasp is given in.
    #[must_use]
    pub fn palm(&self) -> LinkId {
        self.palm
    }

    /// Every chain, in id order.
    #[must_use]
    pub fn parts(&self) -> &[Part] {
        &self.parts
    }

    /// The chain `id`.
    ///
    /// # Panics
    /// If `id` is not a chain of these parts.
    #[must_use]
    pub fn part(&self, id: ChainId) -> &Part {
        &self.parts[id.0]
    }

    /// The name of chain `id`.
    ///
    /// # Panics
    /// If `id` is not a chain of these parts.
    #[must_use]
    pub fn name(&self, id: ChainId) -> &str {
        &self.parts[id.0].name
    }

    /// The chain named `name`.
    #[must_use]
    pub fn id(&self, name: &str) -> Option<ChainId> {
        self.parts.iter().find(|p| p.name == name).map(|p| p.id)
    }

    /// The chain `link` belongs to: its own, or for a link in no chain the
    /// chain of the nearest moving joint above it; `None` for links fixed to
    /// the root (the base).
    #[must_use]
    pub fn chain_of_link(&self, link: LinkId) -> Option<ChainId> {
        self.chain_of_link[link.0]
    }

    /// The chain a touch on `link` is reported as: its chain when that
    /// chain reports contacts, else `None`.
    #[must_use]
    pub fn contact_chain_of_link(&self, link: LinkId) -> Option<ChainId> {
        self.chain_of_link(link).filter(|&c| self.part(c).contact)
    }

    /// The chain of the actuated joint `q[index]`.
    ///
    /// # Panics
    /// If `index` is not below the model's dof.
    #[must_use]
    pub fn chain_of_joint(&self, index: usize) -> ChainId {
        self.chain_of_joint[index]
    }

    /// The actuated joints (indices in `q`, ascending) of the chains whose
    /// role satisfies `keep`.
    #[must_use]
    pub fn joints_where(&self, keep: impl Fn(ChainRole) -> bool) -> Vec<usize> {
        let mut joints: Vec<usize> = self
            .parts
            .iter()
            .filter(|p| keep(p.role))
            .flat_map(|p| p.chain.joints.iter().copied())
            .collect();
        joints.sort_unstable();
        joints.dedup();
        joints
    }

    /// The chains of role `role`, in id order.
    pub fn with_role(&self, role: ChainRole) -> impl Iterator<Item = &Part> {
        self.parts.iter().filter(move |p| p.role == role)
    }

    /// The chains that carry a pad, with the pad link, in id order.
    pub fn pads(&self) -> impl Iterator<Item = (&Part, LinkId)> {
        self.parts.iter().filter_map(|p| p.pad.map(|pad| (p, pad)))
    }

    /// The finger chains that carry a pad, with the pad link, in id order:
    /// the first is the thumb, which opposes the others.
    pub fn fingers(&self) -> impl Iterator<Item = (&Part, LinkId)> {
        self.pads()
            .filter(|(part, _)| part.role == ChainRole::Finger)
    }
}

/// `chain_of_link` with every link in no chain given the chain of the
/// nearest moving joint above it (a mimic joint's: its leader's), so that
/// every crate attributes a touch on such a link alike. Links with no
/// moving joint above them (fixed to the root) stay in none.
fn inherit_chains(
    model: &Model,
    mut chain_of_link: Vec<Option<ChainId>>,
    chain_of_joint: &[ChainId],
) -> Vec<Option<ChainId>> {
    for (l, chain) in chain_of_link.iter_mut().enumerate() {
        if chain.is_some() {
            continue;
        }
        let mut link = LinkId(l);
        while let Some(joint) = model.parent_joint(link) {
            match joint.motion {
                JointMotion::Actuated { index } | JointMotion::Mimic { leader: index, .. } => {
                    *chain = Some(chain_of_joint[index]);
                    break;
                }
                JointMotion::Fixed => link = joint.parent,
            }
        }
    }
    chain_of_link
}

#[cfg(test)]
mod tests {
    use super::*;

    const HAND: &str = r#"<robot name="h">
      <link name="base"/><link name="upper"/><link name="palm"/>
      <link name="f1"/><link name="f1_tip"/><link name="f2"/>
      <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
        <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="5" velocity="1"/></joint>
      <joint name="wrist" type="fixed"><parent link="upper"/><child link="palm"/></joint>
      <joint name="a" type="revolute"><parent link="palm"/><child link="f1"/>
        <axis xyz="0 1 0"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint>
      <joint name="a_tip" type="fixed"><parent link="f1"/><child link="f1_tip"/></joint>
      <joint name="b" type="revolute"><parent link="palm"/><child link="f2"/>
        <axis xyz="0 1 0"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint>
    </robot>"#;

    fn spec(name: &str, base: &str, tip: &str, role: ChainRole) -> ChainSpec {
        ChainSpec {
            name: name.into(),
            base: base.into(),
            tip: tip.into(),
            role,
            pad: None,
            guarded: true,
            contact: true,
        }
    }

    fn specs() -> Vec<ChainSpec> {
        let mut f1 = spec("one", "palm", "f1_tip", ChainRole::Finger);
        f1.pad = Some("f1_tip".into());
        vec![
            spec("arm", "base", "upper", ChainRole::Arm),
            spec("palm", "upper", "palm", ChainRole::Palm),
            f1,
            spec("two", "palm", "f2", ChainRole::Finger),
        ]
    }

    #[test]
    fn resolves_chains_links_joints_and_pads() {
        let model = Model::from_urdf_str(HAND, None).unwrap();
        let parts = RobotParts::resolve(&model, "palm", &specs()).unwrap();
        let link = |n: &str| model.link_index(n).unwrap();
        assert_eq!(parts.palm(), link("palm"));
        assert_eq!(parts.chain_of_link(link("base")), None);
        assert_eq!(parts.chain_of_link(link("palm")), Some(ChainId(1)));
        assert_eq!(parts.chain_of_link(link("f1_tip")), Some(ChainId(2)));
        assert_eq!(parts.chain_of_joint(0), ChainId(0));
        assert_eq!(parts.chain_of_joint(2), ChainId(3));
        assert_eq!(parts.joints_where(ChainRole::is_arm), vec![0]);
        assert_eq!(parts.joints_where(|r| r == ChainRole::Finger), vec![1, 2]);
        let pads: Vec<_> = parts.pads().map(|(p, l)| (p.name.as_str(), l)).collect();
        assert_eq!(pads, vec![("one", link("f1_tip"))]);
        assert_eq!(parts.id("two"), Some(ChainId(3)));
        assert_eq!(parts.name(ChainId(2)), "one");
    }

    #[test]
    fn a_joint_in_no_chain_is_an_error_naming_it() {
        let model = Model::from_urdf_str(HAND, None).unwrap();
        let mut s = specs();
        s.pop();
        let err = RobotParts::resolve(&model, "palm", &s).unwrap_err();
        assert!(matches!(&err, KinematicsError::Part { field, .. } if field == "robot.chains"));
        assert!(err.to_string().contains("`b`"), "{err}");
    }

    #[test]
    fn overlapping_chains_unknown_links_and_stray_pads_name_the_field() {
        let model = Model::from_urdf_str(HAND, None).unwrap();
        let field_of = |s: &[ChainSpec], palm: &str| match RobotParts::resolve(&model, palm, s) {
            Err(KinematicsError::Part { field, .. }) => field,
            other => panic!("expected a part error, got {other:?}"),
        };
        assert_eq!(field_of(&specs(), "hand"), "robot.palm");
        let mut s = specs();
        s[3].tip = "f1".into();
        assert_eq!(field_of(&s, "palm"), "robot.chains[3].tip");
        let mut s = specs();
        s[3].base = "nowhere".into();
        assert_eq!(field_of(&s, "palm"), "robot.chains[3].base");
        let mut s = specs();
        s[3].pad = Some("f1_tip".into());
        assert_eq!(field_of(&s, "palm"), "robot.chains[3].pad");
        let mut s = specs();
        s[1].role = ChainRole::Finger;
        assert_eq!(field_of(&s, "palm"), "robot.chains[1].role");
        let mut s = specs();
        s[3].name = "one".into();
        assert_eq!(field_of(&s, "palm"), "robot.chains[3].name");
    }

    #[test]
    fn a_link_in_no_chain_takes_the_chain_of_the_joint_above_it() {
        let model = Model::from_urdf_str(HAND, None).unwrap();
        let mut s = specs();
        // `one` ends at f1, leaving its fixed tip link in no chain.
        s[2].tip = "f1".into();
        s[2].pad = None;
        let parts = RobotParts::resolve(&model, "palm", &s).unwrap();
        let tip = model.link_index("f1_tip").unwrap();
        assert_eq!(parts.chain_of_link(tip), Some(ChainId(2)));
        assert_eq!(parts.chain_of_link(model.link_index("base").unwrap()), None);
    }

    #[test]
    fn a_silent_chain_reports_no_contact() {
        let model = Model::from_urdf_str(HAND, None).unwrap();
        let mut s = specs();
        s[0].contact = false;
        let parts = RobotParts::resolve(&model, "palm", &s).unwrap();
        let upper = model.link_index("upper").unwrap();
        assert_eq!(parts.chain_of_link(upper), Some(ChainId(0)));
        assert_eq!(parts.contact_chain_of_link(upper), None);
    }
}
