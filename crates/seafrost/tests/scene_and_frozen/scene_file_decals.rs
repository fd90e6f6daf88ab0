//! Scene files: the `[[water_decals]]` tables (`seafrost::scene::WaterDecal`), `[render.rollers]`, and their
//! errors, each located at its line (uses `scene_file.rs`'s helpers).

use seafrost::scene::DecalKind;
use seafrost::scene::water_decal::MAX_WATER_DECALS;
use seafrost::scene_file::{parse_scene_file, to_toml};
use std::path::Path;

use super::scene_file::*;

const DECALS: &str = r#"
[[water_decals]]
kind = "oil"
position = [12.0, -30.0]
size = [20.0, 14.0]
rotation_deg = 25.0
velocity = [0.3, 0.1]
growth = 0.02
start = 4.0
lifetime = 60.0
fade = 3.0
strength = 0.8
softness = 0.5

[[water_decals]]
position = [-3.0, 2.0]
"#;

fn with(from: &str, to: &str) -> String {
    let text = format!("{BASE}{DECALS}");
    assert!(text.contains(from), "no {from:?}");
    text.replacen(from, to, 1)
}

#[test]
fn water_decals_arrive_in_the_scene() {
    let s = parse(&format!("{BASE}{DECALS}"), Path::new(".")).unwrap();
    assert_eq!(s.water_decals.len(), 2);
    let d = &s.water_decals[0];
    assert_eq!(d.kind, DecalKind::Oil);
    assert_eq!((d.position, d.size), ([12.0, -30.0], [20.0, 14.0]));
    assert_eq!(
        (d.rotation_deg, d.velocity, d.growth),
        (25.0, [0.3, 0.1], 0.02)
    );
    assert_eq!(
        (d.start, d.lifetime, d.fade, d.strength, d.softness),
        (4.0, 60.0, 3.0, 0.8, 0.5)
    );
    // absent keys keep the defaults
    let def = seafrost::scene::WaterDecal::default();
    let e = &s.water_decals[1];
    assert_eq!((e.kind, e.position), (DecalKind::Foam, [-3.0, 2.0]));
    assert_eq!(
        (e.size, e.lifetime, e.softness),
        (def.size, def.lifetime, def.softness)
    );
    // and they are written back out
    let desc = parse_scene_file(&format!("{BASE}{DECALS}"), "test.toml").unwrap();
    let back = parse_scene_file(&to_toml(&desc, ""), "again.toml").unwrap();
    assert_eq!(back, desc);
}

#[test]
fn bad_water_decals_are_located() {
    let dir = Path::new(".");
    for (from, to, words) in [
        (
            "size = [20.0, 14.0]",
            "size = [20.0, 0.0]",
            &["water_decals.0.size", "out of range"][..],
        ),
        (
            "strength = 0.8",
            "strength = 1.5",
            &["water_decals.0.strength"],
        ),
        (
            "softness = 0.5",
            "softness = -0.1",
            &["water_decals.0.softness"],
        ),
        (
            "lifetime = 60.0",
            "lifetime = -1.0",
            &["water_decals.0.lifetime"],
        ),
        ("fade = 3.0", "fade = -2.0", &["water_decals.0.fade"]),
        (
            "velocity = [0.3, 0.1]",
            "velocity = [300.0, 0.1]",
            &["water_decals.0.velocity"],
        ),
        (
            "position = [-3.0, 2.0]",
            "position = [-3.0, 1e9]",
            &["water_decals.1.position"],
        ),
        // unknown keys, wrong types, unknown choices, wrong lengths
        ("growth = 0.02", "grow = 0.02", &["grow"]),
        ("strength = 0.8", "strength = \"full\"", &["expected f32"]),
        ("kind = \"oil\"", "kind = \"tar\"", &["tar"]),
        (
            "size = [20.0, 14.0]",
            "size = [20.0, 14.0, 1.0]",
            &["length 2"],
        ),
    ] {
        let text = with(from, to);
        expect_error(&text, dir, to, words);
    }
    let one = "\n[[water_decals]]\nstrength = 0.5\n";
    let text = format!("{BASE}{}", one.repeat(MAX_WATER_DECALS + 1));
    let err = parse(&text, dir).expect_err("too many decals").to_string();
    assert!(err.contains("at most 256"), "{err}");
    assert!(err.starts_with("test.toml:"), "{err}");
}

/// `[render.rollers]`, `[render.swash]` and the trail keys of `[render.water_decals]`
/// (`RollerSettings`, `SwashSettings`, `DecalSettings`): the values arrive, and a value out of
/// range, an unknown key or a wrong type is an error at its line.
#[test]
fn roller_swash_and_trail_settings_arrive_and_bad_ones_are_located() {
    let dir = Path::new(".");
    let tables = "\n[render.rollers]\nenabled = true\nsize = 1.4\nlean = 2.0\nopacity = 0.7\n\
        \n[render.swash]\nrun_up = 1.5\ndrying = 2.0\ndamp = 0.2\n\
        \n[render.water_decals]\ntrails = true\ntrail_seconds = 12.0\ntrail_min_speed = 1.0\n";
    let loaded = parse_loaded(&format!("{BASE}{tables}"), dir).expect("loads");
    let (r, w, d) = (
        loaded.settings.rollers,
        loaded.settings.swash,
        loaded.settings.water_decals,
    );
    assert_eq!((r.size, r.lean, r.opacity), (1.4, 2.0, 0.7));
    assert_eq!((w.run_up, w.drying, w.damp), (1.5, 2.0, 0.2));
    assert_eq!(
        (d.trails, d.trail_seconds, d.trail_min_speed),
        (true, 12.0, 1.0)
    );
    for (from, to, words) in [
        (
            "size = 1.4",
            "size = 5.0",
            &["rollers.size", "out of range"][..],
        ),
        ("lean = 2.0", "lean = 0.1", &["rollers.lean"]),
        ("opacity = 0.7", "opacity = 1.5", &["rollers.opacity"]),
        ("lean = 2.0", "leaning = 2.0", &["leaning"]),
        ("enabled = true", "enabled = 1", &["bool"]),
        (
            "run_up = 1.5",
            "run_up = -1.0",
            &["swash.run_up", "out of range"],
        ),
        ("drying = 2.0", "drying = 0.0", &["swash.drying"]),
        ("damp = 0.2", "damp = \"wet\"", &["expected f32"]),
        (
            "trail_seconds = 12.0",
            "trail_seconds = 100.0",
            &["water_decals.trail_seconds"],
        ),
        (
            "trail_min_speed = 1.0",
            "trail_speed = 1.0",
            &["trail_speed"],
        ),
    ] {
        let text = format!("{BASE}{}", tables.replacen(from, to, 1));
        expect_error(&text, dir, to, words);
    }
}
