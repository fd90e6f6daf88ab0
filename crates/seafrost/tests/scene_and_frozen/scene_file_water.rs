//! Scene files: the `[render.water]`, frost and `[grade]` tables and their errors (split from
//! `scene_file.rs`, whose helpers these tests use).

use seafrost::scene_file::island::island_desc;
use seafrost::scene_file::{parse_scene, parse_scene_file, to_toml};
use std::path::Path;

use super::scene_file::*;

const WATER_FROST: &str = r#"
[render.water]
reflection_scale = 0.25
reflection_blur = 4.0
reflection_max_age = 0.5
reflection_min_size = 0.1
reflection_clip_offset = 0.3
refraction = false
caustics_intensity = 3.0
absorption = [0.3, 0.1, 0.05]
displacement_fade = [2.0, 9.0]
detail_layers = [
  { scale = 0.2, velocity = [0.01, 0.02], weight = 0.4 },
  { scale = 0.3 },
  {},
  { weight = 0.1 },
]

[render.water.ocean]
size = 32
wind_speed = 6.0
spectrum = "jonswap"
fetch = 20000.0
spreading = "mitsuyasu"
swell = 0.5
depth = 40.0
cutoff = "off"

[render.water.grid]
rings = 96

[render.frost]
enabled = false
freeze_all = 0.3
snow_color = [0.8, 0.8, 0.9]
droplet_scale = [2.0, 3.0]
glitter_strength = 2.0
"#;

/// Replace the first occurrence of `from` (which must exist) in BASE + WATER_FROST.
fn water_with(from: &str, to: &str) -> String {
    let text = format!("{BASE}{WATER_FROST}");
    assert!(text.contains(from), "no {from:?}");
    text.replacen(from, to, 1)
}

#[test]
fn water_and_frost_tables_arrive_in_the_render_settings() {
    let r = &parse_loaded(&format!("{BASE}{WATER_FROST}"), Path::new("."))
        .unwrap()
        .settings;
    let defaults = seafrost::render::RenderSettings::default();
    let w = &r.water;
    assert_eq!(
        (w.reflection_scale, w.reflection_blur, w.reflection_max_age),
        (0.25, 4.0, 0.5)
    );
    assert_eq!(
        (w.reflection_min_size, w.reflection_clip_offset),
        (0.1, 0.3)
    );
    assert!(!w.refraction && w.reflection && w.caustics);
    assert_eq!(w.caustics_intensity, 3.0);
    assert_eq!(w.absorption, [0.3, 0.1, 0.05]);
    assert_eq!(w.displacement_fade, [2.0, 9.0]);
    // Absent keys keep the defaults, in every layer too.
    assert_eq!(w.foam_strength, defaults.water.foam_strength);
    let dl = &defaults.water.detail_layers;
    assert_eq!(
        (
            w.detail_layers[0].scale,
            w.detail_layers[0].velocity,
            w.detail_layers[0].weight
        ),
        (0.2, [0.01, 0.02], 0.4)
    );
    assert_eq!(w.detail_layers[1].scale, 0.3);
    assert_eq!(w.detail_layers[1].weight, dl[1].weight);
    assert_eq!(w.detail_layers[2], dl[2]);
    assert_eq!(w.detail_layers[3].weight, 0.1);
    assert_eq!((w.ocean.size, w.ocean.wind_speed), (32, 6.0));
    assert_eq!(w.ocean.patch, defaults.water.ocean.patch);
    assert_eq!(w.ocean.depth, Some(40.0));
    assert_eq!(w.ocean.cutoff, seafrost_ocean::Cutoff::Off);
    assert_eq!(
        w.ocean.spectrum,
        seafrost_ocean::Spectrum::Jonswap {
            fetch: 20000.0,
            gamma: 3.3,
            spreading: seafrost_ocean::Spreading::Mitsuyasu { swell: 0.5 },
        }
    );
    assert_eq!(w.grid.rings, 96);
    assert_eq!(w.grid.columns, defaults.water.grid.columns);
    let f = &r.frost;
    assert!(!f.enabled);
    assert_eq!(f.freeze_all, 0.3);
    assert_eq!(f.snow_color, [0.8, 0.8, 0.9]);
    assert_eq!(f.droplet_scale, [2.0, 3.0]);
    assert_eq!(f.glitter_strength, 2.0);
    assert_eq!(f.rime, defaults.frost.rime);
    // The other [render] tables are untouched.
    assert_eq!(r.shadows.cascades, 3);
}

#[test]
fn water_errors_are_located() {
    let d = Path::new(".");
    expect_error(
        &water_with("reflection_scale = 0.25", "reflection_scale = 3.0"),
        d,
        "reflection_scale = 3.0",
        &["water.reflection_scale", "out of range", "[0.125, 1]"],
    );
    expect_error(
        &water_with(
            "reflection_scale = 0.25",
            "reflection_scale = 0.25\ntime_scale = -1.0",
        ),
        d,
        "time_scale = -1.0",
        &["water.time_scale", "out of range", "[0, 10]"],
    );
    expect_error(
        &water_with("reflection_blur = 4.0", "reflection_blur = -1.0"),
        d,
        "reflection_blur = -1.0",
        &["water.reflection_blur"],
    );
    expect_error(
        &water_with("reflection_scale = 0.25", "reflection_scal = 0.25"),
        d,
        "reflection_scal = 0.25",
        &["unknown field", "reflection_scal"],
    );
    expect_error(
        &water_with(
            "absorption = [0.3, 0.1, 0.05]",
            "absorption = [0.3, -0.1, 0.05]",
        ),
        d,
        "absorption = [0.3, -0.1",
        &["water.absorption[1]"],
    );
    expect_error(
        &water_with("absorption = [0.3, 0.1, 0.05]", "absorption = [0.3, 0.1]"),
        d,
        "absorption = [0.3, 0.1]",
        &[],
    );
    expect_error(
        &water_with(
            "displacement_fade = [2.0, 9.0]",
            "displacement_fade = [2.0, 1.0]",
        ),
        d,
        "displacement_fade = [2.0, 1.0]",
        &["water.displacement_fade[1]"],
    );
    expect_error(
        &water_with("{ scale = 0.3 }", "{ scale = 0.0 }"),
        d,
        "{ scale = 0.0 }",
        &["water.detail_layers[1].scale"],
    );
    expect_error(
        &water_with("{ weight = 0.1 }", "{ weigth = 0.1 }"),
        d,
        "{ weigth = 0.1 }",
        &["unknown field", "weigth"],
    );
    expect_error(
        &water_with("  {},\n", ""),
        d,
        "detail_layers = [",
        &["length"],
    );
    expect_error(
        &water_with("rings = 96", "rings = 4"),
        d,
        "rings = 4",
        &["water.grid.rings"],
    );
    expect_error(
        &water_with("rings = 96", "ring = 96"),
        d,
        "ring = 96",
        &["unknown field", "ring"],
    );
    expect_error(
        &water_with("size = 32", "size = 100"),
        d,
        "size = 100",
        &["water.ocean.size", "power of two"],
    );
    expect_error(
        &water_with("wind_speed = 6.0", "wind_speed = -6.0"),
        d,
        "wind_speed = -6.0",
        &["water.ocean.wind_speed"],
    );
    expect_error(
        &water_with("fetch = 20000.0", "fetch = 20000.0\ngamma = 0.5"),
        d,
        "gamma = 0.5",
        &["water.ocean.gamma"],
    );
    expect_error(
        &water_with("swell = 0.5", "swell = 0.5\namplitude = 1.0"),
        d,
        "amplitude = 1.0",
        &["water.ocean.amplitude", "phillips", "jonswap"],
    );
    expect_error(
        &water_with(
            "spreading = \"mitsuyasu\"",
            "spreading = \"donelan_banner\"",
        ),
        d,
        "swell = 0.5",
        &["water.ocean.swell"],
    );
    expect_error(
        &water_with("spectrum = \"jonswap\"", "spectrum = \"pierson\""),
        d,
        "spectrum = \"pierson\"",
        &["unknown variant", "jonswap"],
    );
    expect_error(
        &water_with("cutoff = \"off\"", "cutoff = \"none\""),
        d,
        "cutoff = \"none\"",
        &["auto"],
    );
    expect_error(
        &water_with("depth = 40.0", "deep = 40.0"),
        d,
        "deep = 40.0",
        &["unknown field", "deep"],
    );
    // TMA without a depth: no `depth` line, so the ocean table's.
    expect_error(
        &water_with("spectrum = \"jonswap\"", "spectrum = \"tma\"").replace("depth = 40.0\n", ""),
        d,
        "[render.water.ocean]",
        &["water.ocean", "depth"],
    );
}

#[test]
fn frost_errors_are_located() {
    let d = Path::new(".");
    expect_error(
        &water_with("glitter_strength = 2.0", "glitter_strength = 20.0"),
        d,
        "glitter_strength = 20.0",
        &["frost.glitter_strength", "out of range"],
    );
    expect_error(
        &water_with("freeze_all = 0.3", "freeze_all = 1.5"),
        d,
        "freeze_all = 1.5",
        &["frost.freeze_all"],
    );
    expect_error(
        &water_with(
            "snow_color = [0.8, 0.8, 0.9]",
            "snow_color = [0.8, 1.8, 0.9]",
        ),
        d,
        "snow_color = [0.8, 1.8",
        &["frost.snow_color[1]"],
    );
    expect_error(
        &water_with("freeze_all = 0.3", "freeze = 0.3"),
        d,
        "freeze = 0.3",
        &["unknown field", "freeze"],
    );
    expect_error(
        &water_with(
            "enabled = false\nfreeze_all",
            "enabled = \"no\"\nfreeze_all",
        ),
        d,
        "enabled = \"no\"",
        &["invalid type"],
    );
}

/// Every water and frost key written out by `to_toml` reads back to the same description.
#[test]
fn water_and_frost_round_trip_through_toml() {
    let mut desc = island_desc();
    let mut water = seafrost::render::RenderSettings::default().water;
    water.ocean.spectrum = seafrost_ocean::Spectrum::tma();
    water.ocean.depth = Some(25.0);
    let render = desc.render.get_or_insert_with(Default::default);
    render.water = Some(seafrost::water::desc::WaterDesc::from_settings(&water));
    render.frost = Some(seafrost::frozen::FrostSettingsDesc::from_settings(
        &seafrost::frozen::FrostSettings::default(),
    ));
    let text = to_toml(&desc, "round trip");
    let back = parse_scene_file(&text, "round-trip.toml").unwrap();
    assert_eq!(back, desc);
    let scene = parse_scene(&text, "round-trip.toml", &repo_root()).unwrap();
    assert_eq!(scene.settings.water, water);
}

/// The `[render.water]` example of scenes/README.md loads.
#[test]
fn readme_water_example_loads() {
    let readme = std::fs::read_to_string(repo_root().join("scenes/README.md")).unwrap();
    let at = readme
        .find("### `[render.water]`")
        .expect("a [render.water] section");
    let start = at + readme[at..].find("```toml\n").expect("a toml example") + 8;
    let end = start + readme[start..].find("```").unwrap();
    let r = parse_loaded(&format!("{BASE}{}", &readme[start..end]), Path::new("."))
        .unwrap()
        .settings;
    assert_ne!(r.water, seafrost::render::RenderSettings::default().water);
    assert_ne!(r.frost, seafrost::frozen::FrostSettings::default());
}

/// `[grade]`: a look schedule by hour from the project's looks; missing files and both keys
/// at once are located errors.
#[test]
fn grade_looks_load_and_bad_ones_are_located() {
    let dir = temp_dir("grade");
    let looks = repo_root().join("looks");
    let text = format!(
        "{BASE}\n[grade]\nlooks = \"{}\"\n",
        looks.join("day-cycle.toml").display()
    );
    let s = parse_anywhere(&text, &dir).expect("scene with looks");
    let sched = s.settings.grade.looks.expect("looks");
    assert_eq!(sched.keys().len(), 6);
    assert_ne!(
        sched.sample(12.0),
        sched.sample(23.0),
        "day and night looks are the same"
    );

    let text = format!("{BASE}\n[grade]\nlooks = \"no-such-schedule.toml\"\n");
    expect_error(&text, &dir, "looks =", &["no-such-schedule.toml"]);
    let text = format!(
        "{BASE}\n[grade]\nlook = \"{}\"\nlooks = \"{}\"\n",
        looks.join("day.toml").display(),
        looks.join("day-cycle.toml").display()
    );
    expect_error(&text, &dir, "[grade]", &["exactly one"]);
    let text = format!("{BASE}\n[grade]\nmood = \"dark\"\n");
    expect_error(&text, &dir, "mood", &["mood"]);
}

/// This session's new keys with bad values: `[[gltf]] frost`, `in_reflection`, a terrain's
/// `reflection_lod`; each is a located error. A good `[[gltf]] frost` freezes every import.
#[test]
fn gltf_frost_in_reflection_and_reflection_lod_are_checked() {
    let dir = temp_dir("new_keys");
    // Beside the scene, where a scene's paths may lead.
    std::fs::copy(repo_root().join("assets/flag.glb"), dir.join("flag.glb")).unwrap();
    let with_gltf = |frost: &str| format!("{BASE}\n[[gltf]]\npath = \"flag.glb\"\n{frost}\n");
    let s = parse(&with_gltf("frost = { amount = 0.75 }"), &dir).expect("gltf with frost");
    let imported: Vec<_> = s
        .objects
        .iter()
        .filter(|o| o.name.starts_with("flag/"))
        .collect();
    assert!(!imported.is_empty() && imported.iter().all(|o| o.frost.amount == 0.75));
    expect_error(
        &with_gltf("frost = { amount = 2.0 }"),
        &dir,
        "frost = {",
        &["amount"],
    );

    let text = base_with(
        "cast_shadows = false",
        "cast_shadows = false\nin_reflection = \"sometimes\"",
    );
    expect_error(&text, &dir, "in_reflection", &["sometimes"]);
    let s = parse(
        &base_with(
            "cast_shadows = false",
            "cast_shadows = false\nin_reflection = \"hidden\"",
        ),
        &dir,
    )
    .unwrap();
    assert_eq!(
        s.objects
            .iter()
            .find(|o| o.name == "lamp")
            .unwrap()
            .in_reflection,
        seafrost::scene::InReflection::Hidden
    );

    let text = base_with("texture_size = 16", "texture_size = 16\nreflection_lod = 1");
    expect_error(&text, &dir, "reflection_lod", &["reflection_lod"]);
    let s = parse(
        &base_with("texture_size = 16", "texture_size = 16\nreflection_lod = 4"),
        &dir,
    )
    .unwrap();
    assert!(s.meshes.iter().any(|m| m.name == "land.reflection"));
}

const UNDERWATER: &str = r#"
[render.underwater]
water_type = "coastal"
absorption = [0.4, 0.1, 0.05]
meniscus_width = 4.0
god_ray_planes = 24
god_ray_intensity = 6.0
droplet_seconds = 2.0
distortion = 0.002
"#;

/// Replace the first occurrence of `from` (which must exist) in BASE + UNDERWATER.
fn underwater_with(from: &str, to: &str) -> String {
    let text = format!("{BASE}{UNDERWATER}");
    assert!(text.contains(from), "no {from:?}");
    text.replacen(from, to, 1)
}

/// `[render.underwater]` (issue 11): the values arrive, and every bad one is named with its
/// line, its field and its range.
#[test]
fn underwater_table_arrives_and_its_errors_are_located() {
    use seafrost::water::underwater::WaterType;
    let r = &parse_loaded(&format!("{BASE}{UNDERWATER}"), Path::new("."))
        .unwrap()
        .settings;
    let u = &r.underwater;
    assert_eq!(u.water_type, WaterType::Coastal);
    assert_eq!(u.absorption, [0.4, 0.1, 0.05]);
    assert_eq!(u.meniscus_width, 4.0);
    assert_eq!(u.god_ray_planes, 24);
    assert_eq!(u.god_ray_intensity, 6.0);
    assert_eq!(u.droplet_seconds, 2.0);
    assert_eq!(u.distortion, 0.002);
    // Untouched fields keep their defaults.
    assert!(u.enabled && u.god_rays && u.droplets);
    assert_eq!(u.god_ray_downsample, 4);

    let d = Path::new(".");
    expect_error(
        &underwater_with("god_ray_planes = 24", "god_ray_planes = 0"),
        d,
        "god_ray_planes = 0",
        &["underwater.god_ray_planes", "out of range"],
    );
    expect_error(
        &underwater_with("god_ray_intensity = 6.0", "god_ray_intensity = 1000.0"),
        d,
        "god_ray_intensity = 1000.0",
        &["underwater.god_ray_intensity", "out of range"],
    );
    expect_error(
        &underwater_with(
            "absorption = [0.4, 0.1, 0.05]",
            "absorption = [0.4, -0.1, 0.05]",
        ),
        d,
        "absorption = [0.4, -0.1",
        &["underwater.absorption[1]"],
    );
    expect_error(
        &underwater_with("water_type = \"coastal\"", "water_type = \"murky\""),
        d,
        "water_type = \"murky\"",
        &["murky"],
    );
    expect_error(
        &underwater_with("droplet_seconds = 2.0", "droplet_seconds = 0.0"),
        d,
        "droplet_seconds = 0.0",
        &["underwater.droplet_seconds"],
    );
    expect_error(
        &underwater_with("distortion = 0.002", "distorsion = 0.002"),
        d,
        "distorsion = 0.002",
        &["unknown field", "distorsion"],
    );
}

const SPRAY: &str = r#"
[render.spray]
crests = false
impact_speed = 1.5
splash_count = 30.0
surf_speed = 0.8
"#;

/// `[render.spray]` (issue 13 part 3): the values arrive, `enabled` defaults to true, and a
/// bad value is named with its line, its field and its range.
#[test]
fn spray_table_arrives_and_its_errors_are_located() {
    let r = &parse_loaded(&format!("{BASE}{SPRAY}"), Path::new("."))
        .unwrap()
        .settings;
    let s = &r.spray;
    assert!(s.enabled && !s.crests && s.splashes && s.surf);
    assert_eq!(s.impact_speed, 1.5);
    assert_eq!(s.splash_count, 30.0);
    assert_eq!(s.surf_speed, 0.8);
    let with = |from: &str, to: &str| format!("{BASE}{SPRAY}").replacen(from, to, 1);
    let d = Path::new(".");
    expect_error(
        &with("impact_speed = 1.5", "impact_speed = -1.0"),
        d,
        "impact_speed = -1.0",
        &["spray.impact_speed", "out of range"],
    );
    expect_error(
        &with("splash_count = 30.0", "splash_count = 1e9"),
        d,
        "splash_count = 1e9",
        &["spray.splash_count", "out of range"],
    );
    expect_error(
        &with("crests = false", "crests = 3"),
        d,
        "crests = 3",
        &["expected a boolean"],
    );
    expect_error(
        &with("surf_speed = 0.8", "surf_sped = 0.8"),
        d,
        "surf_sped = 0.8",
        &["unknown field", "surf_sped"],
    );
}

const SHORE: &str = r#"
[render.shore]
period = 9.0
direction_deg = 45.0
amplitude = 0.5
fft_depth = 4.0
"#;

/// `[render.shore]` (issue 14 part 3): the values arrive, `enabled` defaults to true, and a
/// bad value is named with its line, its field and its range.
#[test]
fn shore_table_arrives_and_its_errors_are_located() {
    let r = &parse_loaded(&format!("{BASE}{SHORE}"), Path::new("."))
        .unwrap()
        .settings;
    let s = &r.shore;
    assert!(s.enabled);
    assert_eq!(
        (s.period, s.direction_deg, s.amplitude, s.fft_depth),
        (9.0, 45.0, 0.5, 4.0)
    );
    let with = |from: &str, to: &str| format!("{BASE}{SHORE}").replacen(from, to, 1);
    let d = Path::new(".");
    expect_error(
        &with("period = 9.0", "period = 0.5"),
        d,
        "period = 0.5",
        &["shore.period", "out of range"],
    );
    expect_error(
        &with("fft_depth = 4.0", "fft_depth = 0.0"),
        d,
        "fft_depth = 0.0",
        &["shore.fft_depth", "out of range"],
    );
    expect_error(
        &with("amplitude = 0.5", "amplitud = 0.5"),
        d,
        "amplitud = 0.5",
        &["unknown field", "amplitud"],
    );
}
