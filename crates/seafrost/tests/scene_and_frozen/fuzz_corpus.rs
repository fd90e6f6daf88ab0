//! The fuzz corpora (`fuzz/corpus/TARGET/`: the seeds and every crash reproducer) replayed
//! through the fuzz targets' own bodies (`fuzz/src/lib.rs`, included here), so that what
//! fuzzing found stays fixed under `cargo test` on the stable toolchain; and the crashes
//! found, each with the error it now gives (docs/RELIABILITY.md, Fuzzing).

#[path = "../../../../fuzz/src/lib.rs"]
#[allow(dead_code)]
mod targets;

use std::path::{Path, PathBuf};

fn corpus(target: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../fuzz/corpus/{target}"))
}

#[test]
fn every_corpus_file_replays_without_a_crash() {
    for (target, run) in targets::TARGETS {
        let dir = corpus(target);
        let mut files: Vec<_> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|e| e.unwrap().path())
            .collect();
        files.sort();
        assert!(!files.is_empty(), "{target}: empty corpus");
        for f in files {
            let data = std::fs::read(&f).unwrap();
            let r = std::panic::catch_unwind(|| run(&data));
            assert!(r.is_ok(), "{target}: {} crashed", f.display());
        }
    }
}
