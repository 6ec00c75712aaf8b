//! Parameters of the particle belief (the scenario's `[belief]` table).

use crate::error::BeliefError;

/// Largest accepted [`BeliefParams::particles`]: 100 times the authors'
/// 10,000. A trial's memory and time grow linearly in N (particles, their
/// weights and the per-particle likelihoods of an update), so a bound keeps
/// a mistyped count an error instead of an allocation failure that aborts
/// the process; larger sets buy nothing here (docs/scenarios.md).
pub const MAX_PARTICLES: usize = 1_000_000;

/// Largest accepted [`BeliefParams::update_max_configurations`] and
/// [`BeliefParams::mode_starts`]: both multiply the cost of an update by
/// their value.
pub const MAX_PER_UPDATE: usize = 10_000;

/// Where the update reads the contact of a chain that sensed one
/// ([`BeliefParams::touch_reading`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TouchReading {
    /// `h` at the chain's fingertip pad (Section IV-A): a contact elsewhere
    /// on the chain, or with the pad facing away from the surface, reads
    /// `h = 0` at the true pose.
    #[default]
    Pad,
    /// The larger of `h` at the pad and `eta exp(-lambda d)` with `d` the
    /// distance from the chain's nearest link sample at the stop to the
    /// object's surface (0 inside it; `h = 0` beyond `d_max`): the joint
    /// torques that report the contact say which chain touched, not where.
    Chain,
}

/// Parameters of the particle belief, its update, resampling and hypotheses.
///
/// Unknown fields are an error; missing fields take the defaults stated on
/// each field.
#[derive(Debug, Clone, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct BeliefParams {
    /// Number of particles N. Default 10000, the authors' default (docs/authors.md).
    /// A scenario may use fewer (e.g. 2000-5000) to keep a trial's update and
    /// fit short; the update is linear in N. At least 1, at most
    /// [`MAX_PARTICLES`] (1,000,000).
    pub particles: usize,
    /// Number of planning hypotheses k (p1 = density maximum, p2..k drawn by
    /// weight). Default 5, the authors' value. At least 1, at most
    /// `particles` (they are drawn from the particles).
    pub hypotheses: usize,
    /// Roughening: after a resampling, every particle is perturbed by a
    /// zero-mean Gaussian whose standard deviation per tangent component is
    /// `jitter_scale` times the belief's own standard deviation in that
    /// component (see `tangent`). Default 0.1 (palpate's choice: the variance
    /// grows by 1 % per resampling, enough to split duplicates).
    pub jitter_scale: f64,
    /// Lower bound of the translational jitter (m), so that a set that has
    /// collapsed onto one pose still diversifies. Default 0.001 m.
    pub jitter_min_translation_m: f64,
    /// Lower bound of the rotational jitter (rad). Default 0.005 rad (0.29 deg).
    pub jitter_min_rotation_rad: f64,
    /// Factor applied to the jitter when an update collapsed (the evidence
    /// contradicted every particle): the set is widened to search around the
    /// survivors. Default 4.
    pub collapse_jitter_factor: f64,
    /// Resample when the effective sample size falls below this fraction of
    /// N. Default 0.5, the usual choice. The authors resampled after every
    /// update; `1.0` comes close (it resamples unless the weights are exactly
    /// uniform).
    pub resample_ess_fraction: f64,
    /// Traversed configurations contribute sensor readings (`1 - h`, `h`)
    /// only when some sensor pad or link centre has moved at least this far
    /// (m) since the last configuration used; the first and the stop are
    /// always used. Default 0.02 m: readings closer than that are far from
    /// independent evidence (and each costs a likelihood per particle).
    pub update_spacing_m: f64,
    /// At most this many traversed configurations contribute readings
    /// (evenly thinned after the spacing rule; the stop is always kept).
    /// Default 100. At least 1, at most [`MAX_PER_UPDATE`] (10,000).
    pub update_max_configurations: usize,
    /// The penetration test sweeps the robot through the traversed
    /// configurations at this spacing (m, same rule as `update_spacing_m`;
    /// the first and the stop always included). Default 0.005 m, a quarter
    /// of a finger's thickness, so that a link cannot jump over an object
    /// wall between two configurations.
    pub sweep_spacing_m: f64,
    /// Edge (m) of the voxels of the robot's swept volume (world frame,
    /// covering every particle's object). Default 0.0025 m. Grown by 25 %
    /// steps if the grid would exceed 8 million voxels (a very wide belief).
    pub sweep_voxel_m: f64,
    /// Spacing (m) of the object's surface samples tested against the swept
    /// volume (area-uniform draws thinned to one per cell of this edge).
    /// Default 0.007 m (1,049 samples on the mug; 2,412 at 5 mm): a finger
    /// link shrunk by the tolerance is still
    /// 1.4 cm across, so a link through a wall covers samples; the scan of
    /// these samples is most of an update's cost (5 mm costs 1.8x as much).
    pub object_sample_spacing_m: f64,
    /// A robot link penetrates a particle's object when some surface sample
    /// of the object lies deeper than this (m) inside the link. Default
    /// 0.003 m: slack for the voxel size and the testbed's contact
    /// compliance.
    pub penetration_tolerance_m: f64,
    /// At the stop, the links of a chain that sensed contact touch the
    /// object, so they may overlap it by up to this much (m: contact
    /// compliance, the guard's reaction time); deeper is a contradiction
    /// like any other penetration, since the object does not move. Default
    /// 0.005 m.
    pub contact_penetration_tolerance_m: f64,
    /// Exponent applied to every no-contact term `1 - h` (tempering).
    /// Default 1, Section IV-D as specified. `0` drops the no-contact terms
    /// and keeps only the penetration test, which is what the authors' code
    /// did (docs/authors.md); values in between weaken the terms, which are far
    /// from independent along a trajectory.
    pub no_contact_exponent: f64,
    /// Log-likelihood added per configuration at which some robot link
    /// would penetrate the particle's object without a sensed contact
    /// (counted at the object sample the most configurations cover).
    /// Default `ln(1e-6)` = -13.8: almost all weight lost, but finite, so
    /// particles stay ranked by how much they contradict.
    pub penetration_log_likelihood: f64,
    /// Every sensor probability (`h` or `1 - h`) is clamped from below to
    /// this value before its logarithm is taken, so that a single reading
    /// never sends a weight to `-inf`. Default 1e-6 (the same floor as the
    /// penetration penalty).
    pub likelihood_floor: f64,
    /// A chain that sensed contact at the stop must have some link sample
    /// within this distance (m) of the particle's object surface, else the
    /// particle gets `penetration_log_likelihood` (palpate's addition: the
    /// fingertip model of Section IV-A alone says nothing about contacts on
    /// other links; the authors' code used the same link/object test).
    /// Set to a negative value to disable. Default 0.01 m.
    pub touch_tolerance_m: f64,
    /// Where the contact of a chain that sensed one is read: at its
    /// fingertip pad (`pad`, Section IV-A as specified, the default) or
    /// anywhere on its links (`chain`). docs/belief.md, "Where a touch is
    /// read".
    pub touch_reading: TouchReading,
    /// Spacing (m) of the sample points on every robot link's collision
    /// surface, for [`crate::ObservedRobot::new`]. Default 0.01 m: finer than
    /// the finger links (2-7 cm), coarse enough that one update stays fast.
    pub link_sample_spacing_m: f64,
    /// Bandwidth of the Gaussian mean-shift kernel that finds p1, in units of
    /// the belief's standard deviation per tangent component. Default 0.5.
    pub mode_bandwidth: f64,
    /// Number of highest-weight particles mean shift starts from; the mode of
    /// highest kernel density wins. Default 8.
    pub mode_starts: usize,
}

impl Default for BeliefParams {
    fn default() -> Self {
        Self {
            particles: 10_000,
            hypotheses: 5,
            jitter_scale: 0.1,
            jitter_min_translation_m: 0.001,
            jitter_min_rotation_rad: 0.005,
            collapse_jitter_factor: 4.0,
            resample_ess_fraction: 0.5,
            update_spacing_m: 0.02,
            update_max_configurations: 100,
            sweep_spacing_m: 0.005,
            sweep_voxel_m: 0.0025,
            object_sample_spacing_m: 0.007,
            penetration_tolerance_m: 0.003,
            contact_penetration_tolerance_m: 0.005,
            no_contact_exponent: 1.0,
            penetration_log_likelihood: (1e-6f64).ln(),
            likelihood_floor: 1e-6,
            touch_tolerance_m: 0.01,
            touch_reading: TouchReading::Pad,
            link_sample_spacing_m: 0.01,
            mode_bandwidth: 0.5,
            mode_starts: 8,
        }
    }
}

impl BeliefParams {
    /// Checks every field's range; the error names the field.
    ///
    /// # Errors
    /// [`BeliefError::BadParameter`] for the first field out of range.
    pub fn validate(&self) -> Result<(), BeliefError> {
        let bad = |field, value: f64, reason| {
            Err(BeliefError::BadParameter {
                field,
                value,
                reason,
            })
        };
        let finite_nonneg = |v: f64| v.is_finite() && v >= 0.0;
        if self.particles == 0 {
            return bad("particles", 0.0, "must be at least 1");
        }
        if self.particles > MAX_PARTICLES {
            return bad(
                "particles",
                self.particles as f64,
                "must be at most 1000000 (MAX_PARTICLES: memory and time grow linearly in N)",
            );
        }
        if self.hypotheses == 0 {
            return bad("hypotheses", 0.0, "must be at least 1");
        }
        if self.hypotheses > self.particles {
            return bad(
                "hypotheses",
                self.hypotheses as f64,
                "must be at most `particles` (the hypotheses are drawn from the particles)",
            );
        }
        if !finite_nonneg(self.jitter_scale) {
            return bad("jitter_scale", self.jitter_scale, "must be finite and >= 0");
        }
        if !finite_nonneg(self.jitter_min_translation_m) {
            return bad(
                "jitter_min_translation_m",
                self.jitter_min_translation_m,
                "must be finite and >= 0",
            );
        }
        if !finite_nonneg(self.jitter_min_rotation_rad) {
            return bad(
                "jitter_min_rotation_rad",
                self.jitter_min_rotation_rad,
                "must be finite and >= 0",
            );
        }
        if !(self.collapse_jitter_factor.is_finite() && self.collapse_jitter_factor >= 1.0) {
            return bad(
                "collapse_jitter_factor",
                self.collapse_jitter_factor,
                "must be finite and >= 1",
            );
        }
        if !(0.0..=1.0).contains(&self.resample_ess_fraction) {
            return bad(
                "resample_ess_fraction",
                self.resample_ess_fraction,
                "must lie in [0, 1]",
            );
        }
        if !finite_nonneg(self.update_spacing_m) {
            return bad(
                "update_spacing_m",
                self.update_spacing_m,
                "must be finite and >= 0",
            );
        }
        if self.update_max_configurations == 0 {
            return bad("update_max_configurations", 0.0, "must be at least 1");
        }
        if self.update_max_configurations > MAX_PER_UPDATE {
            return bad(
                "update_max_configurations",
                self.update_max_configurations as f64,
                "must be at most 10000 (MAX_PER_UPDATE)",
            );
        }
        if !finite_nonneg(self.sweep_spacing_m) {
            return bad(
                "sweep_spacing_m",
                self.sweep_spacing_m,
                "must be finite and >= 0",
            );
        }
        for (field, value) in [
            ("sweep_voxel_m", self.sweep_voxel_m),
            ("object_sample_spacing_m", self.object_sample_spacing_m),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return bad(field, value, "must be finite and > 0");
            }
        }
        if !finite_nonneg(self.penetration_tolerance_m) {
            return bad(
                "penetration_tolerance_m",
                self.penetration_tolerance_m,
                "must be finite and >= 0",
            );
        }
        if !finite_nonneg(self.contact_penetration_tolerance_m) {
            return bad(
                "contact_penetration_tolerance_m",
                self.contact_penetration_tolerance_m,
                "must be finite and >= 0",
            );
        }
        if !finite_nonneg(self.no_contact_exponent) {
            return bad(
                "no_contact_exponent",
                self.no_contact_exponent,
                "must be finite and >= 0",
            );
        }
        if !(self.penetration_log_likelihood.is_finite() && self.penetration_log_likelihood <= 0.0)
        {
            return bad(
                "penetration_log_likelihood",
                self.penetration_log_likelihood,
                "must be finite and <= 0 (a log-probability)",
            );
        }
        if !(self.likelihood_floor > 0.0 && self.likelihood_floor < 1.0) {
            return bad(
                "likelihood_floor",
                self.likelihood_floor,
                "must lie in (0, 1)",
            );
        }
        if !self.touch_tolerance_m.is_finite() {
            return bad(
                "touch_tolerance_m",
                self.touch_tolerance_m,
                "must be finite (negative disables the touch test)",
            );
        }
        if !(self.link_sample_spacing_m.is_finite() && self.link_sample_spacing_m > 0.0) {
            return bad(
                "link_sample_spacing_m",
                self.link_sample_spacing_m,
                "must be finite and > 0",
            );
        }
        if !(self.mode_bandwidth.is_finite() && self.mode_bandwidth > 0.0) {
            return bad(
                "mode_bandwidth",
                self.mode_bandwidth,
                "must be finite and > 0",
            );
        }
        if self.mode_starts == 0 {
            return bad("mode_starts", 0.0, "must be at least 1");
        }
        if self.mode_starts > MAX_PER_UPDATE {
            return bad(
                "mode_starts",
                self.mode_starts as f64,
                "must be at most 10000 (MAX_PER_UPDATE)",
            );
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        BeliefParams::default().validate().unwrap();
    }

    #[test]
    fn toml_fills_defaults_and_rejects_unknown_fields() {
        let params: BeliefParams = toml::from_str("particles = 2000\nhypotheses = 3").unwrap();
        assert_eq!((params.particles, params.hypotheses), (2000, 3));
        assert_eq!(params.jitter_scale, BeliefParams::default().jitter_scale);
        let err = toml::from_str::<BeliefParams>("particels = 2000").unwrap_err();
        assert!(err.to_string().contains("particels"), "{err}");
    }

    #[test]
    fn particle_count_is_bounded_and_hypotheses_fit_in_it() {
        let with = |particles, hypotheses| {
            BeliefParams {
                particles,
                hypotheses,
                ..BeliefParams::default()
            }
            .validate()
            .map_err(|e| e.to_string())
        };
        assert!(with(MAX_PARTICLES, 5).is_ok());
        let huge = with(200_000_000, 5).unwrap_err();
        assert!(
            huge.contains("particles") && huge.contains("at most"),
            "{huge}"
        );
        let too_many = with(10, 11).unwrap_err();
        assert!(too_many.contains("hypotheses"), "{too_many}");
        assert!(with(10, 10).is_ok());
    }

    #[test]
    fn bad_field_is_named() {
        let params = BeliefParams {
            resample_ess_fraction: 1.5,
            ..BeliefParams::default()
        };
        let err = params.validate().unwrap_err().to_string();
        assert!(err.contains("resample_ess_fraction"), "{err}");
    }
}
