//! The journal of a run: one JSON line per finished trial, written and
//! flushed as each trial finishes, after a header line that says which run
//! it belongs to. It is what survives a kill, a signal or a failed final
//! write, and what `--resume` continues from.
//!
//! The journal file is locked (an advisory, whole-file lock) for the run's
//! life, so that two runs never write the same output.

use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};

use crate::report::{Shard, TrialRecord};

/// The journal's first line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JournalHeader {
    /// [`crate::report::SCHEMA_VERSION`] of the writer.
    pub schema_version: u32,
    /// Fingerprint of the effective scenario.
    pub scenario_fingerprint: String,
    /// The master seed.
    pub seed: u64,
    /// 1-based trial numbers asked for.
    pub selection: Vec<usize>,
    /// The shard, if any.
    pub shard: Option<Shard>,
}

impl JournalHeader {
    /// The header of the run `header` describes, in this writer's schema.
    #[must_use]
    pub fn of(header: &crate::trials::ReportHeader) -> Self {
        Self {
            schema_version: crate::report::SCHEMA_VERSION,
            scenario_fingerprint: header.scenario_fingerprint.clone(),
            seed: header.seed,
            selection: header.selection.clone(),
            shard: header.shard,
        }
    }
}

/// Why a journal could not be opened or written.
#[derive(Debug, thiserror::Error)]
pub enum JournalError {
    /// The file system refused.
    #[error("{path}: {action}: {source}")]
    Io {
        /// The journal.
        path: PathBuf,
        /// What was being done.
        action: &'static str,
        /// What the system said.
        source: std::io::Error,
    },
    /// Another run holds the journal.
    #[error("{0}: another palpate run is writing this output (the journal is locked)")]
    Locked(PathBuf),
    /// The journal is of another run.
    #[error(
        "{path}: the journal is of another run ({what} differs); run without --resume to start over"
    )]
    Mismatch {
        /// The journal.
        path: PathBuf,
        /// Which part of the header differs.
        what: &'static str,
    },
    /// A line (other than a torn last one) is not a record.
    #[error("{path}:{line}: not a trial record: {reason}")]
    Corrupt {
        /// The journal.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// The parse error.
        reason: String,
    },
}

/// An open, locked journal.
#[derive(Debug)]
pub struct Journal {
    path: PathBuf,
    file: Mutex<File>,
}

fn io<'a>(path: &'a Path, action: &'static str) -> impl Fn(std::io::Error) -> JournalError + 'a {
    move |source| JournalError::Io {
        path: path.to_path_buf(),
        action,
        source,
    }
}

fn lock(path: &Path, file: &File) -> Result<(), JournalError> {
    file.try_lock().map_err(|e| match e {
        std::fs::TryLockError::WouldBlock => JournalError::Locked(path.to_path_buf()),
        std::fs::TryLockError::Error(source) => JournalError::Io {
            path: path.to_path_buf(),
            action: "cannot lock",
            source,
        },
    })
}

impl Journal {
    /// Starts a new journal at `path` (replacing an old one), holding
    /// `header`.
    ///
    /// # Errors
    /// [`JournalError`] when the file cannot be created, locked or written.
    pub fn create(path: &Path, header: &JournalHeader) -> Result<Self, JournalError> {
        // Open without truncating, lock, then truncate: truncating first
        // would wipe the journal of a run that holds the lock.
        let file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)
            .map_err(io(path, "cannot create"))?;
        lock(path, &file)?;
        file.set_len(0).map_err(io(path, "cannot truncate"))?;
        let journal = Self {
            path: path.to_path_buf(),
            file: Mutex::new(file),
        };
        journal.write_line(&serde_json::to_string(header).map_err(|e| {
            JournalError::Corrupt {
                path: path.to_path_buf(),
                line: 1,
                reason: e.to_string(),
            }
        })?)?;
        Ok(journal)
    }

    /// Reopens the journal at `path` to continue the run of `header`:
    /// returns it (positioned for appending) and the records already in it.
    /// A torn last line (a kill mid-write) is cut off.
    ///
    /// # Errors
    /// [`JournalError`] when it cannot be read or locked, is of another run
    /// or holds a corrupt line.
    pub fn resume(
        path: &Path,
        header: &JournalHeader,
    ) -> Result<(Self, Vec<TrialRecord>), JournalError> {
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .open(path)
            .map_err(io(path, "cannot open for --resume"))?;
        lock(path, &file)?;
        let mut lines = Vec::new();
        let mut offsets = Vec::new();
        let mut offset = 0u64;
        let mut reader = BufReader::new(&file);
        loop {
            let mut line = String::new();
            let n = reader
                .read_line(&mut line)
                .map_err(io(path, "cannot read"))?;
            if n == 0 {
                break;
            }
            offsets.push(offset);
            offset += n as u64;
            lines.push(line);
        }
        let mut keep = offset;
        if lines.last().is_some_and(|l| !l.ends_with('\n')) {
            lines.pop();
            keep = offsets.pop().unwrap_or(0);
        }
        let corrupt = |line: usize, reason: String| JournalError::Corrupt {
            path: path.to_path_buf(),
            line,
            reason,
        };
        let first = lines
            .first()
            .ok_or_else(|| corrupt(1, "empty journal".into()))?;
        let found: JournalHeader =
            serde_json::from_str(first).map_err(|e| corrupt(1, e.to_string()))?;
        let mismatch = |what| JournalError::Mismatch {
            path: path.to_path_buf(),
            what,
        };
        if found.schema_version != header.schema_version {
            return Err(mismatch("schema version"));
        }
        if found.scenario_fingerprint != header.scenario_fingerprint {
            return Err(mismatch("scenario"));
        }
        if found.seed != header.seed {
            return Err(mismatch("seed"));
        }
        if found.selection != header.selection || found.shard != header.shard {
            return Err(mismatch("trial selection or shard"));
        }
        let records = lines[1..]
            .iter()
            .enumerate()
            .map(|(i, l)| serde_json::from_str(l).map_err(|e| corrupt(i + 2, e.to_string())))
            .collect::<Result<Vec<TrialRecord>, _>>()?;
        file.set_len(keep)
            .map_err(io(path, "cannot cut a torn line"))?;
        file.seek(SeekFrom::End(0))
            .map_err(io(path, "cannot seek"))?;
        Ok((
            Self {
                path: path.to_path_buf(),
                file: Mutex::new(file),
            },
            records,
        ))
    }

    /// Appends a finished trial's record and flushes it to the system.
    ///
    /// # Errors
    /// [`JournalError::Io`] when the line cannot be written.
    pub fn append(&self, record: &TrialRecord) -> Result<(), JournalError> {
        let line = serde_json::to_string(record).map_err(|e| JournalError::Corrupt {
            path: self.path.clone(),
            line: 0,
            reason: e.to_string(),
        })?;
        self.write_line(&line)
    }

    fn write_line(&self, line: &str) -> Result<(), JournalError> {
        let mut file = self
            .file
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        // One write of the whole line, so that a kill leaves at most one
        // torn line at the end (cut off by `resume`).
        let mut bytes = Vec::with_capacity(line.len() + 1);
        bytes.extend_from_slice(line.as_bytes());
        bytes.push(b'\n');
        file.write_all(&bytes)
            .map_err(io(&self.path, "cannot write"))?;
        file.flush().map_err(io(&self.path, "cannot flush"))
    }

    /// The journal's path.
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::{Failure, PoseError, SCHEMA_VERSION, Setup, TrialStep};

    fn header(seed: u64) -> JournalHeader {
        JournalHeader {
            schema_version: SCHEMA_VERSION,
            scenario_fingerprint: "0123".into(),
            seed,
            selection: vec![1, 2, 3],
            shard: None,
        }
    }

    fn record(index: usize) -> TrialRecord {
        TrialRecord {
            index,
            seed: index as u64,
            injected_error: PoseError {
                linear_m: 0.05,
                angular: 0.01,
            },
            setup: Setup::Failed(Failure {
                step: TrialStep::Fit,
                detail: "test".into(),
            }),
            setup_secs: 0.0,
            strategies: Vec::new(),
        }
    }

    fn dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("palpate-journal-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).expect("temp dir");
        d
    }

    #[test]
    fn records_come_back_and_a_torn_line_is_cut() {
        let path = dir("torn").join("j.jsonl");
        {
            let j = Journal::create(&path, &header(1)).expect("create");
            j.append(&record(1)).expect("append");
            j.append(&record(3)).expect("append");
        }
        let mut f = OpenOptions::new().append(true).open(&path).expect("open");
        f.write_all(b"{\"index\": 2, \"se").expect("torn write");
        drop(f);
        let (j, records) = Journal::resume(&path, &header(1)).expect("resume");
        assert_eq!(records, vec![record(1), record(3)]);
        j.append(&record(2)).expect("append after resume");
        drop(j);
        let (_, records) = Journal::resume(&path, &header(1)).expect("resume again");
        assert_eq!(records, vec![record(1), record(3), record(2)]);
    }

    #[test]
    fn another_runs_journal_is_refused() {
        let path = dir("mismatch").join("j.jsonl");
        drop(Journal::create(&path, &header(1)).expect("create"));
        let err = Journal::resume(&path, &header(2)).expect_err("other seed");
        assert!(err.to_string().contains("seed differs"), "{err}");
    }

    #[test]
    fn a_locked_journal_is_refused() {
        let path = dir("locked").join("j.jsonl");
        let _held = Journal::create(&path, &header(1)).expect("create");
        let err = Journal::create(&path, &header(1)).expect_err("locked");
        assert!(matches!(err, JournalError::Locked(_)), "{err}");
    }
}
