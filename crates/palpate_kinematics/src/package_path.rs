//! The ROS package path: where a URDF's `package://NAME/rest` mesh URIs
//! resolve.
//!
//! A [`PackagePath`] is an ordered list of directories. The caller builds
//! it (the `palpate` CLI from `--package-path`, then `ROS_PACKAGE_PATH`,
//! [`PackagePath::from_env`]); model loading only reads it, so a library
//! user gets no search path it did not ask for and a URDF without
//! `package://` URIs loads exactly as before.
//!
//! The rule ([`PackagePath::resolve`]), the ROS convention one level deep:
//! for each directory `D` in order, the package `NAME` may be
//! 1. `D` itself, when its last component is `NAME`;
//! 2. `D/NAME`, any directory (a `package.xml` is not required there: a
//!    directory named like the package was put there on purpose);
//! 3. `D/*/NAME` holding a `package.xml`, subdirectories in sorted order
//!    (a workspace's `src/NAME`; without the marker, any directory two
//!    levels down would match by accident).
//!
//! The first candidate holding the file `rest` wins. Package directories
//! found without that file do not stop the search (a stale copy earlier on
//! the path must not hide a complete one later), but the error names them.

use std::ffi::OsStr;
use std::path::{Path, PathBuf};

/// The environment variable the ROS tools read the package path from.
pub const ROS_PACKAGE_PATH: &str = "ROS_PACKAGE_PATH";

/// The prefix of the URIs a [`PackagePath`] resolves.
const SCHEME: &str = "package://";

/// An ordered list of directories searched for ROS packages.
///
/// ```
/// use palpate_kinematics::PackagePath;
/// let path = PackagePath::with_dirs(["/opt/ws/src"])
///     .followed_by(PackagePath::from_env_value(Some("/a:/b".as_ref())));
/// assert_eq!(path.dirs().len(), 3);
/// ```
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct PackagePath {
    dirs: Vec<PathBuf>,
}

impl PackagePath {
    /// These directories, in this order; empty paths are left out (they
    /// would mean the current directory by accident).
    #[must_use]
    pub fn with_dirs<I, P>(dirs: I) -> Self
    where
        I: IntoIterator<Item = P>,
        P: Into<PathBuf>,
    {
        Self {
            dirs: dirs
                .into_iter()
                .map(Into::into)
                .filter(|d| !d.as_os_str().is_empty())
                .collect(),
        }
    }

    /// The directories of a list such as `ROS_PACKAGE_PATH`'s, separated
    /// as the platform separates `PATH` (`:` on Unix); empty entries
    /// (`a::b`, a trailing `:`) are left out.
    #[must_use]
    pub fn from_list(list: &OsStr) -> Self {
        Self::with_dirs(std::env::split_paths(list))
    }

    /// The directories of the `ROS_PACKAGE_PATH` environment variable;
    /// empty when it is not set.
    #[must_use]
    pub fn from_env() -> Self {
        Self::from_env_value(std::env::var_os(ROS_PACKAGE_PATH).as_deref())
    }

    /// [`Self::from_env`] given the variable's value (`None`: not set), so
    /// that the parsing is tested without touching the process environment.
    #[must_use]
    pub fn from_env_value(value: Option<&OsStr>) -> Self {
        value.map_or_else(Self::default, Self::from_list)
    }

    /// These directories, then those of `later`.
    #[must_use]
    pub fn followed_by(mut self, later: Self) -> Self {
        self.dirs.extend(later.dirs);
        self
    }

    /// The directories, in search order.
    #[must_use]
    pub fn dirs(&self) -> &[PathBuf] {
        &self.dirs
    }

    /// True when there is no directory to search.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.dirs.is_empty()
    }

    /// The file a `package://NAME/rest` URI names (see the module doc for
    /// the rule).
    ///
    /// # Errors
    /// [`PackageUriError::Malformed`] for a URI without a package name or a
    /// relative `rest`; [`PackageUriError::NotFound`] naming every
    /// directory searched when no package `NAME` holds `rest`.
    pub fn resolve(&self, uri: &str) -> Result<PathBuf, PackageUriError> {
        let malformed = |reason: &str| PackageUriError::Malformed {
            uri: uri.to_owned(),
            reason: reason.to_owned(),
        };
        let tail = uri
            .strip_prefix(SCHEME)
            .ok_or_else(|| malformed("does not start with package://"))?;
        let (package, rest) = tail
            .split_once('/')
            .ok_or_else(|| malformed("no file after the package name"))?;
        if package.is_empty() {
            return Err(malformed("no package name"));
        }
        if rest.is_empty() || Path::new(rest).has_root() {
            return Err(malformed(
                "the file after the package name must be a non-empty relative path",
            ));
        }
        let mut found_without_file = Vec::new();
        for dir in &self.dirs {
            for candidate in package_candidates(dir, package) {
                let file = candidate.join(rest);
                if file.is_file() {
                    return Ok(file);
                }
                found_without_file.push(candidate);
            }
        }
        Err(PackageUriError::NotFound {
            uri: uri.to_owned(),
            package: package.to_owned(),
            searched: self.dirs.clone(),
            missing: self.dirs.iter().filter(|d| !d.is_dir()).cloned().collect(),
            found_without_file,
        })
    }
}

/// The directories under `dir` that may be the package `name`, in the
/// order of the module doc's rule.
fn package_candidates(dir: &Path, name: &str) -> Vec<PathBuf> {
    let mut found = Vec::new();
    if !dir.is_dir() {
        return found;
    }
    if dir.file_name() == Some(OsStr::new(name)) {
        found.push(dir.to_path_buf());
    }
    let direct = dir.join(name);
    if direct.is_dir() {
        found.push(direct);
    }
    // An unreadable directory has no nested packages to offer; it is still
    // named among the searched ones if nothing is found.
    let mut subdirs: Vec<PathBuf> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .filter_map(Result::ok)
        .map(|entry| entry.path())
        .filter(|p| p.is_dir())
        .collect();
    // read_dir's order is the file system's: sorted, the same tree always
    // resolves to the same file.
    subdirs.sort();
    found.extend(
        subdirs
            .into_iter()
            .map(|sub| sub.join(name))
            .filter(|nested| nested.join("package.xml").is_file()),
    );
    found
}

/// A `package://` URI that does not resolve.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PackageUriError {
    /// Not of the form `package://NAME/relative/path`.
    #[error("`{uri}`: {reason}")]
    Malformed {
        /// The URI as written.
        uri: String,
        /// What is wrong with it.
        reason: String,
    },
    /// No package of that name on the path holds the file.
    #[error("`{uri}`: {}", self.reason())]
    NotFound {
        /// The URI as written.
        uri: String,
        /// The package name in it.
        package: String,
        /// Every directory of the package path, in search order.
        searched: Vec<PathBuf>,
        /// Those of `searched` that are not directories.
        missing: Vec<PathBuf>,
        /// Package directories found that lack the file.
        found_without_file: Vec<PathBuf>,
    },
}

impl PackageUriError {
    /// The message without the URI, for an error that names it already
    /// (a link's collision mesh).
    #[must_use]
    pub fn reason(&self) -> String {
        match self {
            Self::Malformed { reason, .. } => reason.clone(),
            Self::NotFound {
                package,
                searched,
                missing,
                found_without_file,
                ..
            } => {
                if searched.is_empty() {
                    // A model does not read the environment: an empty path
                    // may mean the caller did not, or that it was unset.
                    return format!(
                        "cannot find package `{package}`: the package path is empty \
                         (no directory holding ROS packages was given, e.g. from \
                         {ROS_PACKAGE_PATH})"
                    );
                }
                let list = |dirs: &[PathBuf]| {
                    dirs.iter()
                        .map(|d| d.display().to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                };
                let mut text = format!(
                    "no package `{package}` holding the file on the package path; searched: {}",
                    list(searched)
                );
                if !missing.is_empty() {
                    text.push_str(&format!(" (not directories: {})", list(missing)));
                }
                if !found_without_file.is_empty() {
                    text.push_str(&format!(
                        " (package directories without the file: {})",
                        list(found_without_file)
                    ));
                }
                text
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh directory for one test (under the system's temp directory,
    /// named by the test and the process: nextest runs tests as separate
    /// processes, in parallel).
    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!(
            "palpate_package_path_{name}_{}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// A package `name` in `parent`: its `package.xml` (if `marked`) and
    /// the file `rest` in it.
    fn package(parent: &Path, name: &str, marked: bool, rest: &str) -> PathBuf {
        let dir = parent.join(name);
        let file = dir.join(rest);
        std::fs::create_dir_all(file.parent().unwrap()).unwrap();
        if marked {
            std::fs::write(dir.join("package.xml"), "<package/>").unwrap();
        }
        std::fs::write(&file, "v 0 0 0\n").unwrap();
        dir
    }

    #[test]
    fn a_package_in_a_directory_of_the_path_resolves() {
        let root = scratch("direct");
        let pkg = package(&root, "pkg", true, "meshes/x.obj");
        let path = PackagePath::with_dirs([&root]);
        assert_eq!(
            path.resolve("package://pkg/meshes/x.obj").unwrap(),
            pkg.join("meshes/x.obj")
        );
        // A directory named like the package needs no package.xml.
        let loose = package(&root, "loose", false, "a.stl");
        assert_eq!(
            path.resolve("package://loose/a.stl").unwrap(),
            loose.join("a.stl")
        );
        // The path's entry may be the package itself.
        let itself = PackagePath::with_dirs([&pkg]);
        assert_eq!(
            itself.resolve("package://pkg/meshes/x.obj").unwrap(),
            pkg.join("meshes/x.obj")
        );
    }

    #[test]
    fn a_package_nested_in_a_workspace_resolves_with_its_package_xml() {
        let ws = scratch("nested");
        let pkg = package(&ws.join("src"), "robot_description", true, "m/x.obj");
        let path = PackagePath::with_dirs([&ws]);
        assert_eq!(
            path.resolve("package://robot_description/m/x.obj").unwrap(),
            pkg.join("m/x.obj")
        );
        // Two levels down without package.xml is not a package.
        package(&ws.join("build"), "unmarked", false, "m/x.obj");
        let err = path.resolve("package://unmarked/m/x.obj").unwrap_err();
        assert!(matches!(err, PackageUriError::NotFound { .. }), "{err}");
    }

    #[test]
    fn directories_are_searched_in_order_and_a_copy_without_the_file_does_not_hide_one_with_it() {
        let root = scratch("order");
        let (first, second) = (root.join("first"), root.join("second"));
        let a = package(&first, "pkg", true, "x.obj");
        let b = package(&second, "pkg", true, "x.obj");
        package(&second, "pkg", true, "only_second.obj");
        let path = PackagePath::with_dirs([&first, &second]);
        assert_eq!(
            path.resolve("package://pkg/x.obj").unwrap(),
            a.join("x.obj")
        );
        let swapped = PackagePath::with_dirs([&second, &first]);
        assert_eq!(
            swapped.resolve("package://pkg/x.obj").unwrap(),
            b.join("x.obj")
        );
        assert_eq!(
            path.resolve("package://pkg/only_second.obj").unwrap(),
            b.join("only_second.obj")
        );
    }

    #[test]
    fn the_environment_value_is_a_colon_separated_list() {
        assert!(PackagePath::from_env_value(None).is_empty());
        assert!(PackagePath::from_env_value(Some(OsStr::new(""))).is_empty());
        let path = PackagePath::from_env_value(Some(OsStr::new("/a::/b/c:")));
        assert_eq!(path.dirs(), [PathBuf::from("/a"), PathBuf::from("/b/c")]);
        // The caller's directories come first, then the environment's.
        let both = PackagePath::with_dirs(["/cli"]).followed_by(path);
        assert_eq!(
            both.dirs(),
            ["/cli", "/a", "/b/c"].map(PathBuf::from).as_slice()
        );
    }

    #[test]
    fn a_package_not_found_names_the_uri_and_every_directory_searched() {
        let root = scratch("missing");
        let pkg = package(&root, "pkg", true, "meshes/other.obj");
        let gone = root.join("does_not_exist");
        let path = PackagePath::with_dirs([&root, &gone]);
        let err = path.resolve("package://pkg/meshes/x.obj").unwrap_err();
        let text = err.to_string();
        for needle in [
            "package://pkg/meshes/x.obj".to_owned(),
            root.display().to_string(),
            gone.display().to_string(),
            pkg.display().to_string(),
        ] {
            assert!(text.contains(&needle), "{needle} not in: {text}");
        }
        assert!(text.contains("not directories"), "{text}");
        let err = path.resolve("package://absent/x.obj").unwrap_err();
        assert!(err.to_string().contains("`absent`"), "{err}");
        // The reason alone does not repeat the URI.
        assert!(!err.reason().contains("package://"), "{}", err.reason());

        let empty = PackagePath::default().resolve("package://pkg/x.obj");
        let text = empty.unwrap_err().to_string();
        assert!(
            text.contains("package://pkg/x.obj") && text.contains("empty"),
            "{text}"
        );
    }

    #[test]
    fn malformed_uris_are_errors_not_panics() {
        let path = PackagePath::with_dirs(["/"]);
        for uri in [
            "package://",
            "package://pkg",
            "package://pkg/",
            "package:///x.obj",
            "package://pkg//abs.obj",
            "file:///x.obj",
        ] {
            let err = path.resolve(uri).unwrap_err();
            assert!(
                matches!(err, PackageUriError::Malformed { .. }),
                "{uri}: {err:?}"
            );
            assert!(err.to_string().contains(uri), "{err}");
        }
    }
}
