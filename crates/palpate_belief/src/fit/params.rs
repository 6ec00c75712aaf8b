//! The tunable parameters of the initial fit, with their defaults.

/// Parameters of [`super::fit_particles`]. Every length is in metres, every
/// angle in radians. The defaults are palpate's choices (the paper and the
/// authors' notes give no figures for the fit); `docs/belief.md#initial-fit`
/// gives the reasons.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct FitParams {
    // --- table removal -------------------------------------------------
    /// Remove the dominant near-horizontal plane (the table) by RANSAC, and
    /// every point below it. Default `true`.
    pub remove_table: bool,
    /// The world's up direction: the table's normal is searched within
    /// [`Self::table_max_tilt_rad`] of it. Default `[0, 0, 1]`.
    pub up: [f64; 3],
    /// Largest angle between the table's normal and `up`. Default 0.5 rad
    /// (29 deg): wide enough for Table I's calibration errors.
    pub table_max_tilt_rad: f64,
    /// A point within this distance of the plane belongs to the table; points
    /// below `plane + this` are removed too. Default 0.006 m (three times the
    /// depth noise at 1 m of a structured-light camera).
    pub table_inlier_m: f64,
    /// RANSAC plane hypotheses. Default 200.
    pub table_ransac_iterations: usize,
    /// The plane is the table only if at least this fraction of the points lie
    /// on it; otherwise nothing is removed. Default 0.15.
    pub table_min_fraction: f64,

    // --- scene cloud ---------------------------------------------------
    /// Keep only the largest Euclidean cluster left after table removal (the
    /// object, not stray points or distant clutter). Default `true`.
    pub keep_largest_cluster: bool,
    /// Two points closer than this are in the same cluster. Default 0.01 m.
    pub cluster_radius_m: f64,
    /// Neighbours of each point in the PCA normal estimate. Default 12.
    pub normal_neighbours: usize,
    /// Fewest scene points (after table removal) a fit accepts. Default 50.
    pub min_scene_points: usize,

    // --- point-pair features ------------------------------------------
    /// Model surface samples drawn before subsampling. Default 4000.
    pub model_samples: usize,
    /// Upper bound on the model points of the PPF table (its pairs are at
    /// most this squared). Default 400 (160,000 pairs).
    pub model_max_points: usize,
    /// Distance quantum of the features and sampling step of model and scene,
    /// as a fraction of the model's diameter. Default 0.05 (Drost et al.).
    pub distance_step_fraction: f64,
    /// Angle bins over a full turn (features use half of them over [0, pi]);
    /// also the bins of the voting angle alpha. Default 30 (12 deg, Drost et
    /// al.).
    pub angle_bins: usize,
    /// Also look features up in the neighbouring bin of each dimension whose
    /// value lies in the outer third of its bin, so that noise at a bin edge
    /// does not lose the vote. Default `true`.
    pub spread_votes: bool,
    /// Scene points (of the subsampled scene) each fit draws at random: the
    /// paired points of the votes. Default 100.
    pub scene_subset_points: usize,
    /// Scene reference points each fit votes for, drawn from its subset.
    /// Default 12.
    pub reference_points: usize,
    /// Poses closer than this in translation join one cluster. Default
    /// 0.1 model diameters, stated as a fraction.
    pub cluster_translation_fraction: f64,
    /// Poses closer than this in rotation join one cluster. Default 0.21 rad
    /// (12 deg, one angle bin).
    pub cluster_rotation_rad: f64,

    // --- ICP -----------------------------------------------------------
    /// Scene points (of the full-resolution object cloud) each ICP draws at
    /// random. Default 200.
    pub icp_points: usize,
    /// Gauss-Newton iterations of a full fit's ICP (it stops earlier once
    /// converged). Default 10.
    pub icp_iterations: usize,
    /// A correspondence farther than this from the model surface is an
    /// outlier. Default 0.01 m.
    pub icp_max_distance_m: f64,
    /// Huber threshold of the point-to-plane residual. Default 0.002 m.
    pub icp_huber_m: f64,
    /// A correspondence (and an inlier) needs the scene and model normals
    /// within this angle. Default 1.05 rad (60 deg): estimated normals are
    /// noisy, but a rim point against a wall's face is 90 deg off.
    pub icp_normal_max_angle_rad: f64,
    /// Free space: a seen point whose line of sight passes deeper than this
    /// inside the fitted model is one the model would hide. Default 0.001 m
    /// (half a mug's wall, which is at most 2 mm deep inside).
    pub free_space_tolerance_m: f64,

    // --- acceptance ----------------------------------------------------
    /// A point within this distance of the fitted surface is an inlier.
    /// Default 0.004 m.
    pub accept_distance_m: f64,
    /// A fit is accepted when at least this fraction of its ICP points are
    /// inliers. Default 0.7.
    pub min_inlier_fraction: f64,
    /// A fit is rejected when more than this fraction of its points would
    /// be hidden by the fitted model (an upside-down mug's bottom would hide
    /// the inside the camera saw), or more than this fraction of the context
    /// points covered. Default 0.05.
    pub max_occluded_fraction: f64,
    /// Context points per fit: points of the surroundings (table, floor)
    /// seen past the object, which the fitted model must not cover (a
    /// handle turned sideways would). Drawn at random per fit; 0 disables.
    /// Default 100.
    pub free_space_context_points: usize,
    /// A fit's score is its inlier fraction less its hidden fraction; fits
    /// scoring more than this below the best fit of the call are rejected.
    /// Default 0.05 (three binomial standard deviations of a 200-point
    /// fraction near 0.95).
    pub score_margin: f64,
    /// The fit fails when fewer than this fraction of the full fits explain
    /// the cloud on their own (pass the inlier and hidden-point tests,
    /// before [`Self::score_margin`] is applied). Default 0.2: over the 400 setups
    /// of docs/fit.md 42-100 % of the fits do; the fraction that also finds
    /// the best pose ranges from 10 % to 93 % with the discretisation, so
    /// it is not what this tests.
    pub min_success_fraction: f64,

    // --- particles -----------------------------------------------------
    /// Full PPF fits to run; when fewer particles are asked for, one fit per
    /// particle. The other particles come from ICP-only refits of perturbed
    /// full-fit results. Default 200.
    pub max_full_fits: usize,
    /// Gauss-Newton iterations of a refit's ICP. Default 4.
    pub refit_iterations: usize,
    /// Scene points of a refit's ICP. Default 60.
    pub refit_points: usize,
    /// Standard deviation of a refit's start perturbation, translation (per
    /// axis). Default 0.003 m.
    pub refit_translation_sigma_m: f64,
    /// Standard deviation of a refit's start perturbation, rotation (per
    /// axis of the rotation vector). Default 0.05 rad (2.9 deg).
    pub refit_rotation_sigma_rad: f64,
    /// The final jitter's standard deviations are the particles' own
    /// standard deviations times this. Default 1.0 (the authors' rule).
    pub jitter_scale: f64,
    /// Floor of the translation jitter's standard deviation. Default 0.0005 m.
    pub min_jitter_translation_m: f64,
    /// Floor of the rotation jitter's standard deviation. Default 0.005 rad.
    pub min_jitter_rotation_rad: f64,
}

impl Default for FitParams {
    fn default() -> Self {
        Self {
            remove_table: true,
            up: [0.0, 0.0, 1.0],
            table_max_tilt_rad: 0.5,
            table_inlier_m: 0.006,
            table_ransac_iterations: 200,
            table_min_fraction: 0.15,
            keep_largest_cluster: true,
            cluster_radius_m: 0.01,
            normal_neighbours: 12,
            min_scene_points: 50,
            model_samples: 4000,
            model_max_points: 400,
            distance_step_fraction: 0.05,
            angle_bins: 30,
            spread_votes: true,
            scene_subset_points: 100,
            reference_points: 12,
            cluster_translation_fraction: 0.1,
            cluster_rotation_rad: 0.21,
            icp_points: 200,
            icp_iterations: 10,
            icp_max_distance_m: 0.01,
            icp_huber_m: 0.002,
            icp_normal_max_angle_rad: 1.05,
            free_space_tolerance_m: 0.001,
            accept_distance_m: 0.004,
            min_inlier_fraction: 0.7,
            max_occluded_fraction: 0.05,
            free_space_context_points: 100,
            score_margin: 0.05,
            min_success_fraction: 0.2,
            max_full_fits: 200,
            refit_iterations: 4,
            refit_points: 60,
            refit_translation_sigma_m: 0.003,
            refit_rotation_sigma_rad: 0.05,
            jitter_scale: 1.0,
            min_jitter_translation_m: 0.0005,
            min_jitter_rotation_rad: 0.005,
        }
    }
}
