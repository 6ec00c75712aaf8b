//! The files a study's output `FILE` stands for (`--out FILE` on the
//! command line, `out=` in Python): the JSON report `FILE`, the CSV and
//! the journal beside it (same stem, `.csv` and `.jsonl`). They are checked
//! before any work (never an input of the run, never a directory, in a
//! directory that exists) and the final two are written to a temporary name
//! and renamed, so that a reader never sees half a report, and a report
//! never stays behind from an earlier run to look current.

use std::path::{Path, PathBuf};

use crate::report::TrialsReport;

/// The files of a study's output.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputFiles {
    /// The JSON report (the output argument).
    pub json: PathBuf,
    /// The CSV beside it: same stem, `.csv`.
    pub csv: PathBuf,
    /// The journal beside it: same stem, `.jsonl`.
    pub journal: PathBuf,
}

/// True when `a` and `b` name the same file (by their canonical paths when
/// both exist, else by their absolute paths).
fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => std::path::absolute(a).ok() == std::path::absolute(b).ok(),
    }
}

impl OutputFiles {
    /// The output files of `json`, checked against `inputs` (the scenario
    /// file and every file it names); `argument` is how the caller names
    /// the output (`--out`, `out=`), for the message.
    ///
    /// # Errors
    /// A message naming `argument`, the file and what is wrong.
    pub fn new(json: &Path, inputs: &[PathBuf], argument: &str) -> Result<Self, String> {
        let bad = |why: String| Err(format!("{argument} {}: {why}", json.display()));
        if json.is_dir() || json.file_name().is_none() {
            return bad("is a directory; give a file name such as results/study.json".into());
        }
        let files = Self {
            json: json.to_path_buf(),
            csv: json.with_extension("csv"),
            journal: json.with_extension("jsonl"),
        };
        if files.csv == files.json || files.journal == files.json {
            return bad(
                "the JSON file must not end in .csv or .jsonl (the CSV and the journal are written beside it)"
                    .into(),
            );
        }
        let dir = json.parent().filter(|d| !d.as_os_str().is_empty());
        if let Some(dir) = dir
            && !dir.is_dir()
        {
            return bad(format!("directory {} does not exist", dir.display()));
        }
        for output in files.all() {
            if let Some(input) = inputs.iter().find(|i| same_file(output, i)) {
                return bad(format!(
                    "{} would overwrite the input {}",
                    output.display(),
                    input.display()
                ));
            }
        }
        Ok(files)
    }

    /// The three files.
    #[must_use]
    pub fn all(&self) -> [&Path; 3] {
        [&self.json, &self.csv, &self.journal]
    }

    /// Removes the JSON and CSV of an earlier run, so that they cannot be
    /// taken for this run's.
    ///
    /// # Errors
    /// A message naming the file that cannot be removed.
    pub fn remove_stale(&self) -> Result<(), String> {
        for path in [&self.json, &self.csv] {
            match std::fs::remove_file(path) {
                Ok(()) => {}
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                Err(e) => {
                    return Err(format!(
                        "{}: cannot remove the earlier report: {e}",
                        path.display()
                    ));
                }
            }
        }
        Ok(())
    }

    /// Writes the report as pretty JSON and as CSV, each to a temporary
    /// name then renamed over the final one.
    ///
    /// # Errors
    /// A message naming the file that could not be written.
    pub fn write(&self, report: &TrialsReport) -> Result<(), String> {
        let json = serde_json::to_string_pretty(report)
            .map_err(|e| format!("cannot serialise the report: {e}"))?;
        let csv = report
            .to_csv()
            .map_err(|e| format!("cannot write the CSV: {e}"))?;
        for (path, text) in [(&self.json, json + "\n"), (&self.csv, csv)] {
            write_atomically(path, &text)?;
        }
        Ok(())
    }
}

/// Writes `text` to `path` through a temporary file in the same directory
/// and a rename.
///
/// # Errors
/// A message naming `path`.
pub fn write_atomically(path: &Path, text: &str) -> Result<(), String> {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(format!(".tmp-{}", std::process::id()));
    let temporary = path.with_file_name(name);
    std::fs::write(&temporary, text)
        .and_then(|()| std::fs::rename(&temporary, path))
        .map_err(|e| {
            let _ = std::fs::remove_file(&temporary);
            format!("{}: cannot write: {e}", path.display())
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn out_must_not_be_a_csv_a_directory_an_input_or_in_a_missing_directory() {
        assert!(OutputFiles::new(Path::new("table.csv"), &[], "--out").is_err());
        assert!(OutputFiles::new(Path::new("table.jsonl"), &[], "--out").is_err());
        assert!(
            OutputFiles::new(Path::new("/nonexistent-palpate-dir/t.json"), &[], "--out").is_err()
        );
        let dot = OutputFiles::new(Path::new("."), &[], "--out").expect_err("a directory");
        assert!(dot.to_string().contains("is a directory"), "{dot}");
        let input = OutputFiles::new(Path::new("s.toml"), &[PathBuf::from("./s.toml")], "--out")
            .expect_err("overwrites an input");
        assert!(
            input.to_string().contains("would overwrite the input"),
            "{input}"
        );
        let files = OutputFiles::new(Path::new("table.json"), &[], "--out").expect("fine");
        assert_eq!(files.csv, Path::new("table.csv"));
        assert_eq!(files.journal, Path::new("table.jsonl"));
        let files = OutputFiles::new(Path::new("table"), &[], "--out").expect("fine");
        assert_eq!(files.csv, Path::new("table.csv"));
    }
}
