//! Scene files: the `[[emitters]]` tables (`seafrost::scene::Emitter`) and their errors, each
//! located at its line (uses `scene_file.rs`'s helpers).

use seafrost::scene::emitter::{Blend, EmitterShape, MAX_EMITTERS, OnWater, Sprite};
use seafrost::scene_file::{parse_scene_file, to_toml};
use std::path::Path;

use super::scene_file::*;

const EMITTERS: &str = r#"
[[emitters]]
position = [2.0, 1.0, -3.0]
shape = "disc"
extent = [0.8, 0.0, 0.0]
rate = 120.0
lifetime = 2.5
velocity = [0.0, 4.0, 0.5]
velocity_spread = 1.0
gravity = [0.0, -9.81, 0.0]
drag = 0.6
wind = [1.0, 0.0, 0.0]
size = [0.2, 0.8]
color_start = [0.9, 0.95, 1.0, 0.8]
color_end = [1.0, 1.0, 1.0, 0.0]
lit = 1.0
sprite = "smoke"
blend = "alpha"
soft_distance = 0.4
on_water = "bounce"
restitution = 0.2
foam = 0.5
seed = 9

[[emitters]]
rate = 30.0
blend = "additive"
"#;

fn with(from: &str, to: &str) -> String {
    let text = format!("{BASE}{EMITTERS}");
    assert!(text.contains(from), "no {from:?}");
    text.replacen(from, to, 1)
}

#[test]
fn emitters_arrive_in_the_scene() {
    let s = parse(&format!("{BASE}{EMITTERS}"), Path::new(".")).unwrap();
    assert_eq!(s.emitters.len(), 2);
    let e = &s.emitters[0];
    assert_eq!(e.position, [2.0, 1.0, -3.0]);
    assert_eq!(e.shape, EmitterShape::Disc);
    assert_eq!((e.rate, e.lifetime, e.drag), (120.0, 2.5, 0.6));
    assert_eq!(e.size, [0.2, 0.8]);
    assert_eq!(e.color_start, [0.9, 0.95, 1.0, 0.8]);
    assert_eq!(
        (e.sprite, e.blend, e.on_water),
        (Sprite::Smoke, Blend::Alpha, OnWater::Bounce)
    );
    assert_eq!(
        (e.soft_distance, e.restitution, e.foam, e.seed),
        (0.4, 0.2, 0.5, 9)
    );
    // absent keys keep the defaults
    let d = seafrost::scene::Emitter::default();
    let f = &s.emitters[1];
    assert_eq!((f.rate, f.blend), (30.0, Blend::Additive));
    assert_eq!(
        (f.lifetime, f.size, f.position),
        (d.lifetime, d.size, d.position)
    );
    // and they are written back out
    let desc = parse_scene_file(&format!("{BASE}{EMITTERS}"), "test.toml").unwrap();
    let back = parse_scene_file(&to_toml(&desc, ""), "again.toml").unwrap();
    assert_eq!(back, desc);
}

#[test]
fn bad_emitters_are_located() {
    let dir = Path::new(".");
    // out of range, at the key's line
    for (from, to, words) in [
        (
            "rate = 120.0",
            "rate = -1.0",
            &["emitters.0.rate", "out of range"][..],
        ),
        ("lifetime = 2.5", "lifetime = 0.0", &["emitters.0.lifetime"]),
        (
            "lifetime = 2.5",
            "lifetime = 20.0",
            &["emitters.0.lifetime"],
        ),
        ("drag = 0.6", "drag = 51.0", &["emitters.0.drag"]),
        (
            "size = [0.2, 0.8]",
            "size = [0.2, 0.0]",
            &["emitters.0.size"],
        ),
        (
            "color_end = [1.0, 1.0, 1.0, 0.0]",
            "color_end = [1.0, 1.0, 1.0, -0.5]",
            &["emitters.0.color_end"],
        ),
        ("lit = 1.0", "lit = 1.5", &["emitters.0.lit"]),
        (
            "soft_distance = 0.4",
            "soft_distance = -0.1",
            &["emitters.0.soft_distance"],
        ),
        (
            "restitution = 0.2",
            "restitution = 2.0",
            &["emitters.0.restitution"],
        ),
        ("foam = 0.5", "foam = 11.0", &["emitters.0.foam"]),
        (
            "position = [2.0, 1.0, -3.0]",
            "position = [2.0, 1e9, -3.0]",
            &["emitters.0.position"],
        ),
        (
            "velocity = [0.0, 4.0, 0.5]",
            "velocity = [0.0, 400.0, 0.5]",
            &["emitters.0.velocity"],
        ),
        ("rate = 30.0", "rate = 1e7", &["emitters.1.rate"]),
    ] {
        let text = with(from, to);
        expect_error(&text, dir, to, words);
    }
    // unknown keys, wrong types, unknown and planned choices
    for (from, to, words) in [
        ("drag = 0.6", "dragg = 0.6", &["dragg"][..]),
        ("rate = 120.0", "rate = \"fast\"", &["expected f32"]),
        ("shape = \"disc\"", "shape = \"cone\"", &["cone"]),
        (
            "sprite = \"smoke\"",
            "sprite = \"texture\"",
            &["texture", "not built"],
        ),
        ("size = [0.2, 0.8]", "size = [0.2, 0.8, 1.0]", &["length 2"]),
        ("seed = 9", "seed = -3", &["expected u32"]),
    ] {
        let text = with(from, to);
        expect_error(&text, dir, to, words);
    }
}

/// Too many particles in all (rate × lifetime over the limit), or too many emitters.
#[test]
fn emitter_limits_are_located() {
    let dir = Path::new(".");
    let big = "\n[[emitters]]\nrate = 80000.0\nlifetime = 15.0\n";
    let text = format!("{BASE}{big}");
    expect_error(
        &text,
        dir,
        "rate = 80000.0",
        &["emitters.0.rate", "at most"],
    );
    let one = "\n[[emitters]]\nrate = 1.0\n";
    let text = format!("{BASE}{}", one.repeat(MAX_EMITTERS + 1));
    let err = parse(&text, dir)
        .expect_err("too many emitters")
        .to_string();
    assert!(err.contains("at most 16"), "{err}");
    assert!(err.starts_with("test.toml:"), "{err}");
}

/// The island's spray and smoke come through `island.toml` unchanged.
#[test]
fn island_emitters_are_in_island_toml() {
    let from_file = seafrost::scene_file::load_scene(&repo_root().join("island.toml"))
        .unwrap()
        .scene;
    let built_in = seafrost::scene_file::island::island().scene;
    assert_eq!(built_in.emitters.len(), 2);
    assert_eq!(from_file.emitters, built_in.emitters);
}

/// The `[[emitters]]` example of scenes/README.md loads.
#[test]
fn readme_emitters_example_loads() {
    let readme = std::fs::read_to_string(repo_root().join("scenes/README.md")).unwrap();
    let at = readme
        .find("### `[[emitters]]`")
        .expect("an [[emitters]] section");
    let start = at + readme[at..].find("```toml\n").expect("a toml example") + 8;
    let end = start + readme[start..].find("```").unwrap();
    let s = parse(&format!("{BASE}{}", &readme[start..end]), Path::new(".")).unwrap();
    assert_eq!(s.emitters.len(), 1);
    assert_eq!(s.emitters[0].foam, 0.6);
}
