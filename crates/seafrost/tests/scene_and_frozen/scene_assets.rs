//! The project makes its own assets: the committed files must be exactly what the code
//! generates. Run with `SEAFROST_REGEN_ASSETS=1` to rewrite them after changing the generators.

use std::path::PathBuf;

fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn regen() -> bool {
    std::env::var("SEAFROST_REGEN_ASSETS").is_ok_and(|v| v == "1")
}

/// Compare (or, with SEAFROST_REGEN_ASSETS=1, rewrite) a generated file.
fn check(rel: &str, generated: &[u8]) {
    let path = repo_root().join(rel);
    if regen() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, generated).unwrap();
        eprintln!("rewrote {}", path.display());
        return;
    }
    let committed = std::fs::read(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (run with SEAFROST_REGEN_ASSETS=1)", path.display()));
    if committed != generated {
        let first = committed
            .iter()
            .zip(generated)
            .position(|(a, b)| a != b)
            .unwrap_or(committed.len().min(generated.len()));
        panic!(
            "{rel} differs from what the code generates ({} vs {} bytes, first difference at byte {first}); \
             run `SEAFROST_REGEN_ASSETS=1 cargo test -p seafrost --test scene_and_frozen -- scene_assets` if the change is intended",
            committed.len(),
            generated.len()
        );
    }
}

#[test]
fn flag_glb_is_reproducible() {
    let bytes = seafrost::scene::gltf_export::flag_glb();
    assert!(
        bytes.len() < 200 * 1024,
        "flag.glb is {} bytes",
        bytes.len()
    );
    check("assets/flag.glb", &bytes);
}

#[test]
fn island_toml_is_reproducible() {
    let text = seafrost::scene_file::island::island_toml();
    check("island.toml", text.as_bytes());
}
