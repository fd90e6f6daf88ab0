//! `[render] antialiasing` in a scene file: the mode as one value or a table with FXAA's
//! parameters; planned modes, unknown ones and values out of range are located errors.

use seafrost::post::fxaa::Antialiasing;
use seafrost::scene::SceneError;
use seafrost::scene_file::{Loaded, parse_scene};

const BASE: &str = r#"version = 1
name = "aa"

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
"#;

fn parse(render: &str) -> Result<Loaded, SceneError> {
    let text = format!("{BASE}{render}");
    parse_scene(&text, "aa.toml", std::path::Path::new("."))
}

/// The error's line, counted in the whole text, and its message.
fn error(render: &str) -> (usize, String) {
    match parse(render) {
        Err(SceneError::Parse { line, message, .. }) => (line - BASE.lines().count(), message),
        other => panic!("{render:?}: not a parse error: {:?}", other.map(|_| ())),
    }
}

#[test]
fn the_mode_is_one_value_or_a_table() {
    let l = parse("").unwrap();
    assert_eq!(
        l.settings.antialiasing.mode,
        Antialiasing::Off,
        "the default"
    );
    let l = parse("antialiasing = \"fxaa\"\n").unwrap();
    assert_eq!(l.settings.antialiasing.mode, Antialiasing::Fxaa);
    let l = parse("antialiasing = \"taa\"\n\n[render.taa]\nblend = 0.2\nsamples = 16\n").unwrap();
    assert_eq!(l.settings.antialiasing.mode, Antialiasing::Taa);
    assert_eq!((l.settings.taa.blend, l.settings.taa.samples), (0.2, 16));
    let l = parse("\n[render.antialiasing]\nmode = \"fxaa\"\nsubpix = 0.5\n").unwrap();
    let a = &l.settings.antialiasing;
    assert_eq!(
        (a.mode, a.subpix, a.edge_threshold),
        (Antialiasing::Fxaa, 0.5, 0.166)
    );
}

#[test]
fn bad_modes_and_values_are_located() {
    let (line, m) = error("antialiasing = \"smaa\"\n");
    assert_eq!(line, 1, "{m}");
    assert!(
        m.contains("\"smaa\" is not built yet") && m.contains("\"fxaa\""),
        "{m}"
    );
    let (line, m) = error("\n[render.antialiasing]\nmode = \"smaa\"\n");
    assert_eq!(line, 3, "{m}");
    assert!(m.contains("\"smaa\" is not built yet"), "{m}");
    let (line, m) = error("antialiasing = \"msaa\"\n");
    assert_eq!(line, 1, "{m}");
    assert!(m.contains("unknown variant `msaa`"), "{m}");
    let (line, m) = error("\n[render.antialiasing]\nmode = \"fxaa\"\nsubpix = 2.0\n");
    assert_eq!(line, 4, "{m}");
    assert!(
        m.contains("antialiasing.subpix = 2 is out of range [0, 1]"),
        "{m}"
    );
    let (line, m) = error("\n[render.taa]\nblend = 0.2\nreactive = 1.5\n");
    assert_eq!(line, 4, "{m}");
    assert!(
        m.contains("taa.reactive = 1.5 is out of range [0, 1]"),
        "{m}"
    );
    for (key, v) in [("water_reactive", "-0.5"), ("motion_response", "1.5")] {
        let (line, m) = error(&format!("\n[render.taa]\nblend = 0.2\n{key} = {v}\n"));
        assert_eq!(line, 4, "{m}");
        let want = format!(
            "taa.{key} = {} is out of range [0, 1]",
            v.parse::<f32>().unwrap()
        );
        assert!(m.contains(&want), "{m}");
    }
    let (_, m) = error("\n[render.antialiasing]\nradius = 1.0\n");
    assert!(m.contains("unknown field `radius`"), "{m}");
}
