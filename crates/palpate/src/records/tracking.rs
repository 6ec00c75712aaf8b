//! What the object tracking did after a withdrawal, as the records hold
//! it (`crate::tracking` does the tracking).

use palpate_geometry::math::Real;
use serde::{Deserialize, Serialize};

/// What one re-capture saw.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackedMotion {
    /// How far the object's centroid moved since the last applied motion,
    /// as the camera saw it (m).
    pub translation_m: Real,
    /// How far it turned (rad).
    pub rotation_rad: Real,
    /// Fraction of the new cloud's object points the tracked pose explains.
    pub inlier_fraction: Real,
    /// True when the motion was above the noise thresholds and the belief
    /// was moved by it.
    pub applied: bool,
}

/// What the tracking did after one iteration's withdrawal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Tracking {
    /// The object was found in the new capture.
    Seen(TrackedMotion),
    /// It was not (too few points, no convergence): the belief is unchanged.
    Lost {
        /// Why, in the lower crate's words.
        detail: String,
    },
}
