//! Replays every committed corpus file (`fuzz/corpus/<target>/`) and every
//! recorded crash (`fuzz/regressions/<target>/`) through its fuzz target on
//! the stable toolchain: the CI smoke run of the fuzzers. A target that
//! panics fails the test; the panic message names the file.

use palpate_fuzz::{TARGETS, repo_root};

fn replay(folder: &str) -> usize {
    let mut count = 0;
    for (name, body) in TARGETS {
        let dir = repo_root().join(folder).join(name);
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        let mut files: Vec<_> = entries.map(|e| e.expect("corpus entry").path()).collect();
        files.sort();
        for file in files {
            let data = std::fs::read(&file).expect("corpus file");
            let outcome = std::panic::catch_unwind(|| body(&data));
            assert!(outcome.is_ok(), "{name} panics on {}", file.display());
            count += 1;
        }
    }
    count
}

#[test]
fn every_corpus_file_loads_or_is_an_error() {
    let count = replay("fuzz/corpus");
    assert!(count >= TARGETS.len(), "only {count} corpus files found");
}

#[test]
fn every_recorded_crash_is_now_an_error() {
    replay("fuzz/regressions");
}
