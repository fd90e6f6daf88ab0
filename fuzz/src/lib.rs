//! The fuzz targets' bodies, one function a target (`fuzz_targets/NAME.rs` calls `NAME`), and
//! what they share. The library's test `fuzz_corpus` (crates/seafrost/tests/scene_and_frozen)
//! includes this file and replays every committed corpus file through the same functions, so
//! the seeds and the crash reproducers are checked by `cargo test` on the stable toolchain.
//!
//! A function returns normally on input the library refuses or accepts; it panics (a crash
//! for libFuzzer) when the library panics, or when what it accepted breaks its own promise
//! (a scene that does not validate, a `.cube` written that does not parse).
//!
//! A fuzz input must not make the target read the machine's files: the scene file and glTF
//! targets resolve paths through a confined [`AssetDir`] (the library refuses absolute paths
//! and `..`), and the look target, whose files are not confined in the library (a look is
//! given by the user), skips inputs that name an absolute path or climb with `..`.

use seafrost::limits::{AssetDir, PathPolicy};
use seafrost::post::grade::{Cube, Look, LookSchedule, input};
use seafrost::render::Tonemapper;
use seafrost::scene::gltf_import::import_gltf_slice;
use seafrost::scene::{Scene, Transform};
use seafrost::scene_file::parse_scene_with;
use std::path::{Component, Path, PathBuf};
use std::sync::OnceLock;

/// A target's body.
pub type Target = fn(&[u8]);

/// The targets, by name.
pub const TARGETS: [(&str, Target); 5] = [
    ("scene_file", scene_file),
    ("look", look),
    ("cube", cube),
    ("gltf", gltf),
    ("grade_image", grade_image),
];

/// The scene-file loader, from text: parse, build (procedural geometry, textures, looks, glTF
/// files) and validate. Paths resolve in an empty, confined folder.
pub fn scene_file(data: &[u8]) {
    // As `load_scene_with` reads a file: UTF-8 or an error at the bad byte.
    let Ok(text) = seafrost::limits::utf8(data.to_vec()) else {
        return;
    };
    if let Ok(loaded) = parse_scene_with(&text, "fuzz.toml", &empty_assets()) {
        // A scene the loader accepts is one the renderer can take.
        if let Err(e) = loaded.scene.validate() {
            panic!("the loader accepted a scene that does not validate: {e}");
        }
    }
}

/// Look files and look schedules, from text: parse (with the `[lut]` and keyframe files they
/// name, from a folder holding one `.cube` and one look), then write the look back as TOML
/// and read it again, and sample the schedule around the clock.
pub fn look(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if !paths_stay_inside(text) {
        return;
    }
    let dir = look_dir();
    if let Ok(look) = Look::from_toml_str(text, dir) {
        let again = look.to_toml();
        let _ = Look::from_toml_str(&again, dir);
        let _ = Look::lerp(&look, &Look::default(), 0.5);
    }
    if let Ok(schedule) = LookSchedule::from_toml_str(text, dir) {
        for hour in [-1.0, 0.0, 5.5, 12.0, 23.99, 24.0, 1e30, f32::NAN] {
            let look = schedule.sample(hour);
            if let Err(e) = look.validate() {
                panic!("the schedule at hour {hour} gives a look that does not validate: {e}");
            }
        }
    }
}

/// `.cube` LUTs, from text: parse, validate, apply to a few colours, write back and parse the
/// result again.
pub fn cube(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(cube) = Cube::parse(text) else {
        return;
    };
    // What the parser accepts, `validate` (the check for cubes built in code) accepts.
    if let Err(e) = cube.validate() {
        panic!("a parsed .cube does not validate: {e}");
    }
    for c in [
        [0.0, 0.0, 0.0],
        [0.5, 0.25, 1.0],
        [-1.0, 2.0, f32::NAN],
        [1e30; 3],
    ] {
        let _ = cube.apply(c);
    }
    if let Ok(s) = cube.to_cube_string()
        && let Err(e) = Cube::parse(&s)
    {
        panic!("a written .cube does not parse: {e}");
    }
}

/// glTF 2.0 import from bytes (`.glb`, or `.gltf` JSON with data: URIs; other URIs resolve in
/// an empty, confined folder), with the geometry budgets, then the scene's validation.
pub fn gltf(data: &[u8]) {
    let assets = empty_assets();
    let mut scene = Scene::default();
    let imported = import_gltf_slice(
        data,
        "fuzz.glb",
        "fuzz",
        Some(&assets),
        &mut scene,
        Transform::default(),
    );
    if imported.is_ok()
        && let Err(e) = scene.validate()
    {
        panic!("the importer made a scene that does not validate: {e}");
    }
}

/// The image decoding of `seafrost grade` (PNG, JPEG, OpenEXR), from bytes, with its size
/// checks: [`input::decode`].
pub fn grade_image(data: &[u8]) {
    if let Ok(img) = input::decode(data, Tonemapper::AcesFitted, 0.0) {
        let n = img.width as usize * img.height as usize;
        let len = match &img.pixels {
            input::Pixels::Rgba8(b) => b.len() / 4,
            input::Pixels::Float(p) => p.len(),
        };
        assert_eq!(
            len, n,
            "{}x{} image with {len} pixels",
            img.width, img.height
        );
    }
}

/// A folder of this process under the system's temporary folder, made once.
fn folder(name: &str, files: &[(&str, &str)]) -> PathBuf {
    let dir = std::env::temp_dir()
        .join(format!("seafrost-fuzz-{}", std::process::id()))
        .join(name);
    std::fs::create_dir_all(&dir).expect("cannot make the fuzz folder");
    for (file, text) in files {
        std::fs::write(dir.join(file), text).expect("cannot write a fuzz file");
    }
    dir
}

/// An empty folder, for inputs whose paths should find nothing.
pub fn empty_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| folder("empty", &[]))
}

/// An [`AssetDir`] confined to [`empty_dir`].
pub fn empty_assets() -> AssetDir {
    AssetDir::new(empty_dir(), PathPolicy::Confined)
}

/// A small valid `.cube` LUT (2³ with a shaper).
pub const CUBE: &str = "TITLE \"fuzz\"\nLUT_1D_SIZE 2\nLUT_3D_SIZE 2\n\
0 0 0\n1 1 1\n\
0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n";

/// A look that names [`CUBE`].
pub const LOOK: &str = "[adjust]\nsaturation = 1.1\n[lut]\nfile = \"a.cube\"\nmix = 0.5\n";

/// A folder holding `a.cube` ([`CUBE`]) and `a.toml` ([`LOOK`]), for the look target's
/// `[lut]` and `[[keyframe]] file`s.
pub fn look_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| folder("look", &[("a.cube", CUBE), ("a.toml", LOOK)]))
}

/// Whether every string in a TOML document is a path that stays inside the folder it is
/// resolved in (relative, no `..`). Text that is not TOML passes: the parsers refuse it
/// before they look at any path.
pub fn paths_stay_inside(text: &str) -> bool {
    fn ok(v: &toml::Value) -> bool {
        match v {
            toml::Value::String(s) => Path::new(s)
                .components()
                .all(|c| matches!(c, Component::Normal(_) | Component::CurDir)),
            toml::Value::Array(a) => a.iter().all(ok),
            toml::Value::Table(t) => t.values().all(ok),
            _ => true,
        }
    }
    match toml::from_str::<toml::Table>(text) {
        Ok(t) => t.values().all(ok),
        Err(_) => true,
    }
}
