//! The observed cloud made ready for fitting: the table plane removed by
//! RANSAC, the object's cluster kept, normals estimated by PCA and oriented
//! towards the camera.

use std::num::NonZeroUsize;

use palpate_geometry::rng::SeededRng;
use palpate_geometry::{Matrix3, Point3, Real, Vector3};
use rand::RngExt;

use super::neighbours::PointIndex;
use super::params::FitParams;
use super::surface::Oriented;

/// At most this many points score a RANSAC plane hypothesis: the inlier
/// fraction of a random subset estimates the whole cloud's closely enough,
/// and scoring 76,800 points 200 times would dominate the fit's cost.
const RANSAC_SCORE_POINTS: usize = 2000;

/// A plane `normal . p = offset`, the normal towards the world's up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    /// Unit normal, on the side of `up`.
    pub normal: Vector3<Real>,
    /// Offset along the normal (m).
    pub offset: Real,
}

impl Plane {
    /// Signed distance of `p` above the plane (m).
    #[must_use]
    pub fn height(&self, p: &Point3<Real>) -> Real {
        self.normal.dot(&p.coords) - self.offset
    }
}

/// The cloud of the object alone, with normals.
pub(crate) struct Scene {
    /// Object points with normals at the camera's resolution (world frame).
    pub oriented: Vec<Oriented>,
    /// The table plane that was removed, if one was found.
    pub table: Option<Plane>,
    /// The finite points that are not the object (table, floor, clutter):
    /// the camera saw through the object's surroundings to them.
    pub removed: Vec<Point3<Real>>,
}

/// Removes the table, keeps the object's cluster and estimates normals.
/// Non-finite points are dropped first.
pub(crate) fn prepare(
    points: &[Point3<Real>],
    viewpoint: &Point3<Real>,
    params: &FitParams,
    rng: &mut SeededRng,
) -> Scene {
    let mut points: Vec<Point3<Real>> = points
        .iter()
        .copied()
        .filter(|p| p.coords.iter().all(|c| c.is_finite()))
        .collect();
    let table = if params.remove_table {
        find_table(&points, params, rng)
    } else {
        None
    };
    let mut removed = Vec::new();
    if let Some(plane) = table {
        let (above, below): (Vec<_>, Vec<_>) = points
            .into_iter()
            .partition(|p| plane.height(p) > params.table_inlier_m);
        points = above;
        removed = below;
    }
    if params.keep_largest_cluster {
        let (cluster, rest) = largest_cluster(&points, params.cluster_radius_m);
        points = cluster;
        removed.extend(rest);
    }
    let oriented = estimate_normals(&points, viewpoint, params.normal_neighbours);
    Scene {
        oriented,
        table,
        removed,
    }
}

/// RANSAC for the dominant plane whose normal lies within the allowed tilt of
/// `up`, refined by least squares over its inliers. `None` when no such plane
/// holds `table_min_fraction` of the points.
fn find_table(points: &[Point3<Real>], params: &FitParams, rng: &mut SeededRng) -> Option<Plane> {
    if points.len() < 3 {
        return None;
    }
    let up = Vector3::from(params.up).try_normalize(0.0)?;
    let min_up_cos = params.table_max_tilt_rad.cos();
    let scored: Vec<Point3<Real>> = if points.len() > RANSAC_SCORE_POINTS {
        (0..RANSAC_SCORE_POINTS)
            .map(|_| points[rng.random_range(0..points.len())])
            .collect()
    } else {
        points.to_vec()
    };
    let mut best: Option<(usize, Plane)> = None;
    for _ in 0..params.table_ransac_iterations {
        let [a, b, c] = [0; 3].map(|_| points[rng.random_range(0..points.len())]);
        let Some(mut normal) = (b - a).cross(&(c - a)).try_normalize(1e-12) else {
            continue;
        };
        if normal.dot(&up) < 0.0 {
            normal = -normal;
        }
        if normal.dot(&up) < min_up_cos {
            continue;
        }
        let plane = Plane {
            normal,
            offset: normal.dot(&a.coords),
        };
        let inliers = scored
            .iter()
            .filter(|p| plane.height(p).abs() <= params.table_inlier_m)
            .count();
        if best.is_none_or(|(n, _)| inliers > n) {
            best = Some((inliers, plane));
        }
    }
    let (inliers, plane) = best?;
    if (inliers as Real) < params.table_min_fraction * scored.len() as Real {
        return None;
    }
    let on_plane: Vec<Point3<Real>> = points
        .iter()
        .copied()
        .filter(|p| plane.height(p).abs() <= params.table_inlier_m)
        .collect();
    let (centroid, normal) = pca_plane(&on_plane)?;
    let normal = if normal.dot(&up) < 0.0 {
        -normal
    } else {
        normal
    };
    Some(Plane {
        normal,
        offset: normal.dot(&centroid.coords),
    })
}

/// The least-squares plane through points: centroid and unit normal (the
/// eigenvector of the smallest eigenvalue of the scatter matrix).
fn pca_plane(points: &[Point3<Real>]) -> Option<(Point3<Real>, Vector3<Real>)> {
    if points.len() < 3 {
        return None;
    }
    let n = points.len() as Real;
    let centroid = points.iter().fold(Vector3::zeros(), |s, p| s + p.coords) / n;
    let scatter = points.iter().fold(Matrix3::zeros(), |s, p| {
        let d = p.coords - centroid;
        s + d * d.transpose()
    });
    let eigen = scatter.symmetric_eigen();
    let smallest = eigen.eigenvalues.imin();
    let normal = eigen.eigenvectors.column(smallest).into_owned();
    let normal = normal.try_normalize(0.0)?;
    Some((Point3::from(centroid), normal))
}

/// The largest set of points connected by steps shorter than `radius`, and
/// the other points, both in input order.
fn largest_cluster(
    points: &[Point3<Real>],
    radius: Real,
) -> (Vec<Point3<Real>>, Vec<Point3<Real>>) {
    let Some(index) = PointIndex::new(points) else {
        return (Vec::new(), Vec::new());
    };
    let mut label = vec![usize::MAX; points.len()];
    let mut sizes = Vec::new();
    for seed in 0..points.len() {
        if label[seed] != usize::MAX {
            continue;
        }
        let id = sizes.len();
        label[seed] = id;
        let mut size = 0;
        let mut stack = vec![seed];
        while let Some(i) = stack.pop() {
            size += 1;
            for j in index.within(&points[i], radius) {
                if label[j] == usize::MAX {
                    label[j] = id;
                    stack.push(j);
                }
            }
        }
        sizes.push(size);
    }
    // The first largest cluster in label order, so ties break deterministically.
    let Some(biggest) = (0..sizes.len()).max_by_key(|&i| (sizes[i], usize::MAX - i)) else {
        return (Vec::new(), Vec::new());
    };
    let (kept, rest): (Vec<_>, Vec<_>) =
        points.iter().zip(&label).partition(|&(_, &l)| l == biggest);
    (
        kept.into_iter().map(|(p, _)| *p).collect(),
        rest.into_iter().map(|(p, _)| *p).collect(),
    )
}

/// The PCA normal of each point over its `k` nearest neighbours, flipped to
/// face `viewpoint` (a camera sees only surfaces that face it). Points whose
/// neighbourhood is degenerate are dropped.
fn estimate_normals(points: &[Point3<Real>], viewpoint: &Point3<Real>, k: usize) -> Vec<Oriented> {
    let (Some(index), Some(k)) = (PointIndex::new(points), NonZeroUsize::new(k.max(3))) else {
        return Vec::new();
    };
    points
        .iter()
        .filter_map(|p| {
            let neighbours: Vec<Point3<Real>> = index
                .k_nearest(p, k)
                .into_iter()
                .map(|i| points[i])
                .collect();
            let (_, normal) = pca_plane(&neighbours)?;
            let normal = if normal.dot(&(viewpoint - p)) < 0.0 {
                -normal
            } else {
                normal
            };
            normal
                .iter()
                .all(|c| c.is_finite())
                .then_some(Oriented { point: *p, normal })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use palpate_geometry::rng::seeded_rng;

    fn grid_table(height: Real) -> Vec<Point3<Real>> {
        let mut points = Vec::new();
        for i in 0..60 {
            for j in 0..60 {
                points.push(Point3::new(i as Real * 0.01, j as Real * 0.01, height));
            }
        }
        points
    }

    #[test]
    fn table_and_below_are_removed_object_kept() {
        let mut points = grid_table(0.7);
        // A floor below the table, and a small box-like blob on it.
        points.extend(grid_table(0.0));
        for i in 0..10 {
            for j in 0..10 {
                points.push(Point3::new(
                    0.3,
                    0.3 + i as Real * 0.004,
                    0.72 + j as Real * 0.004,
                ));
            }
        }
        let mut rng = seeded_rng(1);
        let scene = prepare(
            &points,
            &Point3::new(1.0, 0.3, 1.2),
            &FitParams::default(),
            &mut rng,
        );
        let table = scene.table.expect("table found");
        assert!((table.offset - 0.7).abs() < 1e-6);
        assert!(table.normal.z > 0.999);
        assert_eq!(scene.oriented.len(), 100);
        assert_eq!(scene.removed.len(), 2 * 3600);
        for o in &scene.oriented {
            // The blob is the plane x = 0.3; normals face the camera at x = 1.
            assert!(o.normal.x > 0.99, "{:?}", o.normal);
        }
    }

    #[test]
    fn steep_plane_is_not_a_table() {
        // A vertical wall only: no plane within the tilt, nothing removed.
        let points: Vec<Point3<Real>> = grid_table(0.0)
            .into_iter()
            .map(|p| Point3::new(p.z, p.x, p.y))
            .collect();
        let mut rng = seeded_rng(2);
        let params = FitParams {
            cluster_radius_m: 0.015, // the grid's spacing is 1 cm
            ..FitParams::default()
        };
        let scene = prepare(&points, &Point3::new(1.0, 0.3, 0.3), &params, &mut rng);
        assert!(scene.table.is_none());
        assert_eq!(scene.oriented.len(), points.len());
    }
}
