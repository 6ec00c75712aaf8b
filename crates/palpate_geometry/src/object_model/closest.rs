//! The closest point of a triangle mesh to a query point: a bounding-volume
//! hierarchy over the triangles searched nearest-first with squared
//! distances.
//!
//! It answers what parry's `TriMesh` point projection answers, about twice
//! as fast (`docs/results.md#exact-signed-distance`). The tree is split by the surface area heuristic (median
//! splits visited half again as many nodes), an internal node holds both
//! children's boxes so that one fetch tests both, distances stay squared,
//! a triangle is skipped when the disc about its centroid in its plane is
//! already further than the best so far, and the few triangles left are
//! measured by a point-triangle distance without the location. Only the
//! winner gets parry's own `Triangle` projection, so its closest point and
//! location are bit for bit parry's for that triangle; only ties between
//! triangles at the same distance (a shared edge or vertex) may be broken
//! differently, and the distance is the same either way.

use parry3d_f64::math::Vector as GlamVec;
use parry3d_f64::query::{PointProjection, PointQueryWithLocation};
use parry3d_f64::shape::{TriMesh, Triangle, TrianglePointLocation};

use crate::math::Real;

/// Largest number of triangles in a leaf: a few disc tests are cheaper
/// than the boxes of a deeper tree.
const LEAF_SIZE: usize = 4;

/// Depth below which splits follow the surface area heuristic; deeper
/// (never seen) they halve, so that the tree stays within the stack.
const MAX_SAH_DEPTH: usize = 40;

/// Depth bound of the traversal stack (one entry per level at most): from
/// [`MAX_SAH_DEPTH`] on the splits halve, so a tree over fewer than `2^32`
/// triangles is never deeper.
const STACK_DEPTH: usize = MAX_SAH_DEPTH + 33;

/// A child of an internal node: another internal node, or a leaf's run of
/// triangles.
#[derive(Debug, Clone, Copy)]
struct Child {
    /// The internal node's index, or the leaf's first triangle.
    index: u32,
    /// The leaf's number of triangles; 0 for an internal node.
    count: u32,
}

/// An internal node of the hierarchy: the boxes of its two children side
/// by side (`lo[axis][child]`), so that one fetch and one pair of lane-wise
/// operations test both.
#[derive(Debug, Clone)]
struct Node {
    lo: [[Real; 2]; 3],
    hi: [[Real; 2]; 3],
    children: [Child; 2],
}

impl Node {
    /// Squared distances from `p` to the two children's boxes (0 inside).
    #[inline]
    fn child_distances_squared(&self, p: &[Real; 3]) -> [Real; 2] {
        let mut d = [0.0; 2];
        for (a, &x) in p.iter().enumerate() {
            for (c, d_c) in d.iter_mut().enumerate() {
                // `if` rather than `f64::max`: one instruction each, where
                // the NaN rules of `max` cost several (a NaN `p` is turned
                // away before the traversal).
                let below = self.lo[a][c] - x;
                let above = x - self.hi[a][c];
                let gap = if below > above { below } else { above };
                let gap = if gap > 0.0 { gap } else { 0.0 };
                *d_c += gap * gap;
            }
        }
        d
    }
}

/// The disc used to skip a triangle cheaply: the triangle lies in the disc
/// of radius `radius` about `centre` in its plane. Kept apart from the
/// vertices: most triangles a query reaches are skipped by their disc, and
/// only those it keeps need their vertices fetched.
#[derive(Debug, Clone)]
struct Disc {
    /// The centroid.
    centre: GlamVec,
    /// Unit normal of the plane (zero for a degenerate triangle, whose
    /// bound is then the ball about `centre`).
    normal: GlamVec,
    /// Largest distance from `centre` to a vertex.
    radius: Real,
}

/// A triangle of a leaf.
#[derive(Debug, Clone)]
struct LeafTriangle {
    triangle: Triangle,
    /// Unit normal, as its disc's.
    normal: GlamVec,
    /// Index of the triangle in the `TriMesh`.
    id: u32,
}

impl Disc {
    /// Whether the triangle may be nearer to `p` than `sqrt(best)`: a lower
    /// bound of the squared distance from the disc, `h^2 + (rho - radius)^2`
    /// with `h` the height of `p` above the plane and `rho` its distance
    /// from the centre within the plane (far tighter than the plane alone
    /// on a curved surface seen from afar). The bound's rounding is of the
    /// order of `1e-16 |p - centre|^2`, so a triangle is skipped only when
    /// the bound exceeds `best` by far more than that.
    #[inline]
    fn may_beat(&self, p: GlamVec, best: Real) -> bool {
        let offset = p - self.centre;
        let centre_sq = offset.length_squared();
        let h = self.normal.dot(offset);
        let rho = (centre_sq - h * h).max(0.0).sqrt();
        let gap = (rho - self.radius).max(0.0);
        let bound = h * h + gap * gap;
        let slack = 1e-12 * (centre_sq + self.radius * self.radius);
        bound - slack < best
    }
}

impl LeafTriangle {
    /// The squared distance from `p` to the triangle, by the Voronoi
    /// regions of its vertices, edges and face (Ericson, Real-Time Collision
    /// Detection, 5.1.5), without the closest point's location: some ten
    /// triangles are measured per query, and only the nearest needs parry's
    /// full projection. Agrees with parry's to rounding. A degenerate
    /// triangle (no normal) is measured by parry's projection, which
    /// handles it.
    #[inline]
    fn distance_squared(&self, p: GlamVec) -> Real {
        if self.normal == GlamVec::ZERO {
            let (proj, _) = self.triangle.project_local_point_and_get_location(p, true);
            return (proj.point - p).length_squared();
        }
        let Triangle { a, b, c } = self.triangle;
        let (ab, ac, ap) = (b - a, c - a, p - a);
        let (d1, d2) = (ab.dot(ap), ac.dot(ap));
        if d1 <= 0.0 && d2 <= 0.0 {
            return ap.length_squared();
        }
        let bp = p - b;
        let (d3, d4) = (ab.dot(bp), ac.dot(bp));
        if d3 >= 0.0 && d4 <= d3 {
            return bp.length_squared();
        }
        let vc = d1 * d4 - d3 * d2;
        if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
            return (ap - ab * (d1 / (d1 - d3))).length_squared();
        }
        let cp = p - c;
        let (d5, d6) = (ab.dot(cp), ac.dot(cp));
        if d6 >= 0.0 && d5 <= d6 {
            return cp.length_squared();
        }
        let vb = d5 * d2 - d1 * d6;
        if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
            return (ap - ac * (d2 / (d2 - d6))).length_squared();
        }
        let va = d3 * d6 - d5 * d4;
        if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
            let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
            return (bp - (c - b) * w).length_squared();
        }
        // Over the face: the height above the plane, more accurate than the
        // residual of the barycentric projection.
        let h = self.normal.dot(ap);
        h * h
    }
}

/// The hierarchy over the triangles of one mesh.
#[derive(Debug, Clone)]
pub(crate) struct ClosestPoint {
    /// The root is `root`; internal nodes in depth-first order.
    nodes: Vec<Node>,
    root: Child,
    triangles: Vec<LeafTriangle>,
    /// The triangles' discs, in the same order.
    discs: Vec<Disc>,
}

impl ClosestPoint {
    /// Builds the hierarchy over the triangles of `mesh` (at least one):
    /// the surface-area split of the triangles sorted by centroid along
    /// some axis. Deterministic: ties are broken by triangle index.
    pub(crate) fn new(mesh: &TriMesh) -> Self {
        let count = mesh.indices().len() as u32;
        let centroids: Vec<[Real; 3]> = (0..count)
            .map(|t| {
                let tri = mesh.triangle(t);
                let c = (tri.a + tri.b + tri.c) / 3.0;
                [c.x, c.y, c.z]
            })
            .collect();
        let mut order: Vec<u32> = (0..count).collect();
        let mut nodes = Vec::with_capacity(2 * order.len() / LEAF_SIZE + 1);
        let (root, _) = build(mesh, &centroids, &mut order, 0, 0, &mut nodes);
        let (triangles, discs) = order
            .iter()
            .map(|&id| {
                let triangle = mesh.triangle(id);
                let normal = (triangle.b - triangle.a)
                    .cross(triangle.c - triangle.a)
                    .normalize_or_zero();
                let [x, y, z] = centroids[id as usize];
                let centre = GlamVec::new(x, y, z);
                let radius = [triangle.a, triangle.b, triangle.c]
                    .iter()
                    .map(|&v| (v - centre).length())
                    .fold(0.0, Real::max);
                let disc = Disc {
                    centre,
                    normal,
                    radius,
                };
                let leaf = LeafTriangle {
                    triangle,
                    normal,
                    id,
                };
                (leaf, disc)
            })
            .unzip();
        Self {
            nodes,
            root,
            triangles,
            discs,
        }
    }

    /// The closest triangle to `p` with parry's projection on it
    /// (`solid`, so the location is a vertex, an edge or the face), when
    /// its distance is below `max_dist`; `None` otherwise or when `p` is not
    /// finite.
    pub(crate) fn closest(
        &self,
        p: GlamVec,
        max_dist: Real,
    ) -> Option<(u32, PointProjection, TrianglePointLocation)> {
        // Squared distances throughout: the order is the same, without a
        // square root per box and per triangle.
        if !p.is_finite() {
            return None;
        }
        let q = [p.x, p.y, p.z];
        let mut best = max_dist * max_dist;
        let mut found: Option<&LeafTriangle> = None;
        let mut stack = [(self.root, 0.0); STACK_DEPTH];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let (mut child, d) = stack[top];
            // (No NaN here: `p` and the boxes are finite, and a NaN
            // `max_dist` fails every `<` below instead.)
            if d >= best {
                continue;
            }
            // Down the nearer child, stacking the farther one, to a leaf.
            while child.count == 0 {
                let node = &self.nodes[child.index as usize];
                let [d0, d1] = node.child_distances_squared(&q);
                let (near, d_near, far, d_far) = if d0 <= d1 {
                    (node.children[0], d0, node.children[1], d1)
                } else {
                    (node.children[1], d1, node.children[0], d0)
                };
                if d_far < best {
                    stack[top] = (far, d_far);
                    top += 1;
                }
                if d_near >= best {
                    break;
                }
                child = near;
            }
            if child.count == 0 {
                continue;
            }
            let run = child.index as usize..(child.index + child.count) as usize;
            for (disc, leaf) in self.discs[run.clone()].iter().zip(&self.triangles[run]) {
                if !disc.may_beat(p, best) {
                    continue;
                }
                let d = leaf.distance_squared(p);
                if d < best {
                    best = d;
                    found = Some(leaf);
                }
            }
        }
        // parry's projection on the winner only: the same point and
        // location parry's own query returns for that triangle.
        found.map(|leaf| {
            let (proj, location) = leaf.triangle.project_local_point_and_get_location(p, true);
            (leaf.id, proj, location)
        })
    }
}

/// Appends the internal nodes of the subtree over `order` (triangle ids,
/// reordered in place into leaf order; `first` is the position of
/// `order[0]` in the whole order) and returns its root and box.
fn build(
    mesh: &TriMesh,
    centroids: &[[Real; 3]],
    order: &mut [u32],
    first: usize,
    depth: usize,
    nodes: &mut Vec<Node>,
) -> (Child, [[Real; 3]; 2]) {
    let mut bounds = [[Real::INFINITY; 3], [Real::NEG_INFINITY; 3]];
    let mut c_lo = [Real::INFINITY; 3];
    let mut c_hi = [Real::NEG_INFINITY; 3];
    for &t in order.iter() {
        let tri = mesh.triangle(t);
        for v in [tri.a, tri.b, tri.c] {
            for (a, x) in [v.x, v.y, v.z].into_iter().enumerate() {
                bounds[0][a] = bounds[0][a].min(x);
                bounds[1][a] = bounds[1][a].max(x);
            }
        }
        for a in 0..3 {
            c_lo[a] = c_lo[a].min(centroids[t as usize][a]);
            c_hi[a] = c_hi[a].max(centroids[t as usize][a]);
        }
    }
    if order.len() <= LEAF_SIZE {
        let leaf = Child {
            index: first as u32,
            count: order.len() as u32,
        };
        return (leaf, bounds);
    }
    let by_axis = |axis: usize| {
        move |s: &u32, t: &u32| {
            centroids[*s as usize][axis]
                .total_cmp(&centroids[*t as usize][axis])
                .then(s.cmp(t))
        }
    };
    let (axis, mid) = if depth < MAX_SAH_DEPTH {
        sah_split(mesh, order, by_axis)
    } else {
        let axis = (0..3)
            .max_by(|&a, &b| (c_hi[a] - c_lo[a]).total_cmp(&(c_hi[b] - c_lo[b])))
            .unwrap_or(0);
        (axis, order.len() / 2)
    };
    order.sort_unstable_by(by_axis(axis));
    let id = nodes.len();
    nodes.push(Node {
        lo: [[0.0; 2]; 3],
        hi: [[0.0; 2]; 3],
        children: [Child { index: 0, count: 0 }; 2],
    });
    let (left, right) = order.split_at_mut(mid);
    let sides = [
        build(mesh, centroids, left, first, depth + 1, nodes),
        build(mesh, centroids, right, first + mid, depth + 1, nodes),
    ];
    let node = &mut nodes[id];
    for (c, (child, [lo, hi])) in sides.into_iter().enumerate() {
        node.children[c] = child;
        for a in 0..3 {
            node.lo[a][c] = lo[a];
            node.hi[a][c] = hi[a];
        }
    }
    let child = Child {
        index: id as u32,
        count: 0,
    };
    (child, bounds)
}

/// The split of `order` (axis, size of the first part) of least surface
/// area heuristic: the children's box areas weighted by their triangle
/// counts, over the triangles sorted by centroid along each axis.
fn sah_split<F>(mesh: &TriMesh, order: &[u32], by_axis: impl Fn(usize) -> F) -> (usize, usize)
where
    F: FnMut(&u32, &u32) -> std::cmp::Ordering,
{
    let n = order.len();
    let mut sorted = order.to_vec();
    let mut areas = vec![0.0; n];
    let mut best = (Real::INFINITY, 0, n / 2);
    for axis in 0..3 {
        sorted.sort_unstable_by(by_axis(axis));
        let mut grow = Grow::default();
        for (i, &t) in sorted.iter().enumerate() {
            grow.add(mesh, t);
            areas[i] = grow.area() * (i + 1) as Real;
        }
        let mut grow = Grow::default();
        for i in (1..n).rev() {
            grow.add(mesh, sorted[i]);
            let cost = areas[i - 1] + grow.area() * (n - i) as Real;
            if cost < best.0 {
                best = (cost, axis, i);
            }
        }
    }
    (best.1, best.2)
}

/// A box grown triangle by triangle.
struct Grow {
    lo: GlamVec,
    hi: GlamVec,
}

impl Default for Grow {
    fn default() -> Self {
        Self {
            lo: GlamVec::splat(Real::INFINITY),
            hi: GlamVec::splat(Real::NEG_INFINITY),
        }
    }
}

impl Grow {
    fn add(&mut self, mesh: &TriMesh, t: u32) {
        let tri = mesh.triangle(t);
        for v in [tri.a, tri.b, tri.c] {
            self.lo = self.lo.min(v);
            self.hi = self.hi.max(v);
        }
    }

    fn area(&self) -> Real {
        let e = self.hi - self.lo;
        e.x * e.y + e.y * e.z + e.z * e.x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::convert::point_to_glam;
    use crate::math::Point3;
    use crate::object_model::primitives;
    use crate::rng::seeded_rng;
    use rand::RngExt;

    #[test]
    fn agrees_with_every_triangle_on_a_cylinder() {
        let mesh = primitives::cylinder(0.04, 0.1, 48)
            .to_parry(std::path::Path::new("<cylinder>"))
            .unwrap();
        let closest = ClosestPoint::new(&mesh);
        let mut rng = seeded_rng(3);
        for _ in 0..500 {
            let p = point_to_glam(&Point3::new(
                rng.random_range(-0.1..0.1),
                rng.random_range(-0.1..0.1),
                rng.random_range(-0.15..0.15),
            ));
            let (_, proj, _) = closest.closest(p, Real::MAX).unwrap();
            let brute = (0..mesh.indices().len() as u32)
                .map(|t| {
                    let (q, _) = mesh
                        .triangle(t)
                        .project_local_point_and_get_location(p, true);
                    (q.point - p).length()
                })
                .fold(Real::INFINITY, Real::min);
            // Equal up to ties: the winner is picked by a distance that
            // agrees with parry's projection to rounding.
            let got = (proj.point - p).length();
            assert!((got - brute).abs() <= 1e-15, "{got} vs {brute}");
        }
        let far = point_to_glam(&Point3::new(1.0, 0.0, 0.0));
        assert!(closest.closest(far, 0.5).is_none());
        assert!(
            closest
                .closest(GlamVec::new(Real::NAN, 0.0, 0.0), Real::MAX)
                .is_none()
        );
    }
}
