//! Named kinematic chains: the joints and links between two links, e.g.
//! the arm or one finger.

use std::ops::Range;

use crate::error::KinematicsError;
use crate::model::{JointMotion, LinkId, Model};

/// A path of links from a base link down to a tip link.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Chain {
    /// The chain's name.
    pub name: String,
    /// Indices into `q` of the actuated joints that move the chain (for a
    /// mimic joint on the path, its leader), ascending and distinct.
    pub joints: Vec<usize>,
    /// The links below the base down to the tip (inclusive), base side first.
    /// The base itself is not in the chain.
    pub links: Vec<LinkId>,
}

impl Chain {
    /// The range of `q` holding the chain's joints, when they are
    /// contiguous (true of chains along a URDF written limb by limb); `None`
    /// otherwise or when the chain has no actuated joint.
    #[must_use]
    pub fn q_range(&self) -> Option<Range<usize>> {
        let (&first, &last) = (self.joints.first()?, self.joints.last()?);
        (last - first + 1 == self.joints.len()).then_some(first..last + 1)
    }

    /// True when `link` belongs to the chain.
    #[must_use]
    pub fn contains_link(&self, link: LinkId) -> bool {
        self.links.contains(&link)
    }
}

impl Model {
    /// The chain from `base_link` (excluded) down to `tip_link` (included).
    /// Errors if a link is unknown or `tip_link` is not below `base_link`.
    pub fn chain_between(
        &self,
        name: &str,
        base_link: &str,
        tip_link: &str,
    ) -> Result<Chain, KinematicsError> {
        let base = self.require_link(base_link)?;
        let tip = self.require_link(tip_link)?;
        let mut links = Vec::new();
        let mut joints = Vec::new();
        let mut current = tip;
        while current != base {
            let Some(ji) = self.links[current.0].parent_joint else {
                return Err(KinematicsError::Chain {
                    file: self.source.clone(),
                    chain: name.to_owned(),
                    reason: format!("tip `{tip_link}` is not below base `{base_link}`"),
                });
            };
            links.push(current);
            match self.joints[ji].motion {
                JointMotion::Fixed => {}
                JointMotion::Actuated { index } => joints.push(index),
                JointMotion::Mimic { leader, .. } => joints.push(leader),
            }
            current = self.joints[ji].parent;
        }
        links.reverse();
        joints.sort_unstable();
        joints.dedup();
        Ok(Chain {
            name: name.to_owned(),
            joints,
            links,
        })
    }

    /// The chain formed by every joint whose name starts with `{name}_`
    /// (fixed and mimic joints included): from the parent link of the
    /// topmost such joint to the child link of the deepest. Errors if no
    /// joint matches or the matching joints do not form one unbranched path.
    pub fn chain_by_prefix(&self, name: &str) -> Result<Chain, KinematicsError> {
        let err = |reason: String| KinematicsError::Chain {
            file: self.source.clone(),
            chain: name.to_owned(),
            reason,
        };
        let prefix = format!("{name}_");
        let matching: Vec<usize> = (0..self.joints.len())
            .filter(|&j| self.joints[j].name.starts_with(&prefix))
            .collect();
        if matching.is_empty() {
            return Err(err(format!("no joint name starts with `{prefix}`")));
        }
        let is_child = |l: LinkId| matching.iter().any(|&j| self.joints[j].child == l);
        let is_parent = |l: LinkId| matching.iter().any(|&j| self.joints[j].parent == l);
        let tops: Vec<LinkId> = matching
            .iter()
            .map(|&j| self.joints[j].parent)
            .filter(|&l| !is_child(l))
            .collect();
        let tips: Vec<LinkId> = matching
            .iter()
            .map(|&j| self.joints[j].child)
            .filter(|&l| !is_parent(l))
            .collect();
        let (&[base], &[tip]) = (tops.as_slice(), tips.as_slice()) else {
            return Err(err(format!(
                "joints starting with `{prefix}` do not form one unbranched path"
            )));
        };
        let chain = self.chain_between(name, self.link_name(base), self.link_name(tip))?;
        if chain.links.len() != matching.len() {
            return Err(err(format!(
                "the path from `{}` to `{}` has joints not starting with `{prefix}`",
                self.link_name(base),
                self.link_name(tip)
            )));
        }
        Ok(chain)
    }

    /// [`Model::chain_by_prefix`] for each name, in the order given.
    pub fn chains_by_prefix(&self, names: &[&str]) -> Result<Vec<Chain>, KinematicsError> {
        names.iter().map(|n| self.chain_by_prefix(n)).collect()
    }
}
