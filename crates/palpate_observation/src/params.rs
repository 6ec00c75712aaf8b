//! Parameters of the contact observation model (Section IV-A) and of the
//! information-gain factor J (eq. (7)), with the authors' values as defaults.

use palpate_geometry::math::Real;
use palpate_kinematics::{Model, RobotParts};

use crate::error::ObservationError;

/// Which form of the information-gain factor J to compute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum JVariant {
    /// Eq. (7) as printed: `J = 1/(k-1) sum_{i=2..k} exp(-||h(x',p_i) -
    /// h(x',p_1)||_2)`. In `(0, 1]`, and exactly 1 when no hypothesis is
    /// within reach of a sensor. The default.
    #[default]
    Paper,
    /// The authors' code (docs/authors.md): one exponential of the norm of all
    /// stacked differences, divided by `k-1`: `J = exp(-||[h(x',p_2) -
    /// h(x',p_1); ...; h(x',p_k) - h(x',p_1)]||_2) / (k-1)`. In
    /// `(0, 1/(k-1)]`: it equals `1/(k-1)`, not 1, where nothing is within
    /// reach, and equals [`JVariant::Paper`] for `k = 2`.
    AuthorsCode,
}

/// One observed part of the robot: a contact sensor whose pad is the origin
/// of `link`'s frame with the pad's outward normal along the frame's +z.
#[derive(Debug, Clone, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct Sensor {
    /// Name used in logs and reports, unique in a sensor set.
    pub name: String,
    /// The chain a contact report names when this sensor touches.
    pub chain: String,
    /// The link whose frame is the pad frame.
    pub link: String,
}

impl Sensor {
    /// One sensor per pad of the robot's parts ([`RobotParts::pads`]), in
    /// chain order, each named after its pad link.
    #[must_use]
    pub fn pads(model: &Model, parts: &RobotParts) -> Vec<Self> {
        parts
            .pads()
            .map(|(part, link)| Self {
                name: model.link_name(link).to_owned(),
                chain: part.name.clone(),
                link: model.link_name(link).to_owned(),
            })
            .collect()
    }
}

/// Parameters of the observation model and of J.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct ObservationParams {
    /// Decay rate of the contact likelihood with distance (1/m), finite and
    /// `> 0` (0 would make every reading within `d_max_m` certain).
    /// Default 1, the authors' value (docs/authors.md).
    pub lambda: Real,
    /// Range (m) beyond which the contact likelihood is 0, `> 0`. Default
    /// 0.10, the authors' value (docs/authors.md).
    pub d_max_m: Real,
    /// The normaliser eta: the likelihood at the surface, in `(0, 1]`.
    /// Default 1, so that a touch is certain to be sensed and the
    /// likelihood is a probability (docs/deviations.md#d-02). The authors' code
    /// used `1 - exp(-lambda d_max)` (0.0952 with the defaults).
    pub eta: Real,
    /// Which form of J. Default [`JVariant::Paper`], eq. (7).
    pub j_variant: JVariant,
    /// Probability in `[0, 1)` that a reported contact is false (a guard
    /// tripping with nothing there), beyond the paper. The belief update
    /// then weighs a contact report as a mixture of a real touch and a false
    /// one (docs/faults.md), so one false report cannot wipe out the belief.
    /// Default 0: the paper's model, every report is a touch.
    pub false_contact_probability: Real,
    /// Probability in `[0, 1)` that a touch goes unreported, beyond the
    /// paper. The update then weighs the no-contact evidence of an execution
    /// (no sensor read a touch, no link passed through the object) as a
    /// mixture with "a touch was missed" (docs/faults.md). Default 0.
    pub missed_contact_probability: Real,
}

impl Default for ObservationParams {
    fn default() -> Self {
        Self {
            lambda: 1.0,
            d_max_m: 0.10,
            eta: 1.0,
            j_variant: JVariant::Paper,
            false_contact_probability: 0.0,
            missed_contact_probability: 0.0,
        }
    }
}

impl ObservationParams {
    /// The authors' normaliser `1 - exp(-lambda d_max)` (docs/authors.md), to set
    /// [`Self::eta`] to when reproducing their code.
    #[must_use]
    pub fn authors_eta(&self) -> Real {
        1.0 - (-self.lambda * self.d_max_m).exp()
    }

    /// True when the model allows false or missed contacts.
    #[must_use]
    pub fn models_faults(&self) -> bool {
        self.false_contact_probability > 0.0 || self.missed_contact_probability > 0.0
    }

    /// Checks every field's range and that the sensor names are unique.
    pub fn validate(&self) -> Result<(), ObservationError> {
        let check = |field, value: Real, ok: bool, reason| {
            if ok {
                Ok(())
            } else {
                Err(ObservationError::InvalidParameter {
                    field,
                    value,
                    reason,
                })
            }
        };
        check(
            "lambda",
            self.lambda,
            self.lambda.is_finite() && self.lambda > 0.0,
            "must be finite and > 0 (at 0 the likelihood is eta at every distance \
             within d_max_m, so a reading contradicts every particle alike and erases the belief)",
        )?;
        check(
            "d_max_m",
            self.d_max_m,
            self.d_max_m.is_finite() && self.d_max_m > 0.0,
            "must be finite and > 0",
        )?;
        check(
            "eta",
            self.eta,
            self.eta > 0.0 && self.eta <= 1.0,
            "must lie in (0, 1]",
        )?;
        for (field, p) in [
            ("false_contact_probability", self.false_contact_probability),
            (
                "missed_contact_probability",
                self.missed_contact_probability,
            ),
        ] {
            check(
                field,
                p,
                (0.0..1.0).contains(&p),
                "must lie in [0, 1) (at 1 every reading would be ignored)",
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_lambda_is_rejected() {
        let params = ObservationParams {
            lambda: 0.0,
            ..ObservationParams::default()
        };
        let err = params.validate().unwrap_err().to_string();
        assert!(err.contains("lambda") && err.contains("> 0"), "{err}");
    }

    #[test]
    fn defaults_are_the_authors_values_and_valid() {
        let p = ObservationParams::default();
        p.validate().unwrap();
        assert_eq!((p.lambda, p.d_max_m, p.eta), (1.0, 0.10, 1.0));
        assert!((p.authors_eta() - 0.095_162_581_964).abs() < 1e-9);
    }

    #[test]
    fn out_of_range_fields_are_named() {
        type Edit = fn(&mut ObservationParams);
        let cases: [(Edit, &str); 6] = [
            (
                |p| p.false_contact_probability = 1.0,
                "false_contact_probability",
            ),
            (
                |p| p.missed_contact_probability = -0.1,
                "missed_contact_probability",
            ),
            (|p| p.eta = 1.5, "eta"),
            (|p| p.eta = Real::NAN, "eta"),
            (|p| p.lambda = -1.0, "lambda"),
            (|p| p.d_max_m = 0.0, "d_max_m"),
        ];
        for (edit, field) in cases {
            let mut p = ObservationParams::default();
            edit(&mut p);
            let err = p.validate().unwrap_err();
            assert!(err.to_string().contains(field), "{err}");
        }
    }
}
