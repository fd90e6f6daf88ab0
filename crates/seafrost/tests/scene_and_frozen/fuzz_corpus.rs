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

/// A primitive whose POSITION names an accessor that does not exist (the file's
/// `accessors` key was mutated to `.accessors`): the `gltf` crate's validation indexed the
/// accessors with it, a panic in every build.
#[test]
fn position_naming_a_missing_accessor_is_an_error() {
    let bytes = reproducer("gltf", "crash-position-accessor-missing.gltf");
    assert_eq!(
        gltf_error(&bytes),
        "not a valid glTF file: meshes[0].primitives[0].attributes.POSITION: accessor 0 does \
         not exist (the file has 0)"
    );
}

/// An animation channel whose target path is not a property (`flag.glb` with "translation"
/// mutated to "titraoon"): the `gltf` crate does not validate channel targets, and unwrapped
/// it, a panic in every build.
#[test]
fn animation_channel_with_a_bad_path_is_an_error() {
    let bytes = reproducer("gltf", "crash-animation-target-path.glb");
    assert_eq!(
        gltf_error(&bytes),
        "not a valid glTF file: animations[0].channels[1].target.path: not one of \
         translation, rotation, scale, weights"
    );
}

/// The other holes in the `gltf` crate's validation that its readers unwrap (found reading
/// its code after the two above): a channel's target node, and an image's source.
#[test]
fn unvalidated_gltf_fields_are_errors() {
    let seed: serde_json::Value =
        serde_json::from_slice(&reproducer("gltf", "triangle.gltf")).unwrap();
    let with = |edit: &dyn Fn(&mut serde_json::Value)| {
        let mut doc = seed.clone();
        edit(&mut doc);
        gltf_error(&serde_json::to_vec(&doc).unwrap())
    };
    assert_eq!(
        with(&|d| {
            d["animations"] = serde_json::json!([{
                "channels": [{"sampler": 0, "target": {"node": 9, "path": "rotation"}}],
                "samplers": [{"input": 0, "output": 0}],
            }])
        }),
        "not a valid glTF file: animations[0].channels[0].target.node: node 9 does not exist \
         (the file has 2)"
    );
    assert_eq!(
        with(&|d| d["images"][0] = serde_json::json!({"bufferView": 0})),
        "not a valid glTF file: images[0]: a bufferView needs a mimeType"
    );
    assert_eq!(
        with(&|d| d["images"][0] = serde_json::json!({"name": "none"})),
        "not a valid glTF file: images[0]: neither a uri nor a bufferView"
    );
}
