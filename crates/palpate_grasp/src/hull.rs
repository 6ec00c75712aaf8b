//! Convex hull of points in `D` dimensions by Quickhull, in pure Rust.
//!
//! The Ferrari-Canny quality needs the facets of a 6-D hull; `chull` panics
//! above 3-D, parry's hull is 3-D only and qhull needs a system libclang to
//! build (docs/dependencies.md), hence this module. It is the classic Quickhull of Barber,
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
//!    the horizon is coned to the new point. A new facet's hyperplane comes
//!    in O(D) from the two normals at its horizon ridge, checked against its
//!    vertices (Gram-Schmidt when the check fails); facets keep their
//!    vertices in ascending order, so that the ridges of the new facets pair
//!    up through a small open-addressing table of their vertex lists.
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

    /// Distance within which a point counts as on (not above) a facet.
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
    let tolerance = checked_tolerance(points)?;
    let mut builder = Builder::new(points, tolerance, true)?;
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

/// Checks that `points` are finite and span `D` dimensions; returns the
/// tolerance of the "above a facet" test.
fn checked_tolerance<const D: usize>(points: &[[f64; D]]) -> Result<f64, HullError> {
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
    Ok(REL_TOLERANCE * scale.max(f64::MIN_POSITIVE))
}

/// Facets seen, on the horizon or created in one step that the step's
/// buffers hold before they grow (a step at 4 contacts x 8 edges replaces
/// a few dozen).
const STEP_BUFFER: usize = 128;

/// Facets reserved per point that may join the hull (most runs create
/// fewer: 4 contacts x 8 edges create about 20 per point added).
const FACETS_RESERVED_PER_POINT: usize = 40;

/// Facets whose supporting value is checked per round of
/// [`min_facet_support`] before the points they miss are added: more
/// rounds are cheaper than more points (at 4 contacts x 8 edges, 2 adds 15
/// points and creates 290 facets where 8 added 16 and created 340).
const SUPPORT_BATCH: usize = 2;

/// `min_u max_i <p_i, u>` over the outward unit normals `u` of the facets of
/// the hull of `points`: for an origin inside the hull, the radius of the
/// largest ball about the origin inside it (the Ferrari-Canny epsilon of
/// wrenches); negative or about 0 when the origin is outside or on it.
///
/// The hull of every point is never built. The value is the minimum over
/// the facets near the origin only, so the hull of a subset `S` is grown
/// lazily (Quickhull, one point at a time): start from the initial simplex
/// (seeding it with the extreme points along each axis as well doubled the
/// facets built at 4 contacts x 8 edges); take the facets of the hull of
/// `S` nearest the origin, and for each the largest projection of ANY point
/// on its normal (its support value); a facet some point lies beyond (by
/// more than [`Hull::tolerance`]) gets that point added to `S`. When the
/// nearest facets all support every point, the smallest support value is
/// the answer: the hull of `S` lies inside the full hull, so the full
/// hull's minimum is no less than the nearest facet's offset, and that
/// facet supports the full hull, so its minimum is no more. The cost is
/// that of the hull of the few points near the minimum, plus one pass over
/// all points per facet checked: near-linear in the number of points where
/// [`convex_hull`] of thousands of 6-D points is out of reach.
///
/// # Errors
/// As [`convex_hull`].
pub fn min_facet_support<const D: usize>(points: &[[f64; D]]) -> Result<f64, HullError> {
    let tolerance = checked_tolerance(points)?;
    let mut builder = Builder::new(points, tolerance, false)?;
    let mut added = vec![false; points.len()];
    for &p in &builder.simplex {
        added[p] = true;
    }
    // Each facet's support value, computed once: alive facets never change.
    let mut support: Vec<Option<(usize, f64)>> = Vec::new();
    let mut order = Vec::new();
    loop {
        support.resize(builder.facets.len(), None);
        // The facets in order of offset, but only those the loop below can
        // reach: the nearest facet's support value bounds `best`, and a
        // facet whose offset is not below it is never checked. Sorting every
        // alive facet cost a tenth of the run time.
        let by_offset = |&a: &usize, &b: &usize| {
            let (fa, fb) = (&builder.facets[a], &builder.facets[b]);
            fa.offset.total_cmp(&fb.offset).then(a.cmp(&b))
        };
        let nearest = (0..builder.facets.len())
            .filter(|&f| builder.facets[f].alive)
            .min_by(by_offset)
            .ok_or(HullError::Numerical("hull without facets"))?;
        let (_, bound) = *support[nearest]
            .get_or_insert_with(|| farthest_along(points, &builder.facets[nearest].normal));
        order.clear();
        order.extend((0..builder.facets.len()).filter(|&f| {
            let facet = &builder.facets[f];
            facet.alive && (facet.offset < bound || f == nearest)
        }));
        order.sort_unstable_by(by_offset);
        let mut best = f64::INFINITY;
        let mut missed = 0;
        for &f in &order {
            let facet = &builder.facets[f];
            if facet.offset >= best || missed == SUPPORT_BATCH {
                break;
            }
            let (farthest, value) =
                *support[f].get_or_insert_with(|| farthest_along(points, &facet.normal));
            best = best.min(value);
            // A point already added cannot be beyond a facet of a hull that
            // holds it, except by rounding: it is not added twice.
            if value - facet.offset > tolerance && !added[farthest] {
                added[farthest] = true;
                builder.facets[f].outside.push(farthest);
                builder.pending.push(f);
                missed += 1;
            }
        }
        if missed == 0 {
            return Ok(best);
        }
        builder.run()?;
    }
}

/// The index of the point with the largest projection on `direction`, and
/// that projection.
fn farthest_along<const D: usize>(points: &[[f64; D]], direction: &[f64; D]) -> (usize, f64) {
    points
        .iter()
        .enumerate()
        .map(|(i, p)| (i, dot(p, direction)))
        .fold(
            (0, f64::NEG_INFINITY),
            |best, x| if x.1 > best.1 { x } else { best },
        )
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
    /// [`ridge_hash`] of `key`: full keys are compared only when it ties.
    hash: u64,
    key: [usize; D],
    facet: usize,
    slot: usize,
}

/// A free entry of [`Builder::ridge_table`].
const EMPTY_SLOT: u32 = u32::MAX;

/// A multiply-rotate hash (as rustc's FxHash) of a ridge's vertices: they
/// are small vertex indices, not attacker-controlled.
fn ridge_hash<const D: usize>(key: &[usize; D]) -> u64 {
    key.iter().fold(0_u64, |h, &v| {
        (h.rotate_left(5) ^ v as u64).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95)
    })
}

struct Builder<'a, const D: usize> {
    points: &'a [[f64; D]],
    /// The vertices of the initial simplex.
    simplex: Vec<usize>,
    facets: Vec<WorkFacet<D>>,
    interior: [f64; D],
    tolerance: f64,
    stamp: u32,
    /// Facets that may have outside points, for [`Self::run`].
    pending: Vec<usize>,
    // Buffers of one step, kept to avoid reallocating them every step.
    orphans: Vec<usize>,
    visible: Vec<usize>,
    horizon: Vec<(usize, usize)>,
    created: Vec<usize>,
    open: Vec<OpenRidge<D>>,
    /// Open-addressing table of indices into `open` ([`EMPTY_SLOT`] when
    /// free), a power of two at least twice as long.
    ridge_table: Vec<u32>,
}

impl<'a, const D: usize> Builder<'a, D> {
    /// The initial simplex and, with `all_outside`, the first outside sets
    /// of every other point; without, the simplex alone (the lazy hull gives
    /// points to facets' outside sets itself).
    fn new(points: &'a [[f64; D]], tolerance: f64, all_outside: bool) -> Result<Self, HullError> {
        let simplex = initial_simplex(points, tolerance)?;
        let mut interior = [0.0; D];
        for &v in &simplex {
            for k in 0..D {
                interior[k] += points[v][k] / (D + 1) as f64;
            }
        }
        let mut builder = Builder {
            points,
            simplex: Vec::new(),
            // Quickhull in 6-D creates a few dozen facets per point added:
            // reserved (for every point: the lazy hull may add any) so that
            // growing does not copy the facets.
            facets: Vec::with_capacity(FACETS_RESERVED_PER_POINT * points.len()),
            interior,
            tolerance,
            stamp: 0,
            pending: Vec::new(),
            orphans: Vec::new(),
            visible: Vec::with_capacity(STEP_BUFFER),
            horizon: Vec::with_capacity(STEP_BUFFER),
            created: Vec::with_capacity(STEP_BUFFER),
            open: Vec::with_capacity(D * STEP_BUFFER),
            ridge_table: Vec::with_capacity(4 * D * STEP_BUFFER),
        };
        // Facet i omits simplex vertex i; its neighbour across the ridge
        // opposite simplex vertex j is facet j. Vertices are kept ascending.
        for omitted in 0..=D {
            let mut pairs: Vec<(usize, usize)> = simplex
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != omitted)
                .map(|(j, &v)| (v, j))
                .collect();
            pairs.sort_unstable();
            let vertices = std::array::from_fn(|k| pairs[k].0);
            let neighbours = std::array::from_fn(|k| pairs[k].1);
            builder.push_facet(vertices, neighbours, None)?;
        }
        let all_facets: Vec<usize> = (0..builder.facets.len()).collect();
        if all_outside {
            let others: Vec<usize> = (0..points.len()).filter(|i| !simplex.contains(i)).collect();
            builder.assign(&others, &all_facets);
        }
        builder.pending = all_facets;
        builder.simplex = simplex;
        Ok(builder)
    }

    /// Adds the farthest outside point of a pending facet until no facet
    /// has outside points left.
    fn run(&mut self) -> Result<(), HullError> {
        let mut orphans = std::mem::take(&mut self.orphans);
        while let Some(start) = self.pending.pop() {
            if !self.facets[start].alive || self.facets[start].outside.is_empty() {
                continue;
            }
            let apex = self.farthest_outside(start);
            self.visible_region(start, apex);
            self.cone_horizon(apex)?;
            orphans.clear();
            for &f in &self.visible {
                self.facets[f].alive = false;
                orphans.extend(
                    std::mem::take(&mut self.facets[f].outside)
                        .into_iter()
                        .filter(|&p| p != apex),
                );
            }
            let created = std::mem::take(&mut self.created);
            self.assign(&orphans, &created);
            self.pending.extend(
                created
                    .iter()
                    .filter(|&&f| !self.facets[f].outside.is_empty()),
            );
            self.created = created;
        }
        self.orphans = orphans;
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

    /// Fills `self.visible` with the facets `apex` sees (breadth first from
    /// `start`, which it sees) and `self.horizon` with the horizon as
    /// (visible facet, slot of the ridge to a hidden facet).
    fn visible_region(&mut self, start: usize, apex: usize) {
        self.stamp += 1;
        let stamp = self.stamp;
        self.facets[start].seen = stamp;
        self.facets[start].visible = true;
        self.visible.clear();
        self.visible.push(start);
        self.horizon.clear();
        let mut next = 0;
        while next < self.visible.len() {
            let f = self.visible[next];
            next += 1;
            for slot in 0..D {
                let nb = self.facets[f].neighbours[slot];
                if self.facets[nb].seen != stamp {
                    self.facets[nb].seen = stamp;
                    self.facets[nb].visible = self.distance(nb, apex) > self.tolerance;
                    if self.facets[nb].visible {
                        self.visible.push(nb);
                        continue;
                    }
                }
                if !self.facets[nb].visible {
                    self.horizon.push((f, slot));
                }
            }
        }
    }

    /// New facets joining `apex` to every horizon ridge, linked to the hidden
    /// facets and to each other; their ids are left in `self.created`.
    // Kept out of line, as is `pair_open_ridges`: inlined into
    // `min_facet_support`'s loop they made the whole 7% slower (callgrind).
    #[inline(never)]
    fn cone_horizon(&mut self, apex: usize) -> Result<(), HullError> {
        self.created.clear();
        self.open.clear();
        for h in 0..self.horizon.len() {
            let (old, slot) = self.horizon[h];
            let hidden = self.facets[old].neighbours[slot];
            let mut vertices = self.facets[old].vertices;
            let mut neighbours = [usize::MAX; D];
            vertices[slot] = apex;
            neighbours[slot] = hidden;
            // Restore the ascending vertex order (only the apex is out of
            // place), so that ridge keys need no sorting.
            let mut pos = slot;
            while pos > 0 && vertices[pos - 1] > vertices[pos] {
                vertices.swap(pos - 1, pos);
                neighbours.swap(pos - 1, pos);
                pos -= 1;
            }
            while pos + 1 < D && vertices[pos + 1] < vertices[pos] {
                vertices.swap(pos, pos + 1);
                neighbours.swap(pos, pos + 1);
                pos += 1;
            }
            let plane = self.plane_through_ridge(old, hidden, apex, &vertices);
            let id = self.push_facet(vertices, neighbours, plane)?;
            let back = self.facets[hidden]
                .neighbours
                .iter()
                .position(|&n| n == old)
                .ok_or(HullError::Numerical(
                    "hidden facet not linked to the horizon",
                ))?;
            self.facets[hidden].neighbours[back] = id;
            for other in (0..D).filter(|&s| s != pos) {
                // The ridge opposite vertex `other`: the sorted vertices
                // without it, padded at the end.
                let mut key = [usize::MAX; D];
                key[..other].copy_from_slice(&vertices[..other]);
                key[other..D - 1].copy_from_slice(&vertices[other + 1..]);
                self.open.push(OpenRidge {
                    hash: ridge_hash(&key),
                    key,
                    facet: id,
                    slot: other,
                });
            }
            self.created.push(id);
        }
        self.pair_open_ridges()
    }

    /// Links the new facets across the ridges through the apex: each is
    /// shared by exactly two of them. A table of indices with linear probing
    /// finds the partner; a std `HashMap` of the keys cost a third of the run
    /// time, sorting the keys as much.
    #[inline(never)]
    fn pair_open_ridges(&mut self) -> Result<(), HullError> {
        let size = (2 * self.open.len()).next_power_of_two();
        let mask = size - 1;
        self.ridge_table.clear();
        self.ridge_table.resize(size, EMPTY_SLOT);
        let mut paired = 0;
        for i in 0..self.open.len() {
            let (hash, key) = (self.open[i].hash, self.open[i].key);
            let mut at = hash as usize & mask;
            loop {
                let j = self.ridge_table[at];
                if j == EMPTY_SLOT {
                    self.ridge_table[at] = i as u32;
                    break;
                }
                let other = &self.open[j as usize];
                if other.hash == hash && other.key == key {
                    // A third facet on the same ridge finds the pair's
                    // first entry already taken.
                    if other.slot == usize::MAX {
                        return Err(HullError::Numerical("horizon is not a closed manifold"));
                    }
                    let (facet, slot) = (other.facet, other.slot);
                    let (r_facet, r_slot) = (self.open[i].facet, self.open[i].slot);
                    self.facets[facet].neighbours[slot] = r_facet;
                    self.facets[r_facet].neighbours[r_slot] = facet;
                    self.open[j as usize].slot = usize::MAX;
                    paired += 2;
                    break;
                }
                at = (at + 1) & mask;
            }
        }
        if paired != self.open.len() {
            return Err(HullError::Numerical("horizon is not a closed manifold"));
        }
        Ok(())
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

    /// The hyperplane of the new facet on the ridge between the visible
    /// facet `seen` and the hidden facet `hidden`, from their normals: both
    /// are orthogonal to the ridge, so `d_seen n_hidden - d_hidden n_seen`
    /// (with `d` the apex's distances above them) is orthogonal to the ridge
    /// and to the apex's offset from it. This costs O(D) instead of the
    /// O(D^3) of Gram-Schmidt; it is kept only if every vertex lies within a
    /// hundredth of the tolerance of the result and the interior point is
    /// below it, otherwise `None` asks for the full computation.
    fn plane_through_ridge(
        &self,
        seen: usize,
        hidden: usize,
        apex: usize,
        vertices: &[usize; D],
    ) -> Option<([f64; D], f64)> {
        let d_seen = self.distance(seen, apex);
        let d_hidden = self.distance(hidden, apex);
        let (n_seen, n_hidden) = (&self.facets[seen].normal, &self.facets[hidden].normal);
        let raw: [f64; D] = std::array::from_fn(|k| d_seen * n_hidden[k] - d_hidden * n_seen[k]);
        let norm = dot(&raw, &raw).sqrt();
        if norm == 0.0 {
            return None;
        }
        let normal = scaled(&raw, 1.0 / norm);
        let heights: [f64; D] = std::array::from_fn(|k| dot(&normal, &self.points[vertices[k]]));
        let offset = heights.iter().sum::<f64>() / D as f64;
        let spread = heights
            .iter()
            .fold(0.0_f64, |m, h| m.max((h - offset).abs()));
        let below = dot(&normal, &self.interior) < offset;
        (spread <= 0.01 * self.tolerance && below).then_some((normal, offset))
    }

    /// Appends a facet, computing its hyperplane unless `plane` is given.
    fn push_facet(
        &mut self,
        vertices: [usize; D],
        neighbours: [usize; D],
        plane: Option<([f64; D], f64)>,
    ) -> Result<usize, HullError> {
        let (normal, offset) = match plane {
            Some(plane) => plane,
            None => hyperplane(self.points, &vertices, &self.interior)
                .ok_or(HullError::Numerical("facet of zero volume"))?,
        };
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
    let origin = points[first];
    let mut chosen = vec![first];
    let mut basis: Vec<[f64; D]> = Vec::with_capacity(D);
    // Every point's offset from the span so far, updated by one projection
    // per new basis vector (instead of the whole basis per point and
    // round); the chosen point's own is recomputed carefully.
    let mut residuals: Vec<[f64; D]> = points.iter().map(|p| sub(p, &origin)).collect();
    while chosen.len() <= D {
        let lower = HullError::LowerDimensional {
            affine_rank: basis.len(),
            dim: D,
        };
        let (index, _) = residuals.iter().map(|r| dot(r, r)).enumerate().fold(
            (None, tolerance * tolerance),
            |best, (i, norm_sq)| {
                if norm_sq > best.1 {
                    (Some(i), norm_sq)
                } else {
                    best
                }
            },
        );
        let index = index.ok_or(lower.clone())?;
        let residual = orthogonal_residual(&sub(&points[index], &origin), &basis);
        let norm = dot(&residual, &residual).sqrt();
        // (The points are finite: no NaN here.)
        if norm <= tolerance {
            return Err(lower);
        }
        let q = scaled(&residual, 1.0 / norm);
        for r in &mut residuals {
            let c = dot(r, &q);
            for (x, qk) in r.iter_mut().zip(&q) {
                *x -= c * qk;
            }
        }
        chosen.push(index);
        basis.push(q);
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
    let mut basis = [[0.0; D]; D];
    for (k, &v) in vertices[1..].iter().enumerate() {
        let edge = sub(&points[v], origin);
        let edge_norm = dot(&edge, &edge).sqrt();
        let residual = orthogonal_residual(&edge, &basis[..k]);
        let norm = dot(&residual, &residual).sqrt();
        // A ridge that collapses relative to its own edge length means the
        // vertices are (numerically) affinely dependent.
        if norm <= 1e-12 * edge_norm || norm == 0.0 {
            return None;
        }
        basis[k] = scaled(&residual, 1.0 / norm);
    }
    // The component of (origin - interior) orthogonal to the facet points
    // outward; the interior point is well off every facet (module doc).
    let outward = orthogonal_residual(&sub(origin, interior), &basis[..D - 1]);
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
/// Gram-Schmidt, repeated once when the first pass cancelled more than half
/// of `x` (Kahan and Parlett's "twice is enough" criterion).
fn orthogonal_residual<const D: usize>(x: &[f64; D], basis: &[[f64; D]]) -> [f64; D] {
    let mut r = *x;
    let before = dot(&r, &r);
    project_out(&mut r, basis);
    if dot(&r, &r) < 0.25 * before {
        project_out(&mut r, basis);
    }
    r
}

fn project_out<const D: usize>(r: &mut [f64; D], basis: &[[f64; D]]) {
    for q in basis {
        let c = dot(r, q);
        for k in 0..D {
            r[k] -= c * q[k];
        }
    }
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
