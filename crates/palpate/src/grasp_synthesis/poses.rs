//! The palm poses the search tries, in the object frame: approach
//! directions spread evenly over the sphere (a Fibonacci lattice), those
//! from below the table left out, rolls about each approach, aim points on
//! the vertical through the object's centroid, and gaps between the palm
//! and the object along the approach.

use std::f64::consts::PI;

use palpate_geometry::math::{Point3, Pose, Real, Translation3, UnitQuaternion, Vector3};

/// Where the search looks.
#[derive(Debug, Clone, PartialEq)]
pub struct PoseGrid {
    /// Approach directions over the whole sphere (before those from below
    /// are left out).
    pub directions: usize,
    /// The largest upward component of an approach direction (unit, world
    /// frame): a hand travelling more steeply upwards than this would come
    /// from under the table.
    pub max_upward: Real,
    /// Rolls of the hand about each approach, evenly over a turn.
    pub rolls: usize,
    /// Heights of the aim point on the vertical through the centroid, as
    /// fractions of the object's height (0 its bottom, 1 its top).
    pub heights: Vec<Real>,
    /// Gaps between the palm and the object's nearest extent along the
    /// approach (m).
    pub gaps_m: Vec<Real>,
}

impl Default for PoseGrid {
    fn default() -> Self {
        Self {
            directions: 64,
            max_upward: 0.25,
            rolls: 8,
            heights: vec![0.35, 0.55, 0.75, 0.9],
            gaps_m: vec![0.01, 0.03, 0.05, 0.07, 0.09, 0.11, 0.13, 0.15],
        }
    }
}

/// One palm pose and how it was made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PalmPose {
    /// The palm in the object frame.
    pub object_from_palm: Pose,
    /// The approach direction (object frame, unit): palm to object.
    pub approach: Vector3<Real>,
    /// The roll about the approach (rad).
    pub roll_rad: Real,
    /// The gap along the approach (m).
    pub gap_m: Real,
    /// The aim height, a fraction of the object's height.
    pub height: Real,
}

/// `n` unit vectors spread evenly over the sphere (Fibonacci lattice).
#[must_use]
pub fn sphere_directions(n: usize) -> Vec<Vector3<Real>> {
    let golden = PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|i| {
            let z = 1.0 - (2.0 * i as Real + 1.0) / n as Real;
            let r = (1.0 - z * z).max(0.0).sqrt();
            let phi = golden * i as Real;
            Vector3::new(r * phi.cos(), r * phi.sin(), z)
        })
        .collect()
}

/// Every palm pose of `grid` around an object of `vertices` (object frame)
/// whose world pose turns it by `world_from_object`; `palm_approach` is the
/// palm-frame direction from the palm towards the fingertips of the open
/// hand, aligned with each approach. In a fixed order (directions, then
/// heights, gaps and rolls), so that the search is deterministic.
#[must_use]
pub fn palm_poses(
    grid: &PoseGrid,
    vertices: &[Point3<Real>],
    centroid: &Point3<Real>,
    world_from_object: &Pose,
    palm_approach: &Vector3<Real>,
) -> Vec<PalmPose> {
    let up = world_from_object.rotation.inverse() * Vector3::z();
    let (low, high) = vertices
        .iter()
        .fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), v| {
            let h = (v - centroid).dot(&up);
            (lo.min(h), hi.max(h))
        });
    let mut poses = Vec::new();
    for approach in sphere_directions(grid.directions) {
        let world_approach = world_from_object.rotation * approach;
        if world_approach.z > grid.max_upward {
            continue;
        }
        let align =
            UnitQuaternion::rotation_between(palm_approach, &approach).unwrap_or_else(|| {
                // Opposite vectors: a half turn about any axis normal to them.
                let normal = palm_approach.cross(&Vector3::x());
                let axis = if normal.norm() > 1e-6 {
                    normal
                } else {
                    palm_approach.cross(&Vector3::y())
                };
                UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(axis), PI)
            });
        for &height in &grid.heights {
            let aim = centroid + up * (low + height * (high - low));
            // How far the object reaches from the aim point towards the palm.
            let reach = vertices
                .iter()
                .map(|v| (v - aim).dot(&-approach))
                .fold(0.0, Real::max);
            for &gap_m in &grid.gaps_m {
                let origin = aim - approach * (reach + gap_m);
                for k in 0..grid.rolls {
                    let roll_rad = 2.0 * PI * k as Real / grid.rolls as Real;
                    let roll = UnitQuaternion::from_axis_angle(
                        &nalgebra::Unit::new_normalize(approach),
                        roll_rad,
                    );
                    poses.push(PalmPose {
                        object_from_palm: Pose::from_parts(
                            Translation3::from(origin.coords),
                            roll * align,
                        ),
                        approach,
                        roll_rad,
                        gap_m,
                        height,
                    });
                }
            }
        }
    }
    poses
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lattice_is_unit_and_balanced() {
        let d = sphere_directions(200);
        assert!(d.iter().all(|v| (v.norm() - 1.0).abs() < 1e-12));
        let mean: Vector3<Real> = d.iter().sum::<Vector3<Real>>() / 200.0;
        assert!(mean.norm() < 0.02, "{mean:?}");
    }

    #[test]
    fn every_pose_points_its_palm_approach_along_the_approach_and_stays_outside() {
        let cube: Vec<Point3<Real>> = (0..8)
            .map(|i| {
                Point3::new(
                    0.05 * Real::from(i & 1) - 0.025,
                    0.05 * Real::from((i >> 1) & 1) - 0.025,
                    0.1 * Real::from(i >> 2),
                )
            })
            .collect();
        let centroid = Point3::new(0.0, 0.0, 0.05);
        let palm_approach = Vector3::new(0.0, 0.3, 1.0).normalize();
        let grid = PoseGrid::default();
        let poses = palm_poses(&grid, &cube, &centroid, &Pose::identity(), &palm_approach);
        assert!(!poses.is_empty());
        for p in &poses {
            let along = p.object_from_palm.rotation * palm_approach;
            assert!((along - p.approach).norm() < 1e-9);
            assert!(p.approach.z <= grid.max_upward + 1e-12);
            // The palm origin lies outside the object's extent along the
            // approach by the gap.
            let origin = Point3::from(p.object_from_palm.translation.vector);
            let nearest = cube
                .iter()
                .map(|v| (v - origin).dot(&p.approach))
                .fold(Real::INFINITY, Real::min);
            assert!(nearest >= p.gap_m - 1e-9, "{nearest} < {}", p.gap_m);
        }
    }
}
