//! `--set section.key=value`: one change to a scenario made on the command
//! line instead of in the file (docs/scenarios.md).
//!
//! The key is a dotted path of bare TOML keys of any depth (`seed`,
//! `planner.global_nodes`, `camera.noise.min_range_m`); the value is a TOML
//! value (`400`, `0.5`, `"paper"`, `[1, 2]`, `{ min = 0, max = 1 }`) or,
//! when it is not valid TOML, the text itself as a string, so that
//! `observation.j_variant=authors_code` needs no shell-quoted quotes.
//! Indexing into arrays (`trials[0].seed`) is not supported: an array is
//! replaced whole (`trials=[]`).

use std::fmt;
use std::str::FromStr;

/// One `--set key=value` override. Parse it with [`str::parse`]; apply it
/// with [`super::Scenario::load_with_overrides`].
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioOverride {
    /// The key's segments (`["planner", "global_nodes"]`).
    key: Vec<String>,
    /// The parsed value.
    value: toml::Value,
    /// The text it was parsed from, trimmed (`planner.global_nodes=400`),
    /// to name it in errors as the user wrote it.
    text: String,
}

/// Why a `--set` argument is not of the form `section.key=value`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("--set {text}: {reason}")]
pub struct OverrideSyntaxError {
    /// The argument as given.
    pub text: String,
    /// What is wrong with it.
    pub reason: String,
}

impl ScenarioOverride {
    /// The dotted key (`planner.global_nodes`).
    #[must_use]
    pub fn key(&self) -> String {
        self.key.join(".")
    }

    /// The key's segments.
    #[must_use]
    pub fn key_segments(&self) -> &[String] {
        &self.key
    }

    /// The value.
    #[must_use]
    pub fn value(&self) -> &toml::Value {
        &self.value
    }

    /// The override as a one-entry nested table (`{ planner = {
    /// global_nodes = 400 } }`), to be merged over the scenario like a
    /// file that extends it.
    pub(crate) fn as_layer(&self) -> toml::Table {
        let mut value = self.value.clone();
        for segment in self.key.iter().skip(1).rev() {
            let mut table = toml::Table::new();
            table.insert(segment.clone(), value);
            value = toml::Value::Table(table);
        }
        let mut layer = toml::Table::new();
        // `key` has at least one segment (checked when parsing).
        if let Some(first) = self.key.first() {
            layer.insert(first.clone(), value);
        }
        layer
    }
}

impl fmt::Display for ScenarioOverride {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

impl FromStr for ScenarioOverride {
    type Err = OverrideSyntaxError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let error = |reason: &str| OverrideSyntaxError {
            text: s.to_owned(),
            reason: reason.to_owned(),
        };
        let Some((key, raw)) = s.split_once('=') else {
            return Err(error("expected section.key=value (no `=`)"));
        };
        let (key, raw) = (key.trim(), raw.trim());
        if key.is_empty() {
            return Err(error("the key before `=` is empty"));
        }
        let segments: Vec<String> = key.split('.').map(str::to_owned).collect();
        for segment in &segments {
            if segment.is_empty() {
                return Err(error(&format!("the key `{key}` has an empty segment")));
            }
            if segment.contains('[') {
                return Err(error(
                    "keys inside arrays (`trials[0].seed`) cannot be set; \
                     set the whole array instead (`trials=[...]`)",
                ));
            }
            let bare = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '-';
            if !segment.chars().all(bare) {
                return Err(error(&format!(
                    "`{segment}` is not a bare TOML key (letters, digits, `_`, `-`)"
                )));
            }
        }
        let value = raw
            .parse::<toml::Value>()
            .unwrap_or_else(|_| toml::Value::String(raw.to_owned()));
        Ok(Self {
            key: segments,
            value,
            text: format!("{key}={raw}"),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(s: &str) -> ScenarioOverride {
        s.parse().unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn values_are_toml_or_else_strings() {
        assert_eq!(
            parse("planner.global_nodes=400").value(),
            &toml::Value::Integer(400)
        );
        assert_eq!(parse("a.b = 0.5").value(), &toml::Value::Float(0.5));
        assert_eq!(
            parse("observation.j_variant=authors_code").value(),
            &toml::Value::String("authors_code".into())
        );
        assert_eq!(
            parse("observation.j_variant=\"paper\"").value(),
            &toml::Value::String("paper".into())
        );
        assert_eq!(
            parse("robot.urdf=robots/other.urdf").value(),
            &toml::Value::String("robots/other.urdf".into())
        );
        let range = parse("study.linear_m={ min = 0.01, max = 0.02 }");
        assert!(range.value().as_table().is_some_and(|t| t.len() == 2));
        // Only the first `=` separates key and value.
        assert_eq!(parse("a=b=c").value(), &toml::Value::String("b=c".into()));
    }

    #[test]
    fn keys_nest_into_a_layer() {
        let o = parse(" camera.noise.min_range_m = 0.4 ");
        assert_eq!(o.key(), "camera.noise.min_range_m");
        assert_eq!(o.to_string(), "camera.noise.min_range_m=0.4");
        let layer = o.as_layer();
        assert_eq!(
            layer["camera"]["noise"]["min_range_m"].as_float(),
            Some(0.4)
        );
        assert_eq!(parse("seed=7").as_layer()["seed"].as_integer(), Some(7));
    }

    #[test]
    fn malformed_overrides_are_syntax_errors() {
        for bad in [
            "planner.global_nodes",
            "=3",
            " =3",
            "a..b=1",
            "trials[0].seed=1",
            "a b=1",
        ] {
            let err = bad.parse::<ScenarioOverride>().unwrap_err();
            assert_eq!(err.text, bad);
            assert!(
                err.to_string().starts_with(&format!("--set {bad}: ")),
                "{err}"
            );
        }
    }
}
