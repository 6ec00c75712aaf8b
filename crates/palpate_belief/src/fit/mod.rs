//! The initial belief from a partial point cloud: many independent model
//! fits, one particle each, then jittered with the particles' own spread.
//!
//! The paper fits the object's model to the camera's partial cloud "with a
//! procedure similar to sampling from surflet pairs" (Hillenbrand & Fuchs)
//! and, since the procedure is stochastic, repeats it to obtain a set of
//! poses: the belief. palpate's fit is Drost et al.'s point-pair-feature
//! voting (surflet pairs hashed by quantised feature, votes over model
//! reference point and rotation angle), refined by point-to-plane ICP
//! against the model's signed distance. [`fit_particles`] runs it as follows:
//!
//! 1. **Scene.** Drop non-finite points; remove the table by RANSAC (the
//!    dominant plane within [`FitParams::table_max_tilt_rad`] of up) together
//!    with every point below it; keep the largest Euclidean cluster; estimate
//!    each point's normal by PCA over its k nearest neighbours, oriented
//!    towards the viewpoint; subsample on a voxel grid. The removed points
//!    whose line of sight passes near the object are kept as *context*.
//! 2. **Model.** Sample the surface, subsample it on the same grid to at most
//!    [`FitParams::model_max_points`] points, hash all their ordered pairs.
//! 3. **Full fits** (`min(n_particles, max_full_fits)`, in parallel, fit `i`
//!    drawing from its own stream `derive_seed(base, i)`): a random subset
//!    of the subsampled scene, a few reference points from it, one vote each,
//!    greedy pose clustering, ICP of the best clusters on a random subset of
//!    the full-resolution points, then a free-space check (sphere tracing
//!    along lines of sight in the signed distance): a pose that would hide
//!    seen points, or cover the context seen past the object, is penalised.
//!    The call fails when too few fits explain the cloud on their own
//!    ([`FitParams::min_success_fraction`]); of those, a fit is accepted
//!    when it explains the cloud nearly as well as the best fit of the call
//!    ([`FitParams::score_margin`]).
//! 4. **Refits** for the remaining particles: an accepted fit drawn at random,
//!    perturbed, re-refined by a short ICP on a fresh random subset. A refit
//!    costs a fraction of a full fit (see `docs/results.md#initial-fit`).
//! 5. **Jitter**: every particle moves by a normal draw with the particles'
//!    own diagonal standard deviations ([`PoseSpread`]).
//!
//! The randomness of the result comes only from the subsets, so where the
//! data pin the pose the particles agree to a fraction of a millimetre, and
//! where they do not (a mug seen from the side opposite its handle) the fits
//! scatter over the poses the data allow: the yaws that keep the handle out
//! of sight.
//!
//! # Limitations
//! - Free space is checked along the lines of sight of a subset of the
//!   object's points and of the context, not over the whole image: a part of
//!   the object placed where the camera saw nothing at all (no return) is
//!   not penalised.
//! - The cloud must hold one object; clutter is removed only when it is not
//!   connected to the object's cluster (steps under
//!   [`FitParams::cluster_radius_m`]).
//! - Refits re-use the free-space verdict of their source fit.
//! - The jitter's Gaussian, with the particles' own spread, smooths a
//!   multimodal set (the hidden handle) into a broader one; lower
//!   [`FitParams::jitter_scale`] keeps the modes sharper.

mod icp;
mod neighbours;
mod pair_votes;
mod params;
mod ppf;
mod scene;
mod spread;
mod surface;
mod track;

pub use params::FitParams;
pub use scene::Plane;
pub use spread::PoseSpread;
pub use surface::SurfaceModel;
pub use track::{TrackedPose, track_pose};

use palpate_geometry::point_cloud::PointCloud;
use palpate_geometry::rng::{SeededRng, derive_seed, seeded_rng};
use palpate_geometry::{Point3, Pose, Real, Translation3, UnitQuaternion, Vector3};
use rand::RngExt;
use rand_distr::{Distribution, StandardNormal};
use rayon::prelude::*;

use icp::{IcpResult, IcpSettings, refine};
use pair_votes::PairVotes;
use ppf::{Candidate, PpfModel, Quantiser, VoteScratch, cluster_poses};
use surface::{Oriented, voxel_subsample};

/// Clusters refined by ICP per full fit; the best-explaining one wins. More
/// than one guards against a wrong cluster winning the vote by a little.
const REFINED_CLUSTERS: usize = 3;
/// Fewest subsampled scene points a vote can work with.
const MIN_SAMPLED_SCENE_POINTS: usize = 8;

/// Why no belief could be built.
#[derive(Debug, thiserror::Error)]
pub enum FitError {
    /// A parameter is out of its range.
    #[error("fit parameter `{field}`: {reason}")]
    InvalidParams {
        /// The field of [`FitParams`].
        field: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// An argument of [`fit_particles`] is unusable.
    #[error("fit input `{field}`: {reason}")]
    InvalidInput {
        /// The argument.
        field: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// The model's surface samples are empty or not finite.
    #[error("object model: {reason}")]
    InvalidModel {
        /// What is wrong.
        reason: String,
    },
    /// Too few points are left once the table and clutter are removed.
    #[error("cloud: {found} object points after table removal, at least {required} needed")]
    TooFewScenePoints {
        /// Points left.
        found: usize,
        /// [`FitParams::min_scene_points`].
        required: usize,
    },
    /// Too many fits failed on their own (too few points on the surface,
    /// points hidden, or no vote).
    #[error(
        "only {explained} of {tried} fits explained the cloud (at least {required_fraction} of them needed)"
    )]
    TooFewFits {
        /// Fits that passed the absolute acceptance test (inliers, hidden
        /// points, covered context), before the margin to the best fit
        /// (`FitOutcome::fits_explained`, not `fits_accepted`).
        explained: usize,
        /// Fits tried.
        tried: usize,
        /// [`FitParams::min_success_fraction`].
        required_fraction: Real,
    },
}

/// The particles and how they were obtained.
#[derive(Debug, Clone)]
pub struct FitOutcome {
    /// `world_from_object` poses, exactly as many as asked for, jittered.
    pub particles: Vec<Pose>,
    /// Full PPF fits run.
    pub fits_tried: usize,
    /// Full fits that explain the cloud on their own (the absolute
    /// acceptance test, before the margin to the best fit): the count
    /// [`FitParams::min_success_fraction`] applies to.
    pub fits_explained: usize,
    /// Full fits accepted (acceptable on their own and within
    /// [`FitParams::score_margin`] of the best); their results seed the
    /// refits.
    pub fits_accepted: usize,
    /// ICP-only refits run (`particles.len() - fits_accepted`).
    pub refits_tried: usize,
    /// Refits accepted; a rejected refit contributes its unperturbed source.
    pub refits_accepted: usize,
    /// Object points left after table and clutter removal.
    pub scene_points: usize,
    /// Points of the surroundings seen past the object (the free-space
    /// check's context, before each fit's subsample).
    pub context_points: usize,
    /// Subsampled scene points the votes used.
    pub sampled_scene_points: usize,
    /// Model points of the PPF table, and its pairs.
    pub model_points: usize,
    /// Model pairs hashed.
    pub model_pairs: usize,
    /// The table plane removed, if one was found.
    pub table: Option<Plane>,
    /// The spread of the particles before the jitter; the jitter's standard
    /// deviations are these times [`FitParams::jitter_scale`] (with floors).
    pub spread_before_jitter: PoseSpread,
}

impl FitOutcome {
    /// The particles as an equally weighted [`crate::Belief`].
    ///
    /// # Errors
    /// As [`crate::Belief::from_particles`]; a fit's particles are never
    /// empty nor non-finite, so this fails only on a bug.
    pub fn into_belief(self) -> Result<crate::Belief, crate::BeliefError> {
        crate::Belief::from_particles(self.particles)
    }
}

/// Builds `n_particles` pose particles (`world_from_object`) of `model` from
/// the partial cloud `cloud_world` seen from `viewpoint` (the camera's
/// position in the world frame, used to orient normals and to ignore
/// back-facing correspondences). All randomness comes from `rng`, through one
/// derived stream per fit, so the result does not depend on the thread count.
pub fn fit_particles<M: SurfaceModel + ?Sized>(
    cloud_world: &PointCloud,
    viewpoint: &Point3<Real>,
    model: &M,
    n_particles: usize,
    params: &FitParams,
    rng: &mut SeededRng,
) -> Result<FitOutcome, FitError> {
    validate(params)?;
    if n_particles == 0 {
        return Err(FitError::InvalidInput {
            field: "n_particles",
            reason: "must be at least 1".into(),
        });
    }
    if !viewpoint.coords.iter().all(|c| c.is_finite()) {
        return Err(FitError::InvalidInput {
            field: "viewpoint",
            reason: format!("not finite: {viewpoint}"),
        });
    }
    let base = rng.random::<u64>();
    let built = build_model(model, params, &mut seeded_rng(derive_seed(base, 0)))?;
    let (ppf_model, step, diameter) = (&built.ppf, built.step, built.diameter);

    let scene = scene::prepare(
        &cloud_world.points,
        viewpoint,
        params,
        &mut seeded_rng(derive_seed(base, 1)),
    );
    let sampled = voxel_subsample(&scene.oriented, step);
    if scene.oriented.len() < params.min_scene_points || sampled.len() < MIN_SAMPLED_SCENE_POINTS {
        return Err(FitError::TooFewScenePoints {
            found: scene.oriented.len(),
            required: params.min_scene_points,
        });
    }
    let scene_points = &scene.oriented;
    let context = context_points(&scene, viewpoint, diameter / 2.0);
    let icp_full = IcpSettings {
        iterations: params.icp_iterations,
        max_distance: params.icp_max_distance_m,
        huber: params.icp_huber_m,
        accept_distance: params.accept_distance_m,
        centre: built.centre,
        radius: diameter / 2.0,
        min_normal_cos: params.icp_normal_max_angle_rad.cos(),
        free_space_tolerance: params.free_space_tolerance_m,
        check_free_space: true,
    };

    let full_fits = n_particles.min(params.max_full_fits);
    let subset_size = params.scene_subset_points.min(sampled.len());
    let pair_votes_cast = full_fits * params.reference_points.min(subset_size) * subset_size;
    let pair_votes = PairVotes::pays(sampled.len(), pair_votes_cast)
        .then(|| {
            PairVotes::new(
                ppf_model,
                &sampled,
                params.spread_votes,
                pair_votes::MAX_CELLS,
            )
        })
        .flatten();
    let fit_seed = derive_seed(base, 2);
    let fits: Vec<Option<IcpResult>> = (0..full_fits)
        .into_par_iter()
        .map_init(VoteScratch::default, |scratch, i| {
            let mut rng = seeded_rng(derive_seed(fit_seed, i as u64));
            let fit = FitContext {
                model,
                ppf: ppf_model,
                pair_votes: pair_votes.as_ref(),
                sampled: &sampled,
                scene_points,
                context: &context,
                viewpoint,
                params,
                diameter,
                icp: &icp_full,
            };
            fit.full_fit(scratch, &mut rng)
        })
        .collect();
    let (accepted, explained) = accepted_fits(&fits, params)?;

    // A refit starts a few millimetres from a fit that passed the free-space
    // check and returns near it: the march, most of a refit's cost, is not
    // repeated, and the refit is held to the inlier part of the score.
    let icp_refit = IcpSettings {
        iterations: params.refit_iterations,
        check_free_space: false,
        ..icp_full
    };
    let refits = refit_from_accepted(
        model,
        scene_points,
        viewpoint,
        &accepted,
        n_particles - accepted.len(),
        &icp_refit,
        params,
        derive_seed(base, 3),
    );

    let refits_accepted = refits.iter().filter(|(_, ok)| *ok).count();
    let refits_tried = refits.len();
    let fits_accepted = accepted.len();
    let mut particles = accepted;
    particles.extend(refits.into_iter().map(|(p, _)| p));
    let spread_before_jitter = spread::pose_spread(&particles);
    let sigma_t = (spread_before_jitter.sigma_translation * params.jitter_scale)
        .map(|s| s.max(params.min_jitter_translation_m));
    let sigma_r = (spread_before_jitter.sigma_rotation * params.jitter_scale)
        .map(|s| s.max(params.min_jitter_rotation_rad));
    spread::jitter(
        &mut particles,
        &sigma_t,
        &sigma_r,
        &mut seeded_rng(derive_seed(base, 4)),
    );
    Ok(FitOutcome {
        particles,
        fits_tried: full_fits,
        fits_explained: explained,
        fits_accepted,
        refits_tried,
        refits_accepted,
        scene_points: scene_points.len(),
        context_points: context.len(),
        sampled_scene_points: sampled.len(),
        model_points: built.points,
        model_pairs: ppf_model.pair_count(),
        table: scene.table,
        spread_before_jitter,
    })
}

/// The full fits that explain the cloud nearly as well as the best one, and
/// how many explain it at all; an error when too few do.
fn accepted_fits(
    fits: &[Option<IcpResult>],
    params: &FitParams,
) -> Result<(Vec<Pose>, usize), FitError> {
    let full_fits = fits.len();
    // Whether the cloud is explained at all is asked of the fits on their
    // own (`full_fit` returns only fits that pass the absolute thresholds):
    // the fraction of fits that also reach the best pose is no measure of
    // it, since on a mug whose handle is in view that fraction ranges from
    // 10 % to 90 % with the discretisation of model and scene (docs/fit.md).
    let explained = fits.iter().flatten().count();
    if (explained as Real) < params.min_success_fraction * full_fits as Real || explained == 0 {
        return Err(FitError::TooFewFits {
            explained,
            tried: full_fits,
            required_fraction: params.min_success_fraction,
        });
    }
    // A fit is kept when it explains the cloud nearly as well as the best
    // fit of the call: the absolute thresholds only weed out nonsense, the
    // margin separates the right pose from a mug slid along its axis or
    // turned to hide a handle that was seen.
    let best_score = fits
        .iter()
        .flatten()
        .map(score)
        .fold(Real::NEG_INFINITY, Real::max);
    let good_enough = |r: &IcpResult| score(r) >= best_score - params.score_margin;
    let accepted = fits
        .iter()
        .flatten()
        .filter(|r| good_enough(r))
        .map(|r| r.pose)
        .collect();
    Ok((accepted, explained))
}

/// `count` refits, each from a random accepted fit perturbed a little and
/// refined on a random subset of the scene; a refit that explains its
/// points worse than its source does falls back to the source (`false`).
#[allow(
    clippy::too_many_arguments,
    reason = "the refit's inputs, each distinct"
)]
fn refit_from_accepted<M: SurfaceModel + ?Sized>(
    model: &M,
    scene_points: &[Oriented],
    viewpoint: &Point3<Real>,
    accepted: &[Pose],
    count: usize,
    icp_refit: &IcpSettings,
    params: &FitParams,
    seed: u64,
) -> Vec<(Pose, bool)> {
    let icp_evaluate = IcpSettings {
        iterations: 0,
        ..*icp_refit
    };
    (0..count)
        .into_par_iter()
        .map(|j| {
            let mut rng = seeded_rng(derive_seed(seed, j as u64));
            let source = accepted[rng.random_range(0..accepted.len())];
            let start = perturb(
                &source,
                params.refit_translation_sigma_m,
                params.refit_rotation_sigma_rad,
                &mut rng,
            );
            let points = random_subset(scene_points, params.refit_points, &mut rng);
            // Kept when it explains its points about as well as its source
            // explains the same points (the same points, so the comparison
            // is free of the subset's sampling noise).
            let source_fit = refine(model, &points, &[], viewpoint, &source, &icp_evaluate);
            match (
                refine(model, &points, &[], viewpoint, &start, icp_refit),
                source_fit,
            ) {
                (Some(r), Some(s))
                    if acceptable(&r, params)
                        && r.inlier_fraction >= s.inlier_fraction - params.score_margin =>
                {
                    (r.pose, true)
                }
                _ => (source, false),
            }
        })
        .collect()
}

/// The model side of a fit call.
struct BuiltModel {
    /// The hashed pairs.
    ppf: PpfModel,
    /// Model points in the table.
    points: usize,
    /// Sampling step of model and scene (m).
    step: Real,
    /// Diagonal of the samples' bounding box (m).
    diameter: Real,
    /// Centre of that box (object frame).
    centre: Point3<Real>,
}

/// Samples the model, subsamples it to the table's size and hashes it.
fn build_model<M: SurfaceModel + ?Sized>(
    model: &M,
    params: &FitParams,
    rng: &mut SeededRng,
) -> Result<BuiltModel, FitError> {
    let (samples, centre, diameter) = sample_model(model, params, rng)?;
    let distance_step = params.distance_step_fraction * diameter;
    // Coarsen the sampling until the pair table is small enough; the feature
    // quantum stays at the documented fraction of the diameter.
    let mut step = distance_step;
    let mut points = voxel_subsample(&samples, step);
    while points.len() > params.model_max_points {
        step *= 1.1;
        points = voxel_subsample(&samples, step);
    }
    let quantiser = Quantiser::new(distance_step, diameter, params.angle_bins);
    Ok(BuiltModel {
        ppf: PpfModel::new(&points, quantiser),
        points: points.len(),
        step,
        diameter,
        centre,
    })
}

/// `params.model_samples` oriented samples of the model's surface, the
/// centre of their bounding box (object frame) and its diagonal (m).
fn sample_model<M: SurfaceModel + ?Sized>(
    model: &M,
    params: &FitParams,
    rng: &mut SeededRng,
) -> Result<(Vec<Oriented>, Point3<Real>, Real), FitError> {
    let samples: Vec<Oriented> = model
        .sample_surface(params.model_samples, rng)
        .into_iter()
        .map(|(point, normal)| Oriented { point, normal })
        .collect();
    if samples.is_empty() {
        return Err(FitError::InvalidModel {
            reason: "the surface sampler returned no point".into(),
        });
    }
    if samples
        .iter()
        .any(|o| !(o.point.coords.iter().chain(o.normal.iter())).all(|c| c.is_finite()))
    {
        return Err(FitError::InvalidModel {
            reason: "a surface sample is not finite".into(),
        });
    }
    let (mut lo, mut hi) = (samples[0].point, samples[0].point);
    for o in &samples {
        lo = lo.inf(&o.point);
        hi = hi.sup(&o.point);
    }
    let diameter = (hi - lo).norm();
    if diameter <= 0.0 {
        return Err(FitError::InvalidModel {
            reason: "the surface samples are all one point".into(),
        });
    }
    Ok((
        samples,
        Point3::from((lo.coords + hi.coords) / 2.0),
        diameter,
    ))
}

/// What every fit of one call shares.
struct FitContext<'a, M: SurfaceModel + ?Sized> {
    model: &'a M,
    ppf: &'a PpfModel,
    /// The votes of `sampled`'s pairs, when building them paid.
    pair_votes: Option<&'a PairVotes>,
    sampled: &'a [Oriented],
    scene_points: &'a [Oriented],
    context: &'a [Point3<Real>],
    viewpoint: &'a Point3<Real>,
    params: &'a FitParams,
    diameter: Real,
    icp: &'a IcpSettings,
}

impl<M: SurfaceModel + ?Sized> FitContext<'_, M> {
    /// One full fit: vote on a random subset, cluster, refine the best
    /// clusters, keep the best-explaining one if it explains enough.
    fn full_fit(&self, scratch: &mut VoteScratch, rng: &mut SeededRng) -> Option<IcpResult> {
        let subset = random_indices(self.sampled.len(), self.params.scene_subset_points, rng);
        let references = self.params.reference_points.min(subset.len());
        let votes: Vec<(Pose, u32)> = match self.pair_votes {
            Some(table) => subset[..references]
                .iter()
                .filter_map(|&r| table.vote(self.ppf, self.sampled, r, &subset, scratch))
                .collect(),
            None => {
                let points: Vec<Oriented> = subset.iter().map(|&i| self.sampled[i]).collect();
                points[..references]
                    .iter()
                    .filter_map(|r| self.ppf.vote(r, &points, self.params.spread_votes, scratch))
                    .collect()
            }
        };
        let candidates: Vec<Candidate> = votes
            .into_iter()
            .map(|(pose, votes)| Candidate { pose, votes })
            .collect();
        let clusters = cluster_poses(
            candidates,
            self.params.cluster_translation_fraction * self.diameter,
            self.params.cluster_rotation_rad,
        );
        let points = random_subset(self.scene_points, self.params.icp_points, rng);
        let context = random_subset(self.context, self.params.free_space_context_points, rng);
        clusters
            .iter()
            .take(REFINED_CLUSTERS)
            .filter_map(|c| {
                refine(
                    self.model,
                    &points,
                    &context,
                    self.viewpoint,
                    &c.pose,
                    self.icp,
                )
            })
            .filter(|r| acceptable(r, self.params))
            .max_by(|a, b| score(a).total_cmp(&score(b)))
    }
}

/// How well a refined pose explains the cloud: points on the surface, less
/// points it would hide, less surroundings it would cover.
fn score(r: &IcpResult) -> Real {
    r.inlier_fraction - r.occluded_fraction - r.context_occluded_fraction
}

/// The acceptance test of a fit or refit.
fn acceptable(r: &IcpResult, params: &FitParams) -> bool {
    r.inlier_fraction >= params.min_inlier_fraction
        && r.occluded_fraction <= params.max_occluded_fraction
        && r.context_occluded_fraction <= params.max_occluded_fraction
}

/// The removed points (table, floor, clutter) whose line of sight passes
/// within `radius` of the object's centroid before reaching them: the
/// surroundings seen past the object, which a fitted pose must not cover.
/// A sideways handle that the camera would have seen in front of the table
/// covers some of them.
fn context_points(scene: &scene::Scene, eye: &Point3<Real>, radius: Real) -> Vec<Point3<Real>> {
    let n = scene.oriented.len().max(1) as Real;
    let centroid = scene
        .oriented
        .iter()
        .fold(Vector3::zeros(), |s, o| s + o.point.coords)
        / n;
    let to_centre = centroid - eye.coords;
    scene
        .removed
        .iter()
        .copied()
        .filter(|p| {
            let ray = p - eye;
            let t = to_centre.dot(&ray) / ray.norm_squared().max(Real::MIN_POSITIVE);
            t > 0.0 && t < 1.0 && (eye.coords + t * ray - centroid).norm() < radius
        })
        .collect()
}

/// `count` distinct elements drawn uniformly (all of them, shuffled, when
/// there are fewer), by a partial Fisher-Yates shuffle.
fn random_subset<T: Copy>(items: &[T], count: usize, rng: &mut SeededRng) -> Vec<T> {
    random_indices(items.len(), count, rng)
        .into_iter()
        .map(|i| items[i])
        .collect()
}

/// The indices of [`random_subset`]'s elements, drawn the same way.
fn random_indices(len: usize, count: usize, rng: &mut SeededRng) -> Vec<usize> {
    let mut order: Vec<usize> = (0..len).collect();
    let count = count.min(len);
    for k in 0..count {
        let pick = rng.random_range(k..len);
        order.swap(k, pick);
    }
    order.truncate(count);
    order
}

/// `pose` moved by a normal translation and world-frame rotation.
fn perturb(pose: &Pose, sigma_t: Real, sigma_r: Real, rng: &mut SeededRng) -> Pose {
    let mut normal3 = || {
        Vector3::from_fn(|_, _| {
            <StandardNormal as Distribution<Real>>::sample(&StandardNormal, rng)
        })
    };
    let dt = normal3() * sigma_t;
    let dw = normal3() * sigma_r;
    Pose::from_parts(
        Translation3::from(pose.translation.vector + dt),
        UnitQuaternion::from_scaled_axis(dw) * pose.rotation,
    )
}

/// Checks the ranges of every parameter.
fn validate(p: &FitParams) -> Result<(), FitError> {
    let bad = |field: &'static str, reason: &str| {
        Err(FitError::InvalidParams {
            field,
            reason: reason.into(),
        })
    };
    let positive: [(&'static str, Real); 11] = [
        ("icp_normal_max_angle_rad", p.icp_normal_max_angle_rad),
        ("free_space_tolerance_m", p.free_space_tolerance_m),
        ("table_inlier_m", p.table_inlier_m),
        ("cluster_radius_m", p.cluster_radius_m),
        ("distance_step_fraction", p.distance_step_fraction),
        (
            "cluster_translation_fraction",
            p.cluster_translation_fraction,
        ),
        ("cluster_rotation_rad", p.cluster_rotation_rad),
        ("icp_max_distance_m", p.icp_max_distance_m),
        ("icp_huber_m", p.icp_huber_m),
        ("accept_distance_m", p.accept_distance_m),
        ("table_max_tilt_rad", p.table_max_tilt_rad),
    ];
    for (field, value) in positive {
        if !(value.is_finite() && value > 0.0) {
            return bad(field, "must be finite and positive");
        }
    }
    let non_negative: [(&'static str, Real); 5] = [
        ("refit_translation_sigma_m", p.refit_translation_sigma_m),
        ("refit_rotation_sigma_rad", p.refit_rotation_sigma_rad),
        ("jitter_scale", p.jitter_scale),
        ("min_jitter_translation_m", p.min_jitter_translation_m),
        ("min_jitter_rotation_rad", p.min_jitter_rotation_rad),
    ];
    for (field, value) in non_negative {
        if !(value.is_finite() && value >= 0.0) {
            return bad(field, "must be finite and non-negative");
        }
    }
    let fractions: [(&'static str, Real); 5] = [
        ("score_margin", p.score_margin),
        ("max_occluded_fraction", p.max_occluded_fraction),
        ("table_min_fraction", p.table_min_fraction),
        ("min_inlier_fraction", p.min_inlier_fraction),
        ("min_success_fraction", p.min_success_fraction),
    ];
    for (field, value) in fractions {
        if !(0.0..=1.0).contains(&value) {
            return bad(field, "must lie in [0, 1]");
        }
    }
    let counts: [(&'static str, usize, usize); 9] = [
        ("normal_neighbours", p.normal_neighbours, 3),
        ("model_samples", p.model_samples, 2),
        ("model_max_points", p.model_max_points, 2),
        ("angle_bins", p.angle_bins, 4),
        ("scene_subset_points", p.scene_subset_points, 2),
        ("reference_points", p.reference_points, 1),
        ("icp_points", p.icp_points, 6),
        ("refit_points", p.refit_points, 6),
        ("max_full_fits", p.max_full_fits, 1),
    ];
    for (field, value, least) in counts {
        if value < least {
            return bad(field, &format!("must be at least {least}"));
        }
    }
    if p.model_max_points > usize::from(u16::MAX) {
        return bad("model_max_points", "must be at most 65535");
    }
    if Vector3::from(p.up).try_normalize(0.0).is_none() || !p.up.iter().all(|c| c.is_finite()) {
        return bad("up", "must be a finite non-zero vector");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_params_are_valid_and_bad_ones_named() {
        assert!(validate(&FitParams::default()).is_ok());
        let p = FitParams {
            icp_huber_m: Real::NAN,
            ..FitParams::default()
        };
        let err = validate(&p).unwrap_err();
        assert!(err.to_string().contains("icp_huber_m"), "{err}");
        let p = FitParams {
            angle_bins: 1,
            ..FitParams::default()
        };
        assert!(validate(&p).unwrap_err().to_string().contains("angle_bins"));
    }

    #[test]
    fn params_reject_unknown_fields() {
        // serde_json is not a dependency here: serde's own map deserializer
        // drives the derive.
        use serde::de::value::{Error, MapDeserializer};
        let ok: Result<FitParams, Error> = serde::Deserialize::deserialize(MapDeserializer::new(
            vec![("angle_bins", 24usize)].into_iter(),
        ));
        assert_eq!(ok.unwrap().angle_bins, 24);
        let bad: Result<FitParams, Error> = serde::Deserialize::deserialize(MapDeserializer::new(
            vec![("angle_binz", 24usize)].into_iter(),
        ));
        assert!(bad.is_err());
    }

    #[test]
    fn subset_is_distinct_and_bounded() {
        let items: Vec<usize> = (0..50).collect();
        let mut rng = seeded_rng(9);
        let mut s = random_subset(&items, 20, &mut rng);
        assert_eq!(s.len(), 20);
        s.sort_unstable();
        s.dedup();
        assert_eq!(s.len(), 20);
        assert_eq!(random_subset(&items, 80, &mut rng).len(), 50);
    }
}
