//! `cargo xtask tidy`: checks the layering ARCHITECTURE.md states against
//! the code, and fails naming each departure.
//!
//! - The crate dependency edges `cargo metadata` reports are those of
//!   ARCHITECTURE.md's "Dependencies" table, no more, no fewer ([`edges`]).
//! - Invariant 1: rapier is a dependency of `palpate_testbed` only, and the
//!   testbed one of the orchestrator and what sits above it (the packages
//!   that depend on `palpate`) only; no source outside the testbed names
//!   rapier.
//! - Invariant 4: no source outside `palpate_geometry::convert` names glam
//!   (`glam::...`, `use parry3d_f64::glam`), in code rather than comments or
//!   strings ([`sources`]), and no package but `palpate_geometry` depends on
//!   it.
//! - Inside each package, the module files of its `src/` tree name each
//!   other without a cycle ([`modules`]).
//!
//! CI runs it (`.ci/run`); it takes a second.

mod edges;
mod modules;
mod sources;

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::Context;
use serde::Deserialize;

/// The package that may depend on rapier.
const RAPIER_USER: &str = "palpate_testbed";
/// The orchestrator: it and the packages above it may use the testbed.
const ORCHESTRATOR: &str = "palpate";
/// The package that may depend on glam.
const GLAM_USER: &str = "palpate_geometry";
/// The only source file that may name glam.
const GLAM_FILE: &str = "crates/palpate_geometry/src/convert.rs";
/// The directory whose sources may name rapier.
const RAPIER_DIR: &str = "crates/palpate_testbed";

/// Arguments of `cargo xtask tidy` (none).
#[derive(Debug, Clone, PartialEq, Eq, clap::Args)]
pub struct TidyArgs {}

/// The part of `cargo metadata --format-version 1 --no-deps` read here.
#[derive(Debug, Deserialize)]
struct Metadata {
    packages: Vec<Package>,
}

#[derive(Debug, Deserialize)]
struct Package {
    name: String,
    dependencies: Vec<Dependency>,
    /// Its `Cargo.toml`: its sources are in `src/` beside it.
    manifest_path: PathBuf,
}

#[derive(Debug, Deserialize)]
struct Dependency {
    /// The package's name (not the name it is renamed to).
    name: String,
    /// `null` for normal dependencies, `"dev"` or `"build"`.
    kind: Option<String>,
}

/// Runs every check; exits with status 1 listing every problem found.
pub fn run(_args: &TidyArgs) -> anyhow::Result<()> {
    let report = check(&crate::workspace::project_root())?;
    if !report.problems.is_empty() {
        for p in &report.problems {
            eprintln!("tidy: {p}");
        }
        eprintln!(
            "tidy: {} problem(s): fix the code or ARCHITECTURE.md (its \"Dependencies\" table and \
             diagram, its invariants); break a module import cycle by moving what the lower file \
             names into it or below it",
            report.problems.len()
        );
        std::process::exit(1);
    }
    println!(
        "tidy: the dependencies of {} packages match ARCHITECTURE.md; rapier only in {RAPIER_USER}, \
         glam only in palpate_geometry::convert, no module import cycle ({} Rust files)",
        report.packages, report.files
    );
    Ok(())
}

/// What the checks found in a workspace.
#[derive(Debug)]
struct Report {
    /// One message per problem; empty when the workspace is tidy.
    problems: Vec<String>,
    /// Workspace packages compared.
    packages: usize,
    /// Rust files read.
    files: usize,
}

/// Every check on the workspace at `root`.
fn check(root: &Path) -> anyhow::Result<Report> {
    let doc_path = root.join("ARCHITECTURE.md");
    let doc = std::fs::read_to_string(&doc_path)
        .with_context(|| format!("cannot read {}", doc_path.display()))?;
    let documented =
        edges::parse_table(&doc).map_err(|e| anyhow::anyhow!("ARCHITECTURE.md: {e}"))?;
    let metadata = metadata(root)?;
    let actual = graph(&metadata);

    let mut problems = edges::differences(&actual, &documented);
    problems.extend(dependency_invariants(&actual));
    for package in &metadata.packages {
        let sources = modules::read(&package.manifest_path.with_file_name("src"))?;
        problems.extend(modules::cycles(&package.name, &sources));
    }
    let files = sources::rust_files(root)?;
    for file in &files {
        let text = std::fs::read_to_string(file)
            .with_context(|| format!("cannot read {}", file.display()))?;
        let relative = file.strip_prefix(root).unwrap_or(file);
        problems.extend(source_invariants(relative, &text));
    }
    Ok(Report {
        problems,
        packages: actual.len(),
        files: files.len(),
    })
}

/// `cargo metadata` of the workspace at `root`, its packages only.
fn metadata(root: &Path) -> anyhow::Result<Metadata> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let output = Command::new(&cargo)
        .args(["metadata", "--format-version", "1", "--no-deps"])
        .current_dir(root)
        .output()
        .with_context(|| format!("cannot run {} metadata", cargo.to_string_lossy()))?;
    anyhow::ensure!(
        output.status.success(),
        "cargo metadata failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice(&output.stdout).context("cargo metadata's output")
}

/// Each package's edges: normal and build dependencies, and the
/// dev-dependencies that are not also normal ones.
fn graph(metadata: &Metadata) -> edges::Graph {
    metadata
        .packages
        .iter()
        .map(|p| {
            let mut e = edges::Edges::default();
            for d in &p.dependencies {
                match d.kind.as_deref() {
                    Some("dev") => e.dev.insert(d.name.clone()),
                    _ => e.normal.insert(d.name.clone()),
                };
            }
            e.dev = e.dev.difference(&e.normal).cloned().collect();
            (p.name.clone(), e)
        })
        .collect()
}

/// Invariants 1 and 4 on the dependencies of every kind.
fn dependency_invariants(graph: &edges::Graph) -> Vec<String> {
    let mut problems = Vec::new();
    for (name, e) in graph {
        let all = || e.normal.iter().chain(&e.dev);
        for d in all().filter(|d| d.starts_with("rapier")) {
            if name != RAPIER_USER {
                problems.push(format!(
                    "{name} -> {d}: only {RAPIER_USER} may depend on rapier (ARCHITECTURE.md invariant 1)"
                ));
            }
        }
        let above_orchestrator = name == ORCHESTRATOR || all().any(|d| d == ORCHESTRATOR);
        if !above_orchestrator && all().any(|d| d == RAPIER_USER) {
            problems.push(format!(
                "{name} -> {RAPIER_USER}: only {ORCHESTRATOR} and the packages that depend on it may \
                 depend on the testbed (ARCHITECTURE.md invariant 1)"
            ));
        }
        if name != GLAM_USER && all().any(|d| d == "glam") {
            problems.push(format!(
                "{name} -> glam: only {GLAM_USER} may depend on glam (ARCHITECTURE.md invariant 4)"
            ));
        }
    }
    problems
}

/// Invariants 1 and 4 on one source file, `path` relative to the root.
fn source_invariants(path: &Path, text: &str) -> Vec<String> {
    let may_name_glam = path == Path::new(GLAM_FILE);
    let may_name_rapier = path.starts_with(RAPIER_DIR);
    sources::words(text)
        .into_iter()
        .filter_map(|w| {
            let rapier = w.text.strip_prefix("rapier").is_some_and(|rest| {
                rest.starts_with(|c: char| c.is_ascii_digit())
            });
            let line = format!("{}:{}", path.display(), w.line);
            if w.text == "glam" && !may_name_glam {
                Some(format!(
                    "{line}: `glam` outside palpate_geometry::convert (ARCHITECTURE.md invariant 4: \
                     convert with palpate_geometry::convert)"
                ))
            } else if rapier && !may_name_rapier {
                Some(format!(
                    "{line}: `{}` outside {RAPIER_USER} (ARCHITECTURE.md invariant 1)",
                    w.text
                ))
            } else {
                None
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The check CI runs (`cargo xtask tidy`), also in the README's test
    /// command.
    #[test]
    fn the_workspace_is_tidy() {
        let report = check(&crate::workspace::project_root()).expect("the checks run");
        assert!(report.packages > 10 && report.files > 100, "{report:?}");
        assert!(
            report.problems.is_empty(),
            "cargo xtask tidy:\n{}",
            report.problems.join("\n")
        );
    }

    fn deps(normal: &[&str]) -> edges::Edges {
        edges::Edges {
            normal: normal.iter().map(|s| (*s).to_owned()).collect(),
            dev: std::collections::BTreeSet::new(),
        }
    }

    #[test]
    fn rapier_glam_and_the_testbed_only_where_allowed() {
        let mut graph = edges::Graph::from([
            ("palpate_geometry".into(), deps(&["glam"])),
            ("palpate_testbed".into(), deps(&["rapier3d-f64"])),
            ("palpate".into(), deps(&["palpate_testbed"])),
            (
                "palpate_tests".into(),
                deps(&["palpate", "palpate_testbed"]),
            ),
        ]);
        assert!(dependency_invariants(&graph).is_empty());
        graph.insert(
            "palpate_planner".into(),
            deps(&["glam", "palpate_testbed", "rapier3d"]),
        );
        assert_eq!(
            dependency_invariants(&graph),
            [
                "palpate_planner -> rapier3d: only palpate_testbed may depend on rapier (ARCHITECTURE.md invariant 1)",
                "palpate_planner -> palpate_testbed: only palpate and the packages that depend on it may \
                 depend on the testbed (ARCHITECTURE.md invariant 1)",
                "palpate_planner -> glam: only palpate_geometry may depend on glam (ARCHITECTURE.md invariant 4)",
            ]
        );
    }

    #[test]
    fn sources_name_glam_and_rapier_only_where_allowed() {
        let code = "//! glam and rapier3d_f64 in prose\n\
                    use palpate_geometry::convert::pose_to_glam;\n\
                    use parry3d_f64::glam::DVec3;\n\
                    use rapier3d_f64::prelude::*;\n";
        let problems = source_invariants(Path::new("crates/palpate_planner/src/a.rs"), code);
        assert_eq!(problems.len(), 2, "{problems:?}");
        assert!(problems[0].starts_with("crates/palpate_planner/src/a.rs:3: `glam`"));
        assert!(problems[1].starts_with("crates/palpate_planner/src/a.rs:4: `rapier3d_f64`"));
        assert_eq!(
            source_invariants(Path::new("crates/palpate_testbed/src/a.rs"), code).len(),
            1
        );
        assert_eq!(source_invariants(Path::new(GLAM_FILE), code).len(), 1);
    }
}
