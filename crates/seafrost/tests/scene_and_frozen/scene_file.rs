//! The TOML scene format: island.toml is the built-in island, bad files give located
//! errors, and no input panics.

use seafrost::limits::{AssetDir, PathPolicy};
use seafrost::scene::{Blend, Scene, SceneError};
use seafrost::scene_file::island::{island, island_desc};
use seafrost::scene_file::{
    Loaded, load_scene, parse_scene, parse_scene_file, parse_scene_with, to_toml,
};
use std::path::{Path, PathBuf};

pub(crate) fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A folder of its own for each test that writes files.
pub(crate) fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("seafrost-scene-file-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A small valid scene every error case starts from (tiny terrain so it builds fast).
pub(crate) const BASE: &str = r#"version = 1
name = "test"

[sun]
time_of_day = 15.5

[camera]
fov_y_deg = 50.0
duration = 10.0
keys = [
  { position = [0.0, 10.0, 30.0], target = [0.0, 0.0, 0.0] },
  { position = [30.0, 12.0, 0.0], target = [0.0, 0.0, 0.0] },
]

[render]
tonemapper = "hable"

[render.shadows]
cascades = 3

[[textures]]
name = "wood"
procedural = "wood"
size = 16

[[terrain]]
name = "land"
resolution = 8
texture_size = 16
radius = 20.0
size = 60.0

[[meshes]]
name = "post"
cylinder = { radius = 0.2, height = 2.0 }

[[meshes]]
name = "lamp"
parts = [
  { box = { size = [0.2, 0.2, 0.2] } },
  { sphere = { radius = 0.2 }, translation = [0.0, 0.3, 0.0] },
]

[[materials]]
name = "ground"
base_color_texture = "land.color"
normal_texture = "land.normal"
roughness = 0.9

[[materials]]
name = "paint"
model = "blinn_phong"
base_color = [0.1, 0.3, 0.1]

[[objects]]
name = "terrain"
mesh = "land"
material = "ground"

[[objects]]
name = "post"
mesh = "post"
material = 1
translation = [1.0, 0.0, 2.0]
rotation_deg = [0.0, 45.0, 0.0]
scale = [1.0, 2.0, 1.0]
animation = { kind = "swing", axis = [0.0, 0.0, 1.0], amplitude_deg = 5.0, period = 3.0 }

[[objects]]
name = "lamp"
mesh = "lamp"
material = "paint"
parent = "post"
translation = [0.0, 2.0, 0.0]
cast_shadows = false

[[lights]]
name = "bulb"
position = [0.0, 2.5, 0.0]
intensity = 20.0
radius = 8.0
cast_shadows = true
parent = "post"
"#;

/// The scene of a scene file.
pub(crate) fn parse(text: &str, dir: &Path) -> Result<Scene, SceneError> {
    parse_loaded(text, dir).map(|l| l.scene)
}

/// The scene of a scene file, and its render settings.
pub(crate) fn parse_loaded(text: &str, dir: &Path) -> Result<Loaded, SceneError> {
    parse_scene(text, "test.toml", dir)
}

/// [`parse_loaded`] for a file that names the project's files by absolute path, which
/// only [`PathPolicy::Anywhere`] allows (the CLI's `--allow-any-path`).
pub(crate) fn parse_anywhere(text: &str, dir: &Path) -> Result<Loaded, SceneError> {
    parse_scene_with(text, "test.toml", &AssetDir::new(dir, PathPolicy::Anywhere))
}

/// Replace the first occurrence of `from` (which must exist) in BASE.
pub(crate) fn base_with(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "BASE has no {from:?}");
    BASE.replacen(from, to, 1)
}

pub(crate) fn line_of(text: &str, needle: &str) -> usize {
    let off = text.find(needle).unwrap_or_else(|| panic!("no {needle:?}"));
    text[..off].matches('\n').count() + 1
}

/// Parse `text`, expect a located error on the line holding `needle`, whose message contains
/// every string in `words`.
pub(crate) fn expect_error(text: &str, dir: &Path, needle: &str, words: &[&str]) {
    let err = parse(text, dir).expect_err("the scene should not load");
    let SceneError::Parse {
        path,
        line,
        column,
        message,
    } = &err
    else {
        panic!("not a Parse error: {err:?}")
    };
    assert_eq!(path, "test.toml");
    let want = line_of(text, needle);
    assert_eq!(
        *line, want,
        "error on line {line}, expected {want} ({needle:?}): {message}"
    );
    assert!(*column >= 1);
    for w in words {
        assert!(message.contains(w), "message {message:?} lacks {w:?}");
    }
    let shown = err.to_string();
    assert!(shown.starts_with(&format!("test.toml:{want}:")), "{shown}");
}

#[test]
fn base_scene_builds() {
    let Loaded { scene: s, settings } = parse_loaded(BASE, Path::new(".")).unwrap();
    assert_eq!(s.objects.len(), 3);
    assert_eq!(s.objects[2].parent, Some(1));
    assert!(!s.objects[2].cast_shadows);
    assert_eq!(s.point_lights[0].parent, Some(1));
    assert_eq!(settings.shadows.cascades, 3);
    assert_eq!(settings.tonemapper, seafrost::render::Tonemapper::Hable);
    assert_eq!(
        s.materials[1].model,
        seafrost::scene::ShadingModel::BlinnPhong
    );
    assert_eq!(s.camera.path.keys.len(), 2);
    assert!((s.objects[1].transform.scale.y - 2.0).abs() < 1e-6);
}

#[test]
fn frost_and_floating() {
    let text = base_with(
        "cast_shadows = false",
        "cast_shadows = false\nfrost = { amount = 0.5, snow_space = \"object\", schedule = { mode = \"loop\", duration = 2.0 } }\nfloating = { half_extents = [1.0, 0.5], draft = -0.2 }",
    )
    .replace("roughness = 0.9", "roughness = 0.9\nfrozen = 0.25");
    let s = parse(&text, Path::new(".")).unwrap();
    let lamp = &s.objects[2];
    assert_eq!(lamp.frost.amount, 0.5);
    assert_eq!(lamp.frost.snow_space, seafrost::frozen::SnowSpace::Object);
    let sched = lamp.frost.schedule.unwrap();
    assert_eq!(
        (sched.mode, sched.duration),
        (seafrost::frozen::FreezeMode::Loop, 2.0)
    );
    let f = lamp.floating.unwrap();
    assert_eq!((f.half_extents, f.draft, f.tilt), ([1.0, 0.5], -0.2, 1.0));
    assert_eq!(s.materials[0].frozen, 0.25);
    let d = Path::new(".");
    expect_error(
        &text.replace("amount = 0.5", "amount = 2.0"),
        d,
        "frost = {",
        &["amount"],
    );
    expect_error(
        &text.replace("frozen = 0.25", "frozen = -1.0"),
        d,
        "frozen = -1.0",
        &["frozen"],
    );
    expect_error(
        &text.replace("half_extents = [1.0, 0.5]", "half_extents = [0.0, 0.5]"),
        d,
        "floating = {",
        &["half_extents"],
    );
    // The schedule's ranges, from `FreezeSchedule`'s schema, at the object's line.
    expect_error(
        &text.replace("duration = 2.0 }", "duration = 0.0 }"),
        d,
        "frost = {",
        &["frost.schedule.duration", "[0.01, 100000]"],
    );
    expect_error(
        &text.replace("mode = \"loop\"", "mode = \"melt\""),
        d,
        "frost = {",
        &["melt"],
    );
}

#[test]
fn syntax_errors_are_located() {
    let d = Path::new(".");
    expect_error(
        &base_with("name = \"test\"", "name = \"test"),
        d,
        "name = \"test",
        &[],
    );
    expect_error(
        &base_with("[[meshes]]\nname = \"post\"", "[[meshes]\nname = \"post\""),
        d,
        "[[meshes]\nname = \"post\"",
        &[],
    );
}

#[test]
fn unknown_keys_are_located() {
    let d = Path::new(".");
    expect_error(
        &base_with("cast_shadows = false", "cast_shadow = false"),
        d,
        "cast_shadow = false",
        &["unknown field", "cast_shadow"],
    );
    expect_error(
        &base_with("[sun]\n", "[sun]\nhour = 3\n"),
        d,
        "hour = 3",
        &["unknown field", "hour"],
    );
    expect_error(
        &base_with("[render]\n", "[render]\nglow = 1.0\n"),
        d,
        "glow = 1.0",
        &["unknown field"],
    );
    expect_error(
        &format!("{BASE}\n[wather]\nlevel = 1\n"),
        d,
        "[wather]",
        &["unknown field", "wather"],
    );
}

#[test]
fn wrong_types_are_located() {
    let d = Path::new(".");
    expect_error(
        &base_with("time_of_day = 15.5", "time_of_day = \"noon\""),
        d,
        "time_of_day",
        &["invalid type"],
    );
    expect_error(
        &base_with("translation = [1.0, 0.0, 2.0]", "translation = [1.0, 0.0]"),
        d,
        "translation = [1.0, 0.0]",
        &[],
    );
    expect_error(
        &base_with("model = \"blinn_phong\"", "model = \"phong\""),
        d,
        "model = \"phong\"",
        &["unknown variant", "blinn_phong"],
    );
    expect_error(
        &base_with("kind = \"swing\"", "kind = \"wobble\""),
        d,
        "kind = \"wobble\"",
        &["wobble"],
    );
}

#[test]
fn out_of_range_values_are_located() {
    let d = Path::new(".");
    expect_error(
        &base_with("roughness = 0.9", "roughness = 1.5"),
        d,
        "roughness = 1.5",
        &["roughness", "out of range"],
    );
    expect_error(
        &base_with("radius = 8.0", "radius = -8.0"),
        d,
        "radius = -8.0",
        &["radius"],
    );
    expect_error(
        &base_with("intensity = 20.0", "intensity = nan"),
        d,
        "intensity = nan",
        &["intensity"],
    );
    expect_error(
        &base_with("time_of_day = 15.5", "time_of_day = 25.0"),
        d,
        "time_of_day = 25.0",
        &["time_of_day"],
    );
    expect_error(
        &base_with("scale = [1.0, 2.0, 1.0]", "scale = [1.0, 0.0, 1.0]"),
        d,
        "scale = [1.0, 0.0, 1.0]",
        &["scale"],
    );
    expect_error(
        &base_with("cascades = 3", "cascades = 9"),
        d,
        "cascades = 9",
        &["shadows.cascades"],
    );
    expect_error(
        &base_with("resolution = 8", "resolution = 100000"),
        d,
        "resolution = 100000",
        &["resolution"],
    );
    expect_error(
        &base_with("period = 3.0", "period = 0.0"),
        d,
        "animation = {",
        &["period"],
    );
    expect_error(
        &base_with("fov_y_deg = 50.0", "fov_y_deg = 500.0"),
        d,
        "fov_y_deg = 500.0",
        &["fov_y_deg"],
    );
    // The nominal frame rate (the viewer's motion step) is in [1, 240].
    expect_error(
        &base_with("fov_y_deg = 50.0", "fov_y_deg = 50.0\nfps = 0.0"),
        d,
        "fps = 0.0",
        &["camera.fps", "[1, 240]"],
    );
    // The camera's and the sun's ranges come from their schema (`seafrost::scene::{Camera,
    // Sun}`): a near plane at 1e-38 (a black frame before) and a sun azimuth of 1e9 are located.
    expect_error(
        &base_with("fov_y_deg = 50.0", "fov_y_deg = 50.0\nnear = 1e-38"),
        d,
        "near = 1e-38",
        &["camera.near", "[0.001, 1000]"],
    );
    expect_error(
        &base_with(
            "time_of_day = 15.5",
            "time_of_day = 15.5\nazimuth_deg = 1e9",
        ),
        d,
        "azimuth_deg = 1e9",
        &["sun.azimuth_deg"],
    );
    expect_error(
        &base_with("version = 1", "version = 2"),
        d,
        "version = 2",
        &["version"],
    );
    expect_error(
        &base_with("size = 16", "size = 0"),
        d,
        "size = 0",
        &["size"],
    );
    expect_error(
        &base_with(
            "cylinder = { radius = 0.2, height = 2.0 }",
            "cylinder = { radius = 0.2, height = -2.0 }",
        ),
        d,
        "cylinder = {",
        &["height"],
    );
}

#[test]
fn bad_references_are_located() {
    let d = Path::new(".");
    expect_error(
        &base_with("material = 1", "material = 7"),
        d,
        "material = 7",
        &["out of range"],
    );
    expect_error(
        &base_with("mesh = \"post\"", "mesh = \"pots\""),
        d,
        "mesh = \"pots\"",
        &["no mesh named 'pots'", "did you mean 'post'"],
    );
    expect_error(
        &base_with(
            "base_color_texture = \"land.color\"",
            "base_color_texture = \"sand\"",
        ),
        d,
        "\"sand\"",
        &["texture"],
    );
    expect_error(
        &base_with(
            "parent = \"post\"\ntranslation",
            "parent = \"lamp\"\ntranslation",
        ),
        d,
        "parent = \"lamp\"",
        &["before"],
    );
    expect_error(
        &base_with("name = \"paint\"", "name = \"ground\""),
        d,
        "name = \"ground\"\nmodel",
        &["already"],
    );
    expect_error(
        &base_with(
            "rotation_deg = [0.0, 45.0, 0.0]",
            "rotation_deg = [0.0, 45.0, 0.0]\nrotation = [0.0, 0.0, 0.0, 1.0]",
        ),
        d,
        "rotation = [0.0",
        &["not both"],
    );
    expect_error(
        &base_with(
            "cylinder = { radius = 0.2, height = 2.0 }",
            "cylinder = { radius = 0.2, height = 2.0 }\nbox = { size = [1.0, 1.0, 1.0] }",
        ),
        d,
        "[[meshes]]\nname = \"post\"",
        &["exactly one"],
    );
}

#[test]
fn missing_and_corrupt_gltf_are_located() {
    let dir = temp_dir("gltf");
    let with_gltf = |path: &str| {
        format!("{BASE}\n[[gltf]]\npath = \"{path}\"\ntranslation = [0.0, 1.0, 0.0]\n")
    };
    let text = with_gltf("missing.glb");
    expect_error(
        &text,
        &dir,
        "path = \"missing.glb\"",
        &["missing.glb", "cannot read"],
    );

    std::fs::write(
        dir.join("noise.glb"),
        (0..4000u32)
            .map(|i| (i.wrapping_mul(2654435761) >> 13) as u8)
            .collect::<Vec<_>>(),
    )
    .unwrap();
    let text = with_gltf("noise.glb");
    expect_error(&text, &dir, "path = \"noise.glb\"", &["glTF"]);

    let flag = std::fs::read(repo_root().join("assets/flag.glb")).unwrap();
    std::fs::write(dir.join("cut.glb"), &flag[..flag.len() / 2]).unwrap();
    let text = with_gltf("cut.glb");
    expect_error(&text, &dir, "path = \"cut.glb\"", &["glTF"]);

    // The intact file imports, relative to the scene file's folder.
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    std::fs::write(dir.join("sub/flag.glb"), &flag).unwrap();
    let s = parse(&with_gltf("sub/flag.glb"), &dir).unwrap();
    let o = s
        .objects
        .iter()
        .find(|o| o.name == "flag/flag")
        .expect("imported flag object");
    assert!(o.skin.is_some());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn load_scene_reports_io_errors() {
    let err = load_scene(Path::new("/nonexistent/scene.toml")).unwrap_err();
    assert!(matches!(err, SceneError::Io { .. }), "{err:?}");
    assert!(err.to_string().contains("/nonexistent/scene.toml"));
}

#[test]
fn island_toml_is_the_island() {
    if std::env::var_os("SEAFROST_UPDATE_REFERENCES").is_some() {
        std::fs::write(
            repo_root().join("island.toml"),
            seafrost::scene_file::island::island_toml(),
        )
        .unwrap();
    }
    let Loaded {
        scene: from_file,
        settings: file_settings,
    } = load_scene(&repo_root().join("island.toml")).unwrap();
    let Loaded {
        scene: built_in,
        settings: built_in_settings,
    } = island();
    assert_eq!(from_file.name, built_in.name);
    assert_eq!(from_file.objects.len(), built_in.objects.len());
    for (a, b) in from_file.objects.iter().zip(&built_in.objects) {
        assert_eq!(a.name, b.name);
        assert_eq!(
            (a.mesh, a.material, a.parent, a.skin, a.cast_shadows),
            (b.mesh, b.material, b.parent, b.skin, b.cast_shadows),
            "{}",
            a.name
        );
        assert_eq!(a.transform, b.transform, "{}", a.name);
        assert_eq!(a.animation, b.animation, "{}", a.name);
        assert_eq!(
            (a.frost, a.floating, a.first_person),
            (b.frost, b.floating, b.first_person),
            "{}",
            a.name
        );
    }
    assert_eq!(from_file.meshes.len(), built_in.meshes.len());
    for (a, b) in from_file.meshes.iter().zip(&built_in.meshes) {
        assert_eq!(a.name, b.name);
        assert_eq!(a.positions, b.positions, "{}", a.name);
        assert_eq!(a.indices, b.indices, "{}", a.name);
    }
    let names = |s: &Scene| {
        s.materials
            .iter()
            .map(|m| format!("{m:?}"))
            .collect::<Vec<_>>()
    };
    assert_eq!(names(&from_file), names(&built_in));
    assert_eq!(from_file.textures.len(), built_in.textures.len());
    for (a, b) in from_file.textures.iter().zip(&built_in.textures) {
        assert_eq!(
            (&a.name, a.width, a.height, a.srgb),
            (&b.name, b.width, b.height, b.srgb)
        );
        assert!(a.rgba8 == b.rgba8, "{}", a.name);
    }
    assert_eq!(
        format!("{:?}", from_file.point_lights),
        format!("{:?}", built_in.point_lights)
    );
    assert_eq!(from_file.camera.path, built_in.camera.path);
    assert_eq!(
        format!("{:?}", from_file.sun),
        format!("{:?}", built_in.sun)
    );
    assert_eq!(
        format!("{:?}", from_file.sea),
        format!("{:?}", built_in.sea)
    );
    assert_eq!(file_settings, built_in_settings);
    assert_eq!(
        format!("{:?}", from_file.skins),
        format!("{:?}", built_in.skins)
    );
}

#[test]
fn readme_example_loads() {
    let readme = std::fs::read_to_string(repo_root().join("scenes/README.md")).unwrap();
    let start = readme.find("```toml\n").expect("a toml example") + 8;
    let end = start + readme[start..].find("```").unwrap();
    let s = parse_scene(&readme[start..end], "README.md", &repo_root())
        .unwrap()
        .scene;
    assert!(
        s.objects
            .iter()
            .any(|o| o.name == "flag/flag" && o.skin.is_some())
    );
    assert_eq!(s.point_lights.len(), 1);
}

#[test]
fn descriptions_round_trip_through_toml() {
    let desc = island_desc();
    let text = to_toml(&desc, "round trip");
    let back = parse_scene_file(&text, "round-trip.toml").unwrap();
    assert_eq!(back, desc);
}

/// Cheap deterministic mutations of a valid file: no input may panic.
#[test]
fn mutated_files_never_panic() {
    let dir = temp_dir("fuzz");
    let mut seed = 0x1234_5678u32;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 17;
        seed ^= seed << 5;
        seed
    };
    let alphabet = b"=[]{}\",.-0123456789e#\n abtfnx";
    let bytes = BASE.as_bytes();
    let mut ok = 0;
    for _ in 0..300 {
        let mut b = bytes.to_vec();
        for _ in 0..1 + next() % 3 {
            let at = (next() as usize) % b.len();
            match next() % 4 {
                0 => {
                    b.remove(at);
                }
                1 => b[at] = alphabet[(next() as usize) % alphabet.len()],
                2 => b.insert(at, alphabet[(next() as usize) % alphabet.len()]),
                _ => b.truncate(at),
            }
        }
        let text = String::from_utf8_lossy(&b);
        if parse(&text, &dir).is_ok() {
            ok += 1;
        }
    }
    eprintln!("{ok} of 300 mutated files still loaded");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `[render.water]` (with its `ocean` and `grid` tables) and `[render.frost]`, appended to BASE.
/// The small example at the top of scenes/README.md (a whole scene) loads, its `[render]`
/// tables included.
#[test]
fn readme_small_example_loads() {
    let readme = std::fs::read_to_string(repo_root().join("scenes/README.md")).unwrap();
    let at = readme.find("## A small example").expect("a small example");
    let start = at + readme[at..].find("```toml\n").expect("a toml example") + 8;
    let end = start + readme[start..].find("```").unwrap();
    let r = parse_loaded(&readme[start..end], &repo_root())
        .unwrap()
        .settings;
    assert_eq!(r.exposure.compensation, 0.5);
    assert_eq!(r.shadows.max_point_shadows, 4);
}

/// Fixed-length arrays take exactly their length (serde's `[T; N]` ignored extra elements,
/// of any type), and positions and scales have ranges (a camera at 3e38 m or
/// `sea.level = 1e38` rendered a flat colour).
#[test]
fn arrays_have_their_length_and_positions_their_range() {
    let dir = temp_dir("arrays");
    let bulb = "position = [0.0, 2.5, 0.0]";
    for (to, words) in [
        ("position = [0.0, 2.5, 0.0, \"junk\"]", &["junk"][..]),
        (
            "position = [0.0, 2.5, 0.0, 1.0]",
            &["length 4", "array of 3"],
        ),
        ("position = [0.0, 2.5]", &["length 2", "array of 3"]),
        ("position = [0.0, 2.5e7, 0.0]", &["within ±1000000 m"]),
    ] {
        expect_error(&base_with(bulb, to), &dir, "position = [0.0, 2.5", words);
    }
    expect_error(
        &base_with("scale = [1.0, 2.0, 1.0]", "scale = [1.0, 2.0, 1.0, 9.0]"),
        &dir,
        "scale = [1.0, 2.0, 1.0, 9.0]",
        &["length 4"],
    );
    expect_error(
        &base_with("scale = [1.0, 2.0, 1.0]", "scale = [1.0, 1e30, 1.0]"),
        &dir,
        "scale = [1.0, 1e30",
        &["scale", "must be in"],
    );
    expect_error(
        &base_with(
            "{ position = [0.0, 10.0, 30.0]",
            "{ position = [3e38, 10.0, 30.0]",
        ),
        &dir,
        "{ position = [3e38",
        &["camera.keys.0.position", "within ±1000000 m"],
    );
    let text = format!("{BASE}\n[sea]\nlevel = 1e38\n");
    expect_error(&text, &dir, "level = 1e38", &["sea.level"]);
    let layers = "{ scale = 1.0 }, ".repeat(5);
    let text = format!("{BASE}\n[render.water]\ndetail_layers = [{layers}]\n");
    let err = parse(&text, &dir).unwrap_err();
    assert!(
        err.to_string().contains("length 5, expected an array of 4"),
        "{err}"
    );
}

#[test]
fn material_blend_modes() {
    let text = base_with(
        "roughness = 0.9",
        "roughness = 0.9\nblend = \"alpha\"\nopacity = 0.4",
    );
    let s = parse(&text, Path::new(".")).unwrap();
    let m = s.materials.iter().find(|m| m.name == "ground").unwrap();
    assert_eq!(m.blend, Blend::Alpha);
    assert_eq!(m.opacity, 0.4);
    let text = base_with(
        "roughness = 0.9",
        "roughness = 0.9\nblend = \"mask\"\nalpha_cutoff = 0.3",
    );
    let s = parse(&text, Path::new(".")).unwrap();
    let m = s.materials.iter().find(|m| m.name == "ground").unwrap();
    assert_eq!((m.blend, m.alpha_cutoff), (Blend::Mask, 0.3));
    let d = Path::new(".");
    expect_error(
        &base_with("roughness = 0.9", "roughness = 0.9\nblend = \"glass\""),
        d,
        "blend = \"glass\"",
        &["glass", "alpha"],
    );
    expect_error(
        &base_with("roughness = 0.9", "roughness = 0.9\nopacity = 1.5"),
        d,
        "opacity = 1.5",
        &["opacity", "out of range"],
    );
    expect_error(
        &base_with("roughness = 0.9", "roughness = 0.9\nalpha_cutoff = -0.1"),
        d,
        "alpha_cutoff = -0.1",
        &["alpha_cutoff", "out of range"],
    );
}
