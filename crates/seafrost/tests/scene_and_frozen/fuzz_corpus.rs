//! The fuzz corpora (`fuzz/corpus/TARGET/`: the seeds and every crash reproducer) replayed
//! through the fuzz targets' own bodies (`fuzz/src/lib.rs`, included here), so that what
//! fuzzing found stays fixed under `cargo test` on the stable toolchain; and the crashes
//! found, each with the error it now gives (docs/RELIABILITY.md, Fuzzing).

#[path = "../../../../fuzz/src/lib.rs"]
#[allow(dead_code)]
mod targets;

use seafrost::scene::gltf_import::import_gltf_slice;
use seafrost::scene::{Scene, SceneError, Transform};
use std::path::{Path, PathBuf};

fn corpus(target: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../fuzz/corpus/{target}"))
}

fn reproducer(target: &str, name: &str) -> Vec<u8> {
    let p = corpus(target).join(name);
    std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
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

fn gltf_error(bytes: &[u8]) -> String {
    let mut scene = Scene::default();
    match import_gltf_slice(bytes, "x.glb", "x", None, &mut scene, Transform::default()) {
        Err(SceneError::Gltf { message, .. }) => message,
        other => panic!("expected a glTF error, got {other:?}"),
    }
}

/// A GLB header that declares a length under its own 12 bytes: an overflow in the `gltf`
/// crate (a panic where overflow is checked).
#[test]
fn glb_header_shorter_than_itself_is_an_error() {
    let bytes = reproducer("gltf", "crash-glb-length-under-12");
    assert_eq!(
        gltf_error(&bytes),
        "not a valid glTF file: the GLB header declares a length of 0 bytes, less than the 12 \
         bytes of the header itself"
    );
}
