//! The scenario's error type, and locating a TOML error in the file: line,
//! column and the dotted path of the field (`camera.fx`, `trials[3].seed`).

use std::path::PathBuf;

/// Why a scenario could not be loaded or used. Every variant names the
/// scenario file; parse and value errors name the field.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The scenario file could not be read.
    #[error("{path}: cannot read scenario: {source}")]
    Read {
        /// The scenario file.
        path: PathBuf,
        /// What the file system said.
        source: std::io::Error,
    },
    /// The file is not valid TOML or does not match the scenario's schema
    /// (unknown field, missing field, wrong type).
    #[error("{path}:{line}:{column}: field `{field}`: {message}")]
    Parse {
        /// The scenario file.
        path: PathBuf,
        /// 1-based line of the error.
        line: usize,
        /// 1-based column of the error.
        column: usize,
        /// Dotted path of the field at the error (`camera.fx`,
        /// `trials[2].seed`; the table's path for a missing field).
        field: String,
        /// What toml/serde said.
        message: String,
    },
    /// A value is out of its domain (not finite, not positive, ...).
    #[error("{path}: field `{field}`: {reason}")]
    Invalid {
        /// The scenario file.
        path: PathBuf,
        /// Dotted path of the field.
        field: String,
        /// What is wrong.
        reason: String,
    },
    /// A file the scenario refers to is missing.
    #[error("{path}: field `{field}`: file {file} does not exist")]
    MissingFile {
        /// The scenario file.
        path: PathBuf,
        /// The field holding the reference.
        field: String,
        /// The resolved path that does not exist.
        file: PathBuf,
    },
    /// A `--set` override gives a field a value the scenario rejects (an
    /// unknown key, a wrong type, a value out of its domain), or reaches
    /// inside a value that is not a table.
    #[error("{path}: --set {set}: field `{field}`: {message}")]
    Override {
        /// The scenario file the override was applied to.
        path: PathBuf,
        /// The override as given (`planner.global_nodes=abc`).
        set: String,
        /// Dotted path of the field.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// The base file named by `extends` cannot be read.
    #[error("{path}: field `extends`: cannot read base scenario {base}: {source}")]
    MissingBase {
        /// The file that extends it.
        path: PathBuf,
        /// The base file, resolved against the extending file's directory.
        base: PathBuf,
        /// What the file system said.
        source: std::io::Error,
    },
    /// The `extends` chain comes back to a file already in it.
    #[error("{path}: field `extends`: cycle {}", display_chain(.chain))]
    ExtendsCycle {
        /// The file whose `extends` closes the cycle.
        path: PathBuf,
        /// The chain, from the scenario file to the repeated file.
        chain: Vec<PathBuf>,
    },
    /// The robot's URDF could not be loaded.
    #[error("{path}: field `robot.urdf`: {source}")]
    Robot {
        /// The scenario file.
        path: PathBuf,
        /// The kinematics error (it names the URDF).
        source: palpate_kinematics::KinematicsError,
    },
    /// The object's mesh could not be loaded.
    #[error("{path}: field `object.mesh`: {source}")]
    Object {
        /// The scenario file.
        path: PathBuf,
        /// The mesh error (it names the mesh file).
        source: palpate_geometry::mesh::MeshError,
    },
}

impl ScenarioError {
    /// The scenario file the error is in (for `Read`, the file that could
    /// not be read).
    #[must_use]
    pub fn file(&self) -> &std::path::Path {
        match self {
            Self::Read { path, .. }
            | Self::Parse { path, .. }
            | Self::Invalid { path, .. }
            | Self::MissingFile { path, .. }
            | Self::Override { path, .. }
            | Self::MissingBase { path, .. }
            | Self::ExtendsCycle { path, .. }
            | Self::Robot { path, .. }
            | Self::Object { path, .. } => path,
        }
    }

    /// The dotted field the error is on (`camera.fx`, `robot.urdf`), when
    /// it is on one: not for a file that cannot be read.
    #[must_use]
    pub fn field(&self) -> Option<&str> {
        match self {
            Self::Read { .. } => None,
            Self::Parse { field, .. }
            | Self::Invalid { field, .. }
            | Self::MissingFile { field, .. }
            | Self::Override { field, .. } => Some(field),
            Self::MissingBase { .. } | Self::ExtendsCycle { .. } => Some("extends"),
            Self::Robot { .. } => Some("robot.urdf"),
            Self::Object { .. } => Some("object.mesh"),
        }
    }

    /// Wraps a toml error, locating it in `source` (the file's text).
    pub(crate) fn from_toml(path: PathBuf, source: &str, error: &toml::de::Error) -> Self {
        let offset = error.span().map_or(0, |s| s.start);
        let (line, column) = line_column(source, offset);
        Self::Parse {
            path,
            line,
            column,
            field: field_path_at(source, offset),
            message: error.message().trim().to_owned(),
        }
    }

    /// What is wrong, without the file and the field (for re-targeting an
    /// error on a field at the `--set` that wrote it).
    pub(crate) fn reason(&self) -> String {
        match self {
            Self::Parse { message, .. } => message.clone(),
            Self::Invalid { reason, .. } => reason.clone(),
            Self::MissingFile { file, .. } => format!("file {} does not exist", file.display()),
            other => other.to_string(),
        }
    }

    /// A value error on `field`.
    pub(crate) fn invalid(
        path: &std::path::Path,
        field: impl Into<String>,
        reason: impl Into<String>,
    ) -> Self {
        Self::Invalid {
            path: path.to_path_buf(),
            field: field.into(),
            reason: reason.into(),
        }
    }
}

/// `a.toml -> b.toml -> a.toml`.
fn display_chain(chain: &[PathBuf]) -> String {
    chain
        .iter()
        .map(|p| p.display().to_string())
        .collect::<Vec<_>>()
        .join(" -> ")
}

/// 1-based line and column (in characters) of byte `offset`.
pub(crate) fn line_column(source: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(source.len());
    let before = &source[..floor_char_boundary(source, offset)];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

fn floor_char_boundary(s: &str, mut i: usize) -> usize {
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// The dotted path of the field at byte `offset`: the enclosing table
/// header (`[camera]`, `[[trials]]` counted as `trials[i]`), then the keys
/// of the (possibly inline-table) assignments that enclose the offset on
/// its line. Comments and multi-line values are handled well enough for
/// error messages; strings containing `=` or braces may confuse it.
fn field_path_at(source: &str, offset: usize) -> String {
    let offset = floor_char_boundary(source, offset.min(source.len()));
    let line_start = source[..offset].rfind('\n').map_or(0, |i| i + 1);
    let mut header = String::new();
    let mut array_counts: std::collections::HashMap<String, usize> =
        std::collections::HashMap::new();
    for line in source[..line_start].lines().chain(std::iter::once(
        source[line_start..].lines().next().unwrap_or(""),
    )) {
        let t = line.trim();
        if let Some(name) = t.strip_prefix("[[").and_then(|r| r.split("]]").next()) {
            let name = name.trim().to_owned();
            let i = array_counts.entry(name.clone()).or_insert(0);
            header = format!("{name}[{i}]");
            *i += 1;
        } else if let Some(name) = t.strip_prefix('[').and_then(|r| r.split(']').next()) {
            header = name.trim().to_owned();
        }
    }
    let line = source[line_start..].lines().next().unwrap_or("");
    let column = offset - line_start;
    let mut keys = assignment_keys(line, column);
    if line.trim_start().starts_with('[') {
        keys.clear();
    }
    std::iter::once(header)
        .chain(keys)
        .filter(|s| !s.is_empty())
        .collect::<Vec<_>>()
        .join(".")
}

/// Keys of the assignments enclosing byte `column` of `line`, outermost
/// first, following inline-table braces. A key that starts at `column`
/// (toml points at the key of an unknown field) counts as enclosing.
fn assignment_keys(line: &str, column: usize) -> Vec<String> {
    let is_key =
        |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '"' || c == '.';
    let bytes = line.as_bytes();
    // Extend over a key that starts at the offset, up to its `=`.
    let mut end = column.min(line.len());
    let mut j = end;
    while j < line.len() && (is_key(bytes[j] as char) || bytes[j] == b' ') {
        j += 1;
    }
    if j < line.len() && bytes[j] == b'=' {
        end = j + 1;
    }
    let mut stack: Vec<String> = Vec::new();
    let mut depth = 0usize;
    for (i, c) in line[..end].char_indices() {
        match c {
            '#' => break,
            '{' => depth += 1,
            '}' => depth = depth.saturating_sub(1),
            '=' => {
                let key: String = line[..i]
                    .trim_end()
                    .chars()
                    .rev()
                    .take_while(|&c| is_key(c))
                    .collect::<Vec<_>>()
                    .into_iter()
                    .rev()
                    .collect();
                stack.truncate(depth);
                stack.push(key.trim_matches('"').to_owned());
            }
            _ => {}
        }
    }
    stack.truncate(depth + 1);
    stack
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_follow_headers_arrays_and_inline_tables() {
        let src = "seed = 1\n[camera]\nfx = \"x\"\n[[trials]]\na = 1\n[[trials]]\nseed = 2\n\
                   [object]\nworld_from_object = { xyz = [0, 0, 0], rpy = [1, 2] }\n";
        let at = |needle: &str| field_path_at(src, src.find(needle).unwrap());
        assert_eq!(at("1\n[camera]"), "seed");
        assert_eq!(at("\"x\""), "camera.fx");
        assert_eq!(at("seed = 2"), "trials[1].seed");
        assert_eq!(at("[1, 2]"), "object.world_from_object.rpy");
        assert_eq!(at("[0, 0, 0]"), "object.world_from_object.xyz");
        assert_eq!(at("[camera]"), "camera");
    }

    #[test]
    fn every_error_names_its_file_and_its_field_when_it_has_one() {
        let toml_error = toml::from_str::<toml::Table>("a = ").expect_err("malformed");
        let parse = ScenarioError::from_toml("s.toml".into(), "a = ", &toml_error);
        assert_eq!(parse.file(), std::path::Path::new("s.toml"));
        assert_eq!(parse.field(), Some("a"));
        let invalid = ScenarioError::invalid(std::path::Path::new("t.toml"), "camera.fx", "< 0");
        assert_eq!(invalid.file(), std::path::Path::new("t.toml"));
        assert_eq!(invalid.field(), Some("camera.fx"));
        let read = ScenarioError::Read {
            path: "u.toml".into(),
            source: std::io::Error::from(std::io::ErrorKind::NotFound),
        };
        assert_eq!(
            (read.file(), read.field()),
            (std::path::Path::new("u.toml"), None)
        );
        let cycle = ScenarioError::ExtendsCycle {
            path: "v.toml".into(),
            chain: vec!["v.toml".into()],
        };
        assert_eq!(cycle.field(), Some("extends"));
    }

    #[test]
    fn line_and_column_are_one_based() {
        assert_eq!(line_column("ab\ncd", 4), (2, 2));
        assert_eq!(line_column("ab", 0), (1, 1));
    }
}
