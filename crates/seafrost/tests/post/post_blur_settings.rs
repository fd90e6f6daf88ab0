//! Every motion blur and sun shaft setting is in the scene file (`[render.camera_blur]`,
//! `[render.object_blur]`, `[render.sun_shafts]`), and out-of-range or unknown values are
//! errors that name the file, the line and the setting.

use seafrost::scene::SceneError;
use seafrost::scene_file::{Loaded, parse_scene};
use std::path::Path;

const HEAD: &str = "version = 1\nname = \"settings\"\n\n";

fn parse(body: &str) -> Result<Loaded, SceneError> {
    parse_scene(&format!("{HEAD}{body}"), "test.toml", Path::new("."))
}

fn expect_error(body: &str, needle: &str, words: &[&str]) {
    let text = format!("{HEAD}{body}");
    let err = parse(body).expect_err("the scene should not load");
    let SceneError::Parse {
        path,
        line,
        message,
        ..
    } = &err
    else {
        panic!("not a Parse error: {err:?}")
    };
    assert_eq!(path, "test.toml");
    let want = text[..text.find(needle).unwrap()].matches('\n').count() + 1;
    assert_eq!(*line, want, "wrong line for {needle:?}: {err}");
    for w in words {
        assert!(message.contains(w), "{message:?} lacks {w:?}");
    }
}

#[test]
fn the_tables_set_every_effect() {
    let s = parse(
        "[render.camera_blur]\nshutter = 0.25\nsamples = 6\niterative = false\n\n\
         [render.object_blur]\nenabled = false\nthreshold_px = 1.5\n\n\
         [render.sun_shafts]\nintensity = 0.8\ndownsample = 2\n",
    )
    .expect("valid settings");
    let r = s.settings;
    assert_eq!(
        (
            r.camera_blur.shutter,
            r.camera_blur.samples,
            r.camera_blur.iterative
        ),
        (0.25, 6, false)
    );
    assert!(r.camera_blur.enabled, "absent keys keep their defaults");
    assert_eq!(
        (r.object_blur.enabled, r.object_blur.threshold_px),
        (false, 1.5)
    );
    assert_eq!((r.sun_shafts.intensity, r.sun_shafts.downsample), (0.8, 2));
}

#[test]
fn out_of_range_values_are_located_errors() {
    expect_error(
        "[render.camera_blur]\njitter = 1.0\nshutter = 1.5\n",
        "shutter = 1.5",
        &["camera_blur.shutter", "1.5"],
    );
    expect_error(
        "[render.object_blur]\nmax_passes = 3\n",
        "max_passes = 3",
        &["object_blur.max_passes"],
    );
    expect_error(
        "[render.sun_shafts]\nintensity = 0.5\n\ndensity = 1.0\n",
        "density = 1.0",
        &["sun_shafts.density"],
    );
    expect_error(
        "[render.sun_shafts]\ndownsample = 0\n",
        "downsample = 0",
        &["sun_shafts.downsample"],
    );
}

#[test]
fn unknown_keys_and_wrong_types_are_located_errors() {
    expect_error(
        "[render.camera_blur]\nshuter = 0.5\n",
        "shuter",
        &["shuter"],
    );
    expect_error(
        "[render.sun_shafts]\nsamples = \"eight\"\n",
        "samples =",
        &[],
    );
    expect_error("[render.camera_blur]\nwater = 1.0\n", "water =", &[]);
}
