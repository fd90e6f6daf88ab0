//! `floating = { mode = "dynamic", ... }` on an object: the keys of a buoyant box, and every
//! bad value a located error (file:line:column) naming the key and what is wrong.

use super::scene_file::{base_with, expect_error, parse};
use seafrost::scene::Follow;
use std::path::Path;

const GOOD: &str = "floating = { mode = \"dynamic\", mass = 300.0, half_extents = [0.6, 0.3, 0.6], centre = [0.0, -0.1, 0.0], centre_of_mass = [0.0, -0.05, 0.0], drag = { angular = 4.0 }, follow = \"free\", release = 2.5 }";

fn scene(floating: &str) -> String {
    base_with(
        "cast_shadows = false",
        &format!("cast_shadows = false\n{floating}"),
    )
}

#[test]
fn a_dynamic_float_is_read() {
    let s = parse(&scene(GOOD), Path::new(".")).unwrap();
    let f = s.objects[2].floating.unwrap();
    let b = f.dynamic.expect("dynamic");
    assert_eq!(b.half_extents, [0.6, 0.3, 0.6]);
    assert_eq!(
        (b.mass, b.centre, b.centre_of_mass),
        (300.0, [0.0, -0.1, 0.0], [0.0, -0.05, 0.0])
    );
    assert_eq!(b.drag.angular, 4.0);
    assert_eq!(b.drag.linear, seafrost_ocean::Drag::default().linear);
    assert_eq!((b.follow, b.release), (Follow::Free, 2.5));
    // The footprint and the waterline at rest, for the hull's spray: 300 kg over 1.44 m² is
    // 0.203 m deep, the bottom 0.4 m below the origin.
    assert_eq!(f.half_extents, [0.6, 0.6]);
    let want = -0.1 - 0.3 + 300.0 / (1025.0 * 1.44);
    assert!((f.draft - want).abs() < 1e-6, "{} vs {want}", f.draft);
    // Kinematic stays the default.
    let s = parse(
        &scene("floating = { half_extents = [1.0, 0.5], draft = -0.2 }"),
        Path::new("."),
    )
    .unwrap();
    assert!(s.objects[2].floating.unwrap().dynamic.is_none());
}

#[test]
fn bad_dynamic_floats_are_located_errors() {
    let d = Path::new(".");
    let bad = |from: &str, to: &str, words: &[&str]| {
        assert!(GOOD.contains(from), "{from}");
        expect_error(
            &scene(&GOOD.replacen(from, to, 1)),
            d,
            "floating = {",
            words,
        );
    };
    bad("mass = 300.0, ", "", &["floating.mode", "needs `mass`"]);
    bad(
        "mass = 300.0",
        "mass = 900.0",
        &["floating.mass", "would sink", "885.6"],
    );
    bad("mass = 300.0", "mass = -1.0", &["floating.mass", "> 0"]);
    bad(
        "[0.6, 0.3, 0.6]",
        "[0.6, 0.6]",
        &["half_extents", "[x, y, z]", "not 2"],
    );
    bad(
        "[0.6, 0.3, 0.6]",
        "[0.6, 0.0, 0.6]",
        &["half_extents", "[0.001, 1000]"],
    );
    bad(
        "[0.0, -0.05, 0.0]",
        "[0.0, -0.35, 0.0]",
        &["centre_of_mass", "inside the box"],
    );
    bad(
        "angular = 4.0",
        "angular = -4.0",
        &["drag.angular", "[0, 100]"],
    );
    bad("angular = 4.0", "spin = 4.0", &["spin"]);
    bad("\"free\"", "\"loose\"", &["loose"]);
    bad("\"dynamic\"", "\"bouncy\"", &["bouncy"]);
    bad("release = 2.5", "release = -1.0", &["release", "[0, 1e6]"]);
    bad(
        "follow = \"free\", ",
        "",
        &["floating.release", "follow = \"free\""],
    );
    bad(
        "mass = 300.0",
        "mass = 300.0, draft = 0.1",
        &["floating.draft", "kinematic"],
    );
    bad(
        "centre = [0.0, -0.1, 0.0]",
        "centre = [0.0, 1e9, 0.0]",
        &["floating.centre"],
    );
    // Keys of a dynamic float on a kinematic one.
    expect_error(
        &scene("floating = { half_extents = [1.0, 0.5], mass = 20.0 }"),
        d,
        "floating = {",
        &["floating.mass", "mode = \"dynamic\""],
    );
    expect_error(
        &scene("floating = { half_extents = [1.0, 0.5, 1.0] }"),
        d,
        "floating = {",
        &["half_extents", "[x, z]", "not 3"],
    );
}
