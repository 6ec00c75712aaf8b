//! The crate dependency edges: those ARCHITECTURE.md's "Dependencies" table
//! allows, those `cargo metadata` reports, and the differences between
//! them, each named as an edge.
//!
//! The table has a row per workspace package: its name, the crates it
//! depends on (normal and build dependencies), and the crates it depends
//! on in its tests and benches only (dev-dependencies that are not also
//! normal ones). A cell lists crate names in backticks, separated by
//! commas; an empty cell lists none. The crates compared are the
//! workspace's own and the external crates the table names anywhere (the
//! notable ones: nalgebra, parry, rapier, ...): naming an external crate in
//! one row is what makes every row's use of it checked.

use std::collections::{BTreeMap, BTreeSet};

/// The heading of the section whose first table lists the edges.
pub const SECTION: &str = "## Dependencies";

/// What a crate depends on, as two sets of crate names.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Edges {
    /// Normal (and build) dependencies.
    pub normal: BTreeSet<String>,
    /// Dev-dependencies that are not normal ones.
    pub dev: BTreeSet<String>,
}

/// Each package's edges, by package name.
pub type Graph = BTreeMap<String, Edges>;

/// The table of the [`SECTION`] of `doc` (ARCHITECTURE.md's text).
///
/// # Errors
/// When the section or its table is missing, a row has other than three
/// cells, or a package has two rows.
pub fn parse_table(doc: &str) -> Result<Graph, String> {
    let section = doc
        .split_once(&format!("\n{SECTION}\n"))
        .map(|(_, rest)| rest.split("\n## ").next().unwrap_or(rest))
        .ok_or_else(|| format!("no `{SECTION}` section"))?;
    let rows: Vec<&str> = section
        .lines()
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .collect();
    // The header row and the `|---|` row.
    let Some(rows) = rows.get(2..) else {
        return Err(format!("no table in `{SECTION}`"));
    };
    let mut graph = Graph::new();
    for row in rows {
        let cells: Vec<&str> = row.trim().trim_matches('|').split('|').collect();
        let [name, normal, dev] = cells[..] else {
            return Err(format!("`{row}`: expected 3 cells, found {}", cells.len()));
        };
        let name = crate_names(name);
        let [name] = &name[..] else {
            return Err(format!("`{row}`: the first cell names one crate"));
        };
        let edges = Edges {
            normal: crate_names(normal).into_iter().collect(),
            dev: crate_names(dev).into_iter().collect(),
        };
        if graph.insert(name.clone(), edges).is_some() {
            return Err(format!("{name} has two rows"));
        }
    }
    Ok(graph)
}

/// The crate names of a cell: `` `a`, `b` `` gives `a` and `b`.
fn crate_names(cell: &str) -> Vec<String> {
    cell.split(',')
        .map(|n| n.trim().trim_matches('`').trim())
        .filter(|n| !n.is_empty())
        .map(str::to_owned)
        .collect()
}

/// Every difference between the edges `cargo metadata` reports (`actual`,
/// with every dependency of each package) and those the table lists
/// (`documented`), one message per edge or missing row.
#[must_use]
pub fn differences(actual: &Graph, documented: &Graph) -> Vec<String> {
    let mut problems = Vec::new();
    for name in documented.keys().filter(|n| !actual.contains_key(*n)) {
        problems.push(format!(
            "ARCHITECTURE.md has a row for {name}, which is not a workspace package"
        ));
    }
    // The crates compared: the workspace's and the external ones the table names.
    let checked: BTreeSet<&String> = actual
        .keys()
        .chain(
            documented
                .values()
                .flat_map(|e| e.normal.iter().chain(&e.dev)),
        )
        .collect();
    for (name, real) in actual {
        let Some(doc) = documented.get(name) else {
            problems.push(format!(
                "{name} has no row in ARCHITECTURE.md's dependency table"
            ));
            continue;
        };
        let real = Edges {
            normal: real
                .normal
                .iter()
                .filter(|d| checked.contains(d))
                .cloned()
                .collect(),
            dev: real
                .dev
                .iter()
                .filter(|d| checked.contains(d))
                .cloned()
                .collect(),
        };
        for (kind, real, doc) in [
            ("", &real.normal, &doc.normal),
            (" (dev)", &real.dev, &doc.dev),
        ] {
            for d in real.difference(doc) {
                problems.push(format!(
                    "{name} -> {d}{kind}: in {name}'s Cargo.toml, not in ARCHITECTURE.md's dependency table"
                ));
            }
            for d in doc.difference(real) {
                problems.push(format!(
                    "{name} -> {d}{kind}: in ARCHITECTURE.md's dependency table, not in {name}'s Cargo.toml"
                ));
            }
        }
    }
    problems
}

#[cfg(test)]
mod tests {
    use super::*;

    fn edges(normal: &[&str], dev: &[&str]) -> Edges {
        Edges {
            normal: normal.iter().map(|s| (*s).to_owned()).collect(),
            dev: dev.iter().map(|s| (*s).to_owned()).collect(),
        }
    }

    const DOC: &str = "# A\n\n## Dependencies\n\nprose\n\n\
        | crate | depends on | in tests only |\n\
        |---|---|---|\n\
        | `low` | `nalgebra` | |\n\
        | `high` | `low`, `nalgebra` | `rapier3d-f64` |\n\
        \n## Next\n\n| `not` | `this` | |\n";

    #[test]
    fn the_table_is_read() {
        let graph = parse_table(DOC).expect("a table");
        assert_eq!(
            graph,
            Graph::from([
                ("low".into(), edges(&["nalgebra"], &[])),
                (
                    "high".into(),
                    edges(&["low", "nalgebra"], &["rapier3d-f64"])
                ),
            ])
        );
    }

    #[test]
    fn malformed_tables_are_refused() {
        assert!(
            parse_table("# A\n")
                .expect_err("no section")
                .contains("no `")
        );
        let two = DOC.replace("| `high`", "| `low`");
        assert_eq!(parse_table(&two).expect_err("twice"), "low has two rows");
        let short = DOC.replace("`nalgebra` | |", "`nalgebra` |");
        assert!(
            parse_table(&short)
                .expect_err("2 cells")
                .contains("3 cells")
        );
    }

    #[test]
    fn each_difference_names_its_edge() {
        let documented = parse_table(DOC).expect("a table");
        // Unlisted externals (serde) are not compared.
        let mut actual = Graph::from([
            ("low".into(), edges(&["nalgebra", "serde"], &["proptest"])),
            (
                "high".into(),
                edges(&["low", "nalgebra"], &["rapier3d-f64"]),
            ),
        ]);
        assert_eq!(differences(&actual, &documented), Vec::<String>::new());

        let high = actual.get_mut("high").expect("a row");
        high.normal.remove("nalgebra");
        high.normal.insert("rapier3d-f64".into());
        high.dev.clear();
        actual.insert("new".into(), Edges::default());
        assert_eq!(
            differences(&actual, &documented),
            [
                "high -> rapier3d-f64: in high's Cargo.toml, not in ARCHITECTURE.md's dependency table",
                "high -> nalgebra: in ARCHITECTURE.md's dependency table, not in high's Cargo.toml",
                "high -> rapier3d-f64 (dev): in ARCHITECTURE.md's dependency table, not in high's Cargo.toml",
                "new has no row in ARCHITECTURE.md's dependency table",
            ]
        );
        actual.remove("low");
        assert!(differences(&actual, &documented).contains(
            &"ARCHITECTURE.md has a row for low, which is not a workspace package".into()
        ));
    }
}
