//! Convex hull of points in `D` dimensions by Quickhull, in pure Rust.
//!
//! The Ferrari-Canny quality needs the facets of a 6-D hull; `chull` panics
//! above 3-D, parry's hull is 3-D only and qhull needs a system libclang to
//! build (NOTES.md), hence this module. It is the classic Quickhull of Barber,
//! Dobkin and Huhdanpaa (1996) with simplicial facets:
//!
//! 1. The affine rank of the input is measured first by an SVD of the centred
//!    points. Input that does not span `D` dimensions has no interior and is
//!    reported as [`HullError::LowerDimensional`] rather than triangulated
//!    into sliver facets.
//! 2. A large initial simplex is grown greedily (each new vertex the point
//!    farthest from the affine hull of the previous ones). Its centroid is an
//!    interior point of every later hull, at a distance of at least the
//!    simplex's inradius from every facet, so orienting a facet by that point
//!    is never ambiguous.
//! 3. Every remaining point is assigned to one facet it lies above; the
//!    farthest point of a facet is added, the facets it sees are removed and
//!    the horizon is coned to the new point.
//!
//! Degenerate input (many points on one hyperplane, as symmetric grasps give)
//! is handled by "thick" facets: a point is above a facet only when its
//! distance exceeds [`Hull::tolerance`] (`REL_TOLERANCE` times the largest
//! absolute coordinate). Points within the tolerance of the hull are treated
//! as inside, so the returned facets describe the hull up to that tolerance,
//! and a coplanar point never creates a facet of zero volume (a visible facet
//! is seen from more than the tolerance, so the new apex is at least that far
//! from every horizon ridge).

use nalgebra::DMatrix;

/// Relative tolerance of the "point above facet" test, times the largest
/// absolute coordinate of the input.
const REL_TOLERANCE: f64 = 1e-10;

/// Relative tolerance of the rank test: singular values of the centred points
/// below this fraction of the largest one count as zero.
const RANK_REL_TOLERANCE: f64 = 1e-9;

/// A facet of the hull: `D` vertices spanning a hyperplane with every input
/// point on its inner side, `normal . x <= offset` (up to the tolerance).
#[derive(Debug, Clone, PartialEq)]
pub struct Facet<const D: usize> {
    /// Indices into the input of the facet's `D` vertices.
    pub vertices: [usize; D],
    /// Unit outward normal.
    pub normal: [f64; D],
    /// Signed distance of the hyperplane from the origin along `normal`.
    pub offset: f64,
}

impl<const D: usize> Facet<D> {
    /// Signed distance of `x` above the facet's hyperplane (positive outside).
    #[must_use]
    pub fn distance(&self, x: &[f64; D]) -> f64 {
        dot(&self.normal, x) - self.offset
    }
}

/// A full-dimensional convex hull as a list of simplicial facets.
#[derive(Debug, Clone)]
pub struct Hull<const D: usize> {
    facets: Vec<Facet<D>>,
    tolerance: f64,
}

impl<const D: usize> Hull<D> {
    /// The facets; together they bound the hull. A facet of the true hull
    /// with more than `D` vertices appears as several coplanar simplices.
    #[must_use]
    pub fn facets(&self) -> &[Facet<D>] {
        &self.facets
    }

    /// Distance within which a point counted as on (not above) a facet.
    #[must_use]
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }
}

/// Why no full-dimensional hull was built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HullError {
    /// A coordinate is NaN or infinite.
    #[error("point {index} has a non-finite coordinate")]
    NonFinite {
        /// Index of the offending point.
        index: usize,
    },
    /// The points lie in an affine subspace of lower dimension (this includes
    /// fewer than `D + 1` points): the hull has no interior.
    #[error("the points span only {affine_rank} of {dim} dimensions")]
    LowerDimensional {
        /// Dimension of the affine hull of the points.
        affine_rank: usize,
        /// The dimension `D` asked for.
        dim: usize,
    },
    /// Rounding broke an invariant of the construction (a horizon that is not
    /// a closed manifold, a facet of zero volume). Not seen in the tests;
    /// reported instead of returning a wrong hull.
    #[error("numerical failure in the hull construction: {0}")]
    Numerical(&'static str),
}

/// Dimension of the affine hull of `points`, measured by the singular values
/// of the centred points (those below `1e-9` of the largest count as zero).
/// An empty input has rank 0.
#[must_use]
pub fn affine_rank<const D: usize>(points: &[[f64; D]]) -> usize {
    if points.len() < 2 {
        return 0;
    }
    let n = points.len() as f64;
    let mut centroid = [0.0; D];
    for p in points {
        for k in 0..D {
            centroid[k] += p[k] / n;
        }
    }
    let centred = DMatrix::from_fn(points.len(), D, |i, k| points[i][k] - centroid[k]);
    let singular = centred.svd(false, false).singular_values;
    let largest = singular.max();
    if largest == 0.0 {
        return 0;
    }
    singular
        .iter()
        .filter(|&&s| s > RANK_REL_TOLERANCE * largest)
        .count()
}

/// The convex hull of `points`, which must span all `D` dimensions.
///
/// # Errors
/// [`HullError::NonFinite`] for a NaN or infinite coordinate,
/// [`HullError::LowerDimensional`] when the affine rank is below `D`,
/// [`HullError::Numerical`] if rounding breaks the construction.
pub fn convex_hull<const D: usize>(points: &[[f64; D]]) -> Result<Hull<D>, HullError> {
    if let Some(index) = points.iter().position(|p| p.iter().any(|x| !x.is_finite())) {
        return Err(HullError::NonFinite { index });
    }
    let affine_rank = affine_rank(points);
    if affine_rank < D {
        return Err(HullError::LowerDimensional {
            affine_rank,
            dim: D,
        });
    }
    let scale = points
        .iter()
        .flat_map(|p| p.iter())
        .fold(0.0_f64, |m, x| m.max(x.abs()));
    let tolerance = REL_TOLERANCE * scale.max(f64::MIN_POSITIVE);
    let mut builder = Builder::new(points, tolerance)?;
    builder.run()?;
    Ok(Hull {
        facets: builder
            .facets
            .into_iter()
            .filter(|f| f.alive)
            .map(|f| Facet {
                vertices: f.vertices,
                normal: f.normal,
                offset: f.offset,
            })
            .collect(),
        tolerance,
    })
}

/// A facet under construction, with its adjacency and outside set.
struct WorkFacet<const D: usize> {
    vertices: [usize; D],
    /// `neighbours[i]` is the facet across the ridge opposite `vertices[i]`.
    neighbours: [usize; D],
    normal: [f64; D],
    offset: f64,
    /// Points above this facet, not yet added to the hull.
    outside: Vec<usize>,
    alive: bool,
    /// Stamp of the last visibility search that reached this facet.
    seen: u32,
    /// Whether that search found the facet visible.
    visible: bool,
}

/// One new facet's ridge still to be paired, keyed by its sorted vertices.
struct OpenRidge<const D: usize> {
    key: [usize; D],
    facet: usize,
    slot: usize,
}

struct Builder<'a, const D: usize> {
    points: &'a [[f64; D]],
    facets: Vec<WorkFacet<D>>,
    interior: [f64; D],
    tolerance: f64,
    stamp: u32,
}

impl<'a, const D: usize> Builder<'a, D> {
    /// The initial simplex and the first outside sets.
    fn new(points: &'a [[f64; D]], tolerance: f64) -> Result<Self, HullError> {
        let simplex = initial_simplex(points, tolerance)?;
        let mut interior = [0.0; D];
        for &v in &simplex {
            for k in 0..D {
                interior[k] += points[v][k] / (D + 1) as f64;
            }
        }
        let mut builder = Builder {
            points,
            facets: Vec::new(),
            interior,
            tolerance,
            stamp: 0,
        };
        // Facet i omits simplex vertex i; its neighbour across the ridge
        // opposite simplex vertex j is facet j.
        for omitted in 0..=D {
            let mut vertices = [0; D];
            let mut neighbours = [0; D];
            let mut slot = 0;
            for (j, &v) in simplex.iter().enumerate() {
                if j != omitted {
                    vertices[slot] = v;
                    neighbours[slot] = j;
                    slot += 1;
                }
            }
            builder.push_facet(vertices, neighbours)?;
        }
        let all_facets: Vec<usize> = (0..builder.facets.len()).collect();
        let candidates: Vec<usize> = (0..points.len()).filter(|i| !simplex.contains(i)).collect();
        builder.assign(&candidates, &all_facets);
        Ok(builder)
    }

    /// Adds the farthest outside point of some facet until none is left.
    fn run(&mut self) -> Result<(), HullError> {
        let mut pending: Vec<usize> = (0..self.facets.len()).collect();
        while let Some(start) = pending.pop() {
            if !self.facets[start].alive || self.facets[start].outside.is_empty() {
                continue;
            }
            let apex = self.farthest_outside(start);
            let (visible, horizon) = self.visible_region(start, apex);
            let created = self.cone_horizon(apex, &horizon)?;
            let mut orphans = Vec::new();
            for &f in &visible {
                self.facets[f].alive = false;
                orphans.extend(
                    std::mem::take(&mut self.facets[f].outside)
                        .into_iter()
                        .filter(|&p| p != apex),
                );
            }
            self.assign(&orphans, &created);
            pending.extend(
                created
                    .iter()
                    .filter(|&&f| !self.facets[f].outside.is_empty()),
            );
        }
        Ok(())
    }

    fn distance(&self, facet: usize, point: usize) -> f64 {
        let f = &self.facets[facet];
        dot(&f.normal, &self.points[point]) - f.offset
    }

    fn farthest_outside(&self, facet: usize) -> usize {
        let outside = &self.facets[facet].outside;
        let mut best = outside[0];
        let mut best_distance = f64::NEG_INFINITY;
        for &p in outside {
            let d = self.distance(facet, p);
            if d > best_distance {
                best = p;
                best_distance = d;
            }
        }
        best
    }

    /// The facets `apex` sees (breadth first from `start`, which it sees) and
    /// the horizon as (visible facet, slot of the ridge to a hidden facet).
    fn visible_region(&mut self, start: usize, apex: usize) -> (Vec<usize>, Vec<(usize, usize)>) {
        self.stamp += 1;
        let stamp = self.stamp;
        self.facets[start].seen = stamp;
        self.facets[start].visible = true;
        let mut visible = vec![start];
        let mut horizon = Vec::new();
        let mut next = 0;
        while next < visible.len() {
            let f = visible[next];
            next += 1;
            for slot in 0..D {
                let nb = self.facets[f].neighbours[slot];
                if self.facets[nb].seen != stamp {
                    self.facets[nb].seen = stamp;
                    self.facets[nb].visible = self.distance(nb, apex) > self.tolerance;
                    if self.facets[nb].visible {
                        visible.push(nb);
                        continue;
                    }
                }
                if !self.facets[nb].visible {
                    horizon.push((f, slot));
                }
            }
        }
        (visible, horizon)
    }

    /// New facets joining `apex` to every horizon ridge, linked to the hidden
    /// facets and to each other.
    fn cone_horizon(
        &mut self,
        apex: usize,
        horizon: &[(usize, usize)],
    ) -> Result<Vec<usize>, HullError> {
        let mut created = Vec::with_capacity(horizon.len());
        let mut open: Vec<OpenRidge<D>> = Vec::with_capacity(horizon.len() * (D - 1));
        for &(old, slot) in horizon {
            let hidden = self.facets[old].neighbours[slot];
            let mut vertices = self.facets[old].vertices;
            vertices[slot] = apex;
            let mut neighbours = [usize::MAX; D];
            neighbours[slot] = hidden;
            let id = self.push_facet(vertices, neighbours)?;
            let back = self.facets[hidden]
                .neighbours
                .iter()
                .position(|&n| n == old)
                .ok_or(HullError::Numerical(
                    "hidden facet not linked to the horizon",
                ))?;
            self.facets[hidden].neighbours[back] = id;
            for other in (0..D).filter(|&s| s != slot) {
                let mut key = vertices;
                key[other] = usize::MAX;
                key.sort_unstable();
                open.push(OpenRidge {
                    key,
                    facet: id,
                    slot: other,
                });
            }
            created.push(id);
        }
        // Each ridge through the apex is shared by exactly two new facets.
        open.sort_unstable_by_key(|r| r.key);
        if !open.len().is_multiple_of(2) {
            return Err(HullError::Numerical("horizon is not a closed manifold"));
        }
        for pair in open.chunks_exact(2) {
            if pair[0].key != pair[1].key {
                return Err(HullError::Numerical("horizon is not a closed manifold"));
            }
            self.facets[pair[0].facet].neighbours[pair[0].slot] = pair[1].facet;
            self.facets[pair[1].facet].neighbours[pair[1].slot] = pair[0].facet;
        }
        Ok(created)
    }

    /// Gives each point to the first of `facets` it lies above; the others are
    /// inside the hull (up to the tolerance) and dropped.
    fn assign(&mut self, points: &[usize], facets: &[usize]) {
        for &p in points {
            if let Some(&f) = facets
                .iter()
                .find(|&&f| self.distance(f, p) > self.tolerance)
            {
                self.facets[f].outside.push(p);
            }
        }
    }

    fn push_facet(
        &mut self,
        vertices: [usize; D],
        neighbours: [usize; D],
    ) -> Result<usize, HullError> {
        let (normal, offset) = hyperplane(self.points, &vertices, &self.interior)
            .ok_or(HullError::Numerical("facet of zero volume"))?;
        self.facets.push(WorkFacet {
            vertices,
            neighbours,
            normal,
            offset,
            outside: Vec::new(),
            alive: true,
            seen: 0,
            visible: false,
        });
        Ok(self.facets.len() - 1)
    }
}

/// `D + 1` affinely independent points chosen greedily: the point of least
/// first coordinate, then each time the point farthest from the affine hull
/// of those chosen so far.
fn initial_simplex<const D: usize>(
    points: &[[f64; D]],
    tolerance: f64,
) -> Result<Vec<usize>, HullError> {
    let first = (0..points.len())
        .min_by(|&a, &b| points[a][0].total_cmp(&points[b][0]))
        .ok_or(HullError::LowerDimensional {
            affine_rank: 0,
            dim: D,
        })?;
    let mut chosen = vec![first];
    let mut basis: Vec<[f64; D]> = Vec::with_capacity(D);
    while chosen.len() <= D {
        let mut best = None;
        let mut best_norm = tolerance;
        for (i, p) in points.iter().enumerate() {
            let residual = orthogonal_residual(&sub(p, &points[first]), &basis);
            let norm = dot(&residual, &residual).sqrt();
            if norm > best_norm {
                best = Some((i, residual));
                best_norm = norm;
            }
        }
        let (index, residual) = best.ok_or(HullError::LowerDimensional {
            affine_rank: basis.len(),
            dim: D,
        })?;
        chosen.push(index);
        basis.push(scaled(&residual, 1.0 / best_norm));
    }
    Ok(chosen)
}

/// The hyperplane through the facet's vertices, oriented away from
/// `interior`; `None` if the vertices do not span a hyperplane.
fn hyperplane<const D: usize>(
    points: &[[f64; D]],
    vertices: &[usize; D],
    interior: &[f64; D],
) -> Option<([f64; D], f64)> {
    let origin = &points[vertices[0]];
    let mut basis: Vec<[f64; D]> = Vec::with_capacity(D - 1);
    for &v in &vertices[1..] {
        let edge = sub(&points[v], origin);
        let edge_norm = dot(&edge, &edge).sqrt();
        let residual = orthogonal_residual(&edge, &basis);
        let norm = dot(&residual, &residual).sqrt();
        // A ridge that collapses relative to its own edge length means the
        // vertices are (numerically) affinely dependent.
        if norm <= 1e-12 * edge_norm || norm == 0.0 {
            return None;
        }
        basis.push(scaled(&residual, 1.0 / norm));
    }
    // The component of (origin - interior) orthogonal to the facet points
    // outward; the interior point is well off every facet (module doc).
    let outward = orthogonal_residual(&sub(origin, interior), &basis);
    let norm = dot(&outward, &outward).sqrt();
    if norm == 0.0 {
        return None;
    }
    let normal = scaled(&outward, 1.0 / norm);
    let offset = vertices
        .iter()
        .map(|&v| dot(&normal, &points[v]))
        .sum::<f64>()
        / D as f64;
    Some((normal, offset))
}

/// `x` minus its projection on the orthonormal `basis`, by modified
/// Gram-Schmidt applied twice ("twice is enough" for orthogonality).
fn orthogonal_residual<const D: usize>(x: &[f64; D], basis: &[[f64; D]]) -> [f64; D] {
    let mut r = *x;
    for _ in 0..2 {
        for q in basis {
            let c = dot(&r, q);
            for k in 0..D {
                r[k] -= c * q[k];
            }
        }
    }
    r
}

fn dot<const D: usize>(a: &[f64; D], b: &[f64; D]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn sub<const D: usize>(a: &[f64; D], b: &[f64; D]) -> [f64; D] {
    std::array::from_fn(|k| a[k] - b[k])
}

fn scaled<const D: usize>(a: &[f64; D], s: f64) -> [f64; D] {
    std::array::from_fn(|k| a[k] * s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn contains_all<const D: usize>(hull: &Hull<D>, points: &[[f64; D]]) -> bool {
        hull.facets().iter().all(|f| {
            points
                .iter()
                .all(|p| f.distance(p) <= 10.0 * hull.tolerance())
        })
    }

    #[test]
    fn square_has_four_edges() {
        let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
        let hull = convex_hull(&points).unwrap();
        assert_eq!(hull.facets().len(), 4);
        assert!(contains_all(&hull, &points));
        for f in hull.facets() {
            assert!(!f.vertices.contains(&4));
        }
    }

    #[test]
    fn cube_with_face_centres_has_only_face_facets() {
        // Face centres and edge midpoints are coplanar with facets: the thick
        // facet test must keep them from creating slivers. (A midpoint added
        // before its face is complete stays a vertex of coplanar triangles.)
        let mut points = Vec::new();
        for x in [-1.0, 0.0, 1.0] {
            for y in [-1.0, 0.0, 1.0] {
                for z in [-1.0, 0.0, 1.0] {
                    points.push([x, y, z]);
                }
            }
        }
        let hull = convex_hull(&points).unwrap();
        assert!(contains_all(&hull, &points));
        for f in hull.facets() {
            assert!((f.offset - 1.0).abs() < 1e-12);
            assert!(!f.vertices.contains(&13), "the centre is interior");
        }
        let normals: std::collections::BTreeSet<[i64; 3]> = hull
            .facets()
            .iter()
            .map(|f| std::array::from_fn(|k| (f.normal[k] * 1e9).round() as i64))
            .collect();
        assert_eq!(normals.len(), 6);
    }

    #[test]
    fn six_cube_has_facets_at_unit_distance() {
        let points: Vec<[f64; 6]> = (0..64_u32)
            .map(|bits| std::array::from_fn(|k| if bits >> k & 1 == 1 { 1.0 } else { -1.0 }))
            .collect();
        let hull = convex_hull(&points).unwrap();
        assert!(contains_all(&hull, &points));
        // The 12 facets of the 6-cube are 5-cubes, each returned as several
        // coplanar simplices; all lie at distance 1 with axis normals.
        for f in hull.facets() {
            assert!((f.offset - 1.0).abs() < 1e-12);
        }
        let normals: std::collections::BTreeSet<[i64; 6]> = hull
            .facets()
            .iter()
            .map(|f| std::array::from_fn(|k| (f.normal[k] * 1e9).round() as i64))
            .collect();
        assert_eq!(normals.len(), 12);
    }

    #[test]
    fn flat_input_is_lower_dimensional() {
        let points = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
        ];
        assert_eq!(
            convex_hull(&points).unwrap_err(),
            HullError::LowerDimensional {
                affine_rank: 2,
                dim: 3
            }
        );
        assert_eq!(affine_rank::<3>(&[]), 0);
        assert_eq!(affine_rank(&[[1.0, 2.0, 3.0]]), 0);
    }

    #[test]
    fn nan_is_rejected() {
        let points = [[0.0, 0.0], [1.0, f64::NAN], [0.0, 1.0]];
        assert_eq!(
            convex_hull(&points).unwrap_err(),
            HullError::NonFinite { index: 1 }
        );
    }
}
