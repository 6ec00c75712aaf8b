//! A scenario composed of layers: the base files it `extends` (base-most
//! first), the file itself, then each `--set` override. Tables merge
//! deeply, a later layer winning; any other value, arrays included, is
//! replaced whole.
//!
//! Each layer keeps what it came from, so that an error in the composed
//! document can be blamed on the layer that wrote the offending key: a
//! file (named with the line of the key) or an override (named as the
//! user wrote it), and so that the relative paths a layer writes resolve
//! against that layer's directory.

use std::path::{Path, PathBuf};

use toml::de::{DeTable, DeValue};

use super::ScenarioError;
use super::overrides::ScenarioOverride;

/// Where a layer comes from.
enum Origin {
    /// A scenario file and its text (to locate keys in it).
    File { path: PathBuf, text: String },
    /// A `--set` override.
    Override(ScenarioOverride),
}

/// One layer: its origin, the directory its relative paths resolve
/// against, and its table (without `extends`).
struct Layer {
    origin: Origin,
    dir: PathBuf,
    table: toml::Table,
}

/// The layers of a scenario, base-most first; the last file layer is the
/// scenario file itself.
pub(super) struct Layers {
    layers: Vec<Layer>,
    /// The scenario file (the one loaded, not a base).
    top: PathBuf,
}

/// One segment of a dotted field path: a key or an array index.
#[derive(Debug, PartialEq)]
enum Segment<'a> {
    Key(&'a str),
    Index(usize),
}

/// Splits `trials[3].seed` into `trials`, `3`, `seed`.
fn segments(field: &str) -> Vec<Segment<'_>> {
    let mut out = Vec::new();
    for part in field.split('.').filter(|p| !p.is_empty()) {
        let mut pieces = part.split('[');
        if let Some(key) = pieces.next().filter(|k| !k.is_empty()) {
            out.push(Segment::Key(key));
        }
        for index in pieces {
            if let Ok(i) = index.trim_end_matches(']').parse() {
                out.push(Segment::Index(i));
            }
        }
    }
    out
}

/// How many leading segments of `path` exist in `table`.
fn defined_depth(table: &toml::Table, path: &[Segment<'_>]) -> usize {
    let Some((Segment::Key(first), rest)) = path.split_first() else {
        return 0;
    };
    let Some(mut value) = table.get(*first) else {
        return 0;
    };
    let mut depth = 1;
    for segment in rest {
        let next = match (segment, value) {
            (Segment::Key(k), toml::Value::Table(t)) => t.get(*k),
            (Segment::Index(i), toml::Value::Array(a)) => a.get(*i),
            _ => None,
        };
        match next {
            Some(v) => {
                value = v;
                depth += 1;
            }
            None => break,
        }
    }
    depth
}

/// Byte offset in `text` of the deepest existing value along `path` (0
/// when none exists or the text does not parse).
fn offset_of(text: &str, path: &[Segment<'_>]) -> usize {
    let Ok(root) = DeTable::parse(text) else {
        return 0;
    };
    let root = DeValue::Table(root.into_inner());
    let mut current = &root;
    let mut offset = 0;
    for segment in path {
        let next = match segment {
            Segment::Key(k) => current.get(*k),
            Segment::Index(i) => current.get(*i),
        };
        match next {
            Some(v) => {
                offset = v.span().start;
                current = v.get_ref();
            }
            None => break,
        }
    }
    offset
}

/// Merges `layer` over `into`: tables deeply, anything else replaced.
fn merge(into: &mut toml::Table, layer: toml::Table) {
    for (key, value) in layer {
        match (into.get_mut(&key), value) {
            (Some(toml::Value::Table(base)), toml::Value::Table(over)) => merge(base, over),
            (_, value) => {
                into.insert(key, value);
            }
        }
    }
}

/// The path that identifies a file, for cycle detection: canonical when it
/// exists (symlinks and `..` resolved), else absolute.
fn identity(path: &Path) -> PathBuf {
    std::fs::canonicalize(path)
        .or_else(|_| std::path::absolute(path))
        .unwrap_or_else(|_| path.to_path_buf())
}

/// Parses one file's text into its table and the base it extends (if
/// any), resolved against the file's directory.
fn parse_file(path: &Path, text: &str) -> Result<(toml::Table, Option<PathBuf>), ScenarioError> {
    let mut table: toml::Table = text
        .parse()
        .map_err(|e| ScenarioError::from_toml(path.to_path_buf(), text, &e))?;
    let base = match table.remove("extends") {
        None => None,
        Some(toml::Value::String(base)) => Some(dir_of(path).join(base)),
        Some(other) => {
            return Err(ScenarioError::invalid(
                path,
                "extends",
                format!(
                    "must be a string (a path relative to this file), not {}",
                    other.type_str()
                ),
            ));
        }
    };
    Ok((table, base))
}

/// The directory relative paths in `path` resolve against.
pub(super) fn dir_of(path: &Path) -> PathBuf {
    path.parent().unwrap_or_else(|| Path::new("")).to_path_buf()
}

impl Layers {
    /// The layers of the scenario file `path` (whose text is `text`): its
    /// bases, read from the file system, the file, then `overrides`.
    pub(super) fn read(
        text: &str,
        path: &Path,
        overrides: &[ScenarioOverride],
    ) -> Result<Self, ScenarioError> {
        let mut files = Vec::new();
        let mut seen = vec![identity(path)];
        let (mut table, mut base) = parse_file(path, text)?;
        let mut current = (path.to_path_buf(), text.to_owned());
        loop {
            let (file, file_text) = current;
            files.push(Layer {
                dir: dir_of(&file),
                table,
                origin: Origin::File {
                    path: file.clone(),
                    text: file_text,
                },
            });
            let Some(next) = base else { break };
            let id = identity(&next);
            if seen.contains(&id) {
                let mut chain: Vec<PathBuf> = files
                    .iter()
                    .filter_map(|l| match &l.origin {
                        Origin::File { path, .. } => Some(path.clone()),
                        Origin::Override(_) => None,
                    })
                    .collect();
                chain.push(next);
                return Err(ScenarioError::ExtendsCycle { path: file, chain });
            }
            seen.push(id);
            let next_text =
                std::fs::read_to_string(&next).map_err(|source| ScenarioError::MissingBase {
                    path: file.clone(),
                    base: next.clone(),
                    source,
                })?;
            (table, base) = parse_file(&next, &next_text)?;
            current = (next, next_text);
        }
        files.reverse();
        let mut layers = Self {
            layers: files,
            top: path.to_path_buf(),
        };
        for o in overrides {
            layers.push_override(o)?;
        }
        Ok(layers)
    }

    /// Adds an override after checking that its key does not reach inside
    /// a value that is not a table (an array of tables in particular).
    fn push_override(&mut self, o: &ScenarioOverride) -> Result<(), ScenarioError> {
        let error = |field: String, message: String| ScenarioError::Override {
            path: self.top.clone(),
            set: o.to_string(),
            field,
            message,
        };
        let key = o.key_segments();
        if key.first().is_some_and(|k| k == "extends") {
            return Err(error(
                "extends".into(),
                "the base file is read before overrides apply; it cannot be set with --set".into(),
            ));
        }
        let merged = self.merged();
        let mut table = &merged;
        for (depth, segment) in key.iter().enumerate().take(key.len() - 1) {
            match table.get(segment) {
                None => break,
                Some(toml::Value::Table(t)) => table = t,
                Some(other) => {
                    return Err(error(
                        key[..=depth].join("."),
                        format!(
                            "is {} {}, not a table: --set cannot set a key inside it \
                             (set the whole value instead)",
                            if other.is_array() { "an" } else { "a" },
                            other.type_str()
                        ),
                    ));
                }
            }
        }
        self.layers.push(Layer {
            dir: dir_of(&self.top),
            table: o.as_layer(),
            origin: Origin::Override(o.clone()),
        });
        Ok(())
    }

    /// True when the scenario is one file, without bases or overrides: its
    /// text is then the document, and toml's own spans locate errors.
    pub(super) fn is_single_file(&self) -> bool {
        self.layers.len() == 1
    }

    /// The composed document.
    pub(super) fn merged(&self) -> toml::Table {
        let mut merged = toml::Table::new();
        for layer in &self.layers {
            merge(&mut merged, layer.table.clone());
        }
        merged
    }

    /// The base files, nearest first.
    pub(super) fn bases(&self) -> Vec<PathBuf> {
        self.layers
            .iter()
            .rev()
            .filter_map(|l| match &l.origin {
                Origin::File { path, .. } if *path != self.top => Some(path.clone()),
                _ => None,
            })
            .collect()
    }

    /// The directory the relative path at `field` (`robot.urdf`) resolves
    /// against: that of the last layer that wrote it.
    pub(super) fn dir_for(&self, field: &str) -> PathBuf {
        let path = segments(field);
        self.layers
            .iter()
            .rev()
            .find(|l| defined_depth(&l.table, &path) == path.len())
            .map_or_else(|| dir_of(&self.top), |l| l.dir.clone())
    }

    /// Deserialises the composed document. Its errors are blamed on the
    /// layer that wrote the field (see [`Self::blame`]).
    pub(super) fn deserialize<T: serde::de::DeserializeOwned>(&self) -> Result<T, ScenarioError> {
        // Through text rather than `Table::try_into`: toml's errors from
        // text carry the span that names the field.
        let text = self.merged().to_string();
        toml::from_str(&text)
            .map_err(|e| self.blame(ScenarioError::from_toml(self.top.clone(), &text, &e)))
    }

    /// Re-targets an error on a field of the composed document at the layer
    /// that wrote the field: the deepest-reaching layer, the later one on a
    /// tie (it won the merge). An override's error names the override; a
    /// file's names the file (and the key's line for a parse error).
    pub(super) fn blame(&self, error: ScenarioError) -> ScenarioError {
        let field = match &error {
            ScenarioError::Parse { field, .. }
            | ScenarioError::Invalid { field, .. }
            | ScenarioError::MissingFile { field, .. } => field.clone(),
            _ => return error,
        };
        let path = segments(&field);
        let mut owner = None;
        let mut best = 0;
        for layer in &self.layers {
            let depth = defined_depth(&layer.table, &path);
            if depth >= best && depth > 0 {
                best = depth;
                owner = Some(layer);
            }
        }
        // A field no layer wrote (a missing top-level field): the scenario
        // file itself.
        let top = self
            .layers
            .iter()
            .rev()
            .find(|l| matches!(l.origin, Origin::File { .. }));
        let Some(owner) = owner.or(top) else {
            return error;
        };
        match (&owner.origin, error) {
            (Origin::Override(o), error) => ScenarioError::Override {
                path: self.top.clone(),
                set: o.to_string(),
                field,
                message: error.reason(),
            },
            (Origin::File { path: file, text }, ScenarioError::Parse { message, .. }) => {
                let (line, column) = super::error::line_column(text, offset_of(text, &path));
                ScenarioError::Parse {
                    path: file.clone(),
                    line,
                    column,
                    field,
                    message,
                }
            }
            (Origin::File { path: file, .. }, ScenarioError::Invalid { reason, .. }) => {
                ScenarioError::invalid(file, field, reason)
            }
            (Origin::File { path: file, .. }, ScenarioError::MissingFile { file: missing, .. }) => {
                ScenarioError::MissingFile {
                    path: file.clone(),
                    field,
                    file: missing,
                }
            }
            (Origin::File { .. }, error) => error,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn field_paths_split_into_keys_and_indices() {
        assert_eq!(
            segments("trials[3].seed"),
            [
                Segment::Key("trials"),
                Segment::Index(3),
                Segment::Key("seed")
            ]
        );
        assert_eq!(segments(""), []);
    }

    #[test]
    fn tables_merge_and_arrays_are_replaced() {
        let mut base: toml::Table = "a = 1\nlist = [1, 2]\n[t]\nx = 1\ny = 2\n".parse().unwrap();
        let over: toml::Table = "list = []\n[t]\ny = 3\nz = 4\n".parse().unwrap();
        merge(&mut base, over);
        let expected: toml::Table = "a = 1\nlist = []\n[t]\nx = 1\ny = 3\nz = 4\n"
            .parse()
            .unwrap();
        assert_eq!(base, expected);
    }

    #[test]
    fn keys_are_found_in_the_text() {
        let text = "seed = 1\n[camera]\nfx = 2\n[[trials]]\nseed = 3\n[[trials]]\nseed = 4\n";
        let at =
            |field: &str| super::super::error::line_column(text, offset_of(text, &segments(field)));
        assert_eq!(at("camera.fx").0, 3);
        assert_eq!(at("trials[1].seed").0, 7);
        // A key that does not exist: its deepest existing parent.
        assert_eq!(at("camera.focal").0, at("camera").0);
        let table: toml::Table = text.parse().unwrap();
        assert_eq!(defined_depth(&table, &segments("trials[1].seed")), 3);
        assert_eq!(defined_depth(&table, &segments("trials[2].seed")), 1);
        assert_eq!(defined_depth(&table, &segments("planner.x")), 0);
    }
}
