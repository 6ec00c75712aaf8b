//! JSON in, JSON out: the whole job of the `palpate quality` command.
//!
//! Input (every field required, no others allowed; normals point into the
//! object; torque_scale in metres):
//! `{"contacts": [{"point": [x, y, z], "normal": [nx, ny, nz]}], "mu": 0.5,
//! "edges": 8, "center": [x, y, z], "torque_scale": 0.05}`.
//! Output: `{"force_closure":true,"epsilon":0.123}`.
//!
//! The input is read as a `serde_json::Value` and checked field by field so
//! that an error names the offending field by its path
//! (`contacts[2].normal[1]`), which serde's derived errors do not.

use crate::contact::{Contact, QualityParams};
use crate::error::GraspError;
use crate::quality::evaluate;
use palpate_geometry::math::{Point3, Vector3};
use serde_json::{Map, Value};

/// Why a JSON request could not be evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum JsonError {
    /// The text is not JSON.
    #[error("not valid JSON: {0}")]
    Syntax(String),
    /// A field is missing, unknown or of the wrong type.
    #[error("{field}: {problem}")]
    Field {
        /// Path of the field, e.g. `contacts[2].normal`.
        field: String,
        /// What is wrong with it.
        problem: String,
    },
    /// The values are well-formed but unusable (the message names the field).
    #[error(transparent)]
    Grasp(#[from] GraspError),
}

/// Evaluates the request `input` and returns the response text.
///
/// # Errors
/// [`JsonError`] naming the field at fault.
pub fn evaluate_json(input: &str) -> Result<String, JsonError> {
    let (contacts, params) = parse_request(input)?;
    let quality = evaluate(&contacts, &params)?;
    serde_json::to_string(&quality).map_err(|e| JsonError::Syntax(e.to_string()))
}

/// The contacts and parameters of the request `input`.
///
/// # Errors
/// [`JsonError::Syntax`] or [`JsonError::Field`].
pub fn parse_request(input: &str) -> Result<(Vec<Contact>, QualityParams), JsonError> {
    let value: Value = serde_json::from_str(input).map_err(|e| JsonError::Syntax(e.to_string()))?;
    let top = object(
        &value,
        "(request)",
        &["contacts", "mu", "edges", "center", "torque_scale"],
    )?;
    let contacts = field(top, "contacts", "contacts")?
        .as_array()
        .ok_or_else(|| wrong("contacts", "must be an array of contacts"))?
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let path = format!("contacts[{i}]");
            let fields = object(c, &path, &["point", "normal"])?;
            let point = vec3(field(fields, "point", &path)?, &format!("{path}.point"))?;
            let normal = vec3(field(fields, "normal", &path)?, &format!("{path}.normal"))?;
            Ok(Contact::new(Point3::from(point), normal))
        })
        .collect::<Result<Vec<_>, JsonError>>()?;
    let params = QualityParams {
        mu: number(field(top, "mu", "mu")?, "mu")?,
        edges: field(top, "edges", "edges")?
            .as_u64()
            .and_then(|e| usize::try_from(e).ok())
            .ok_or_else(|| wrong("edges", "must be a non-negative integer"))?,
        center: Point3::from(vec3(field(top, "center", "center")?, "center")?),
        torque_scale: number(field(top, "torque_scale", "torque_scale")?, "torque_scale")?,
    };
    Ok((contacts, params))
}

fn wrong(field: &str, problem: &str) -> JsonError {
    JsonError::Field {
        field: field.to_owned(),
        problem: problem.to_owned(),
    }
}

/// `value` as an object whose keys are all in `allowed`.
fn object<'v>(
    value: &'v Value,
    path: &str,
    allowed: &[&str],
) -> Result<&'v Map<String, Value>, JsonError> {
    let map = value
        .as_object()
        .ok_or_else(|| wrong(path, "must be an object"))?;
    if let Some(key) = map.keys().find(|k| !allowed.contains(&k.as_str())) {
        let field = if path.starts_with('(') {
            key.clone()
        } else {
            format!("{path}.{key}")
        };
        return Err(wrong(
            &field,
            &format!("unknown field, expected one of {}", allowed.join(", ")),
        ));
    }
    Ok(map)
}

/// The required key `key` of `map`; `path` names the map's own field.
fn field<'v>(map: &'v Map<String, Value>, key: &str, path: &str) -> Result<&'v Value, JsonError> {
    map.get(key).ok_or_else(|| {
        let field = if path == key {
            key.to_owned()
        } else {
            format!("{path}.{key}")
        };
        wrong(&field, "missing")
    })
}

fn number(value: &Value, path: &str) -> Result<f64, JsonError> {
    value
        .as_f64()
        .ok_or_else(|| wrong(path, "must be a number"))
}

fn vec3(value: &Value, path: &str) -> Result<Vector3<f64>, JsonError> {
    let items = value
        .as_array()
        .filter(|a| a.len() == 3)
        .ok_or_else(|| wrong(path, "must be an array of 3 numbers"))?;
    let mut v = Vector3::zeros();
    for (k, item) in items.iter().enumerate() {
        v[k] = number(item, &format!("{path}[{k}]"))?;
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"{"contacts": [
        {"point": [0.05, 0, 0], "normal": [-1, 0, 0]},
        {"point": [-0.05, 0, 0], "normal": [1, 0, 0]},
        {"point": [0, 0.05, 0], "normal": [0, -1, 0]},
        {"point": [0, -0.05, 0], "normal": [0, 1, 0]}],
        "mu": 0.5, "edges": 8, "center": [0, 0, 0], "torque_scale": 0.05}"#;

    fn error_of(input: &str) -> String {
        evaluate_json(input).unwrap_err().to_string()
    }

    #[test]
    fn good_request_gives_the_quality() {
        let out: serde_json::Value = serde_json::from_str(&evaluate_json(GOOD).unwrap()).unwrap();
        assert_eq!(out["force_closure"], serde_json::Value::Bool(true));
        assert!(out["epsilon"].as_f64().unwrap() > 0.0);
        assert_eq!(out.as_object().unwrap().len(), 2);
    }

    #[test]
    fn errors_name_the_field() {
        assert!(error_of("{").starts_with("not valid JSON"));
        assert_eq!(error_of("[]"), "(request): must be an object");
        assert!(
            error_of(&GOOD.replace("\"mu\"", "\"friction\""))
                .starts_with("friction: unknown field")
        );
        assert_eq!(
            error_of(&GOOD.replace("\"edges\": 8, ", "")),
            "edges: missing"
        );
        assert_eq!(
            error_of(&GOOD.replace("\"edges\": 8", "\"edges\": -8")),
            "edges: must be a non-negative integer"
        );
        assert_eq!(
            error_of(&GOOD.replace("\"mu\": 0.5", "\"mu\": \"0.5\"")),
            "mu: must be a number"
        );
        assert_eq!(
            error_of(&GOOD.replace("[0, 0.05, 0]", "[0, 0.05]")),
            "contacts[2].point: must be an array of 3 numbers"
        );
        assert_eq!(
            error_of(&GOOD.replace("[0, 1, 0]", "[0, null, 0]")),
            "contacts[3].normal[1]: must be a number"
        );
        assert_eq!(
            error_of(&GOOD.replace(
                "\"normal\": [1, 0, 0]",
                "\"normal\": [1, 0, 0], \"force\": 1"
            )),
            "contacts[1].force: unknown field, expected one of point, normal"
        );
        assert_eq!(
            error_of(&GOOD.replace("[0, 1, 0]", "[0, 0, 0]")),
            "contacts[3].normal: must not be zero"
        );
        assert_eq!(
            error_of(&GOOD.replace("\"mu\": 0.5", "\"mu\": -1")),
            "mu = -1: must be finite and >= 0"
        );
        assert_eq!(
            error_of(&GOOD.replace("\"torque_scale\": 0.05", "\"torque_scale\": 0")),
            "torque_scale = 0: must be finite and > 0"
        );
    }
}
