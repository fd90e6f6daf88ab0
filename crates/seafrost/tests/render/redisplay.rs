//! `Renderer::redisplay`: the display part of the schedule (bloom, exposure, tonemap, grade,
//! FXAA) run again on the last frame's HDR image with new settings gives, to the byte, what a
//! renderer with those settings from the start draws: after plain frames in motion and after
//! the motion-blur reference. And it refuses when there is nothing to display.

use crate::common;

use seafrost::post::motion_blur::reference;
use seafrost::post::tonemap::Tonemapper;
use seafrost::render::{FrameInput, RenderError, RenderSettings, Renderer};
use seafrost::scene::Scene;

const SIZE: (u32, u32) = (160, 90);
const TIME: f32 = 4.0;

/// The display's settings changed: a fixed exposure, another tonemapper, no bloom.
fn displayed_otherwise(mut s: RenderSettings) -> RenderSettings {
    s.exposure.auto = false;
    s.exposure.fixed_ev = 13.5;
    s.tonemapper = Tonemapper::Hable;
    s.bloom.enabled = false;
    s
}

/// Three frames of the scene's own flight up to `TIME`, or the motion reference of the last
/// one (4 sub-frames) after two plain frames.
fn render(
    gpu: &seafrost::gpu::Gpu,
    scene: &Scene,
    s: RenderSettings,
    reference_k: Option<u32>,
) -> Renderer {
    let mut r = Renderer::new(gpu, scene, SIZE, s).expect("Renderer::new");
    for back in [2.0f32, 1.0] {
        let input = FrameInput::from_scene(scene, TIME - back / 30.0, 0, 30.0, false);
        r.render(gpu, scene, &input).expect("render");
    }
    let input = FrameInput::from_scene(scene, TIME, 0, 30.0, false);
    match reference_k {
        Some(k) => {
            let subs = reference::subframes(&input, k, r.settings.camera_blur.shutter, |t| {
                scene.camera_at(t)
            });
            r.render_motion_reference(gpu, scene, &subs)
                .expect("reference");
        }
        None => r.render(gpu, scene, &input).expect("render"),
    }
    common::assert_no_gpu_errors(gpu);
    r
}

#[test]
fn redisplay_with_new_display_settings_is_a_frame_rendered_with_them() {
    let gpu = common::gpu();
    let scene = seafrost::testbed::harbour();
    let base = common::image_settings();
    for reference_k in [None, Some(4)] {
        let mut r = render(&gpu, &scene, base.clone(), reference_k);
        let first = common::read_output_rgb8(&gpu, &r);
        r.settings = displayed_otherwise(base.clone());
        r.redisplay(&gpu, &scene).expect("redisplay");
        common::assert_no_gpu_errors(&gpu);
        let again = common::read_output_rgb8(&gpu, &r);
        let fresh = render(&gpu, &scene, displayed_otherwise(base.clone()), reference_k);
        let direct = common::read_output_rgb8(&gpu, &fresh);
        let what = if reference_k.is_some() {
            "the motion reference"
        } else {
            "a frame in motion"
        };
        assert_ne!(first, again, "{what}: the new settings changed nothing");
        // The statistics say which passes ran as a frame with those settings does.
        let ran = |r: &Renderer| {
            let mut v: Vec<(String, bool)> = r
                .stats
                .passes
                .iter()
                .map(|p| (p.name.clone(), p.ran))
                .collect();
            v.sort();
            v
        };
        let skipped = |r: &Renderer| {
            let mut v = r.stats.skipped.clone();
            v.sort();
            v
        };
        // (After the motion reference a fresh renderer's list also has the display nodes
        // its sub-frames skipped, so only plain frames compare.)
        if reference_k.is_none() {
            assert_eq!(ran(&r), ran(&fresh), "{what}: passes run");
            assert_eq!(skipped(&r), skipped(&fresh), "{what}: passes skipped");
        }
        let differing = again.iter().zip(&direct).filter(|(a, b)| a != b).count();
        assert_eq!(
            differing, 0,
            "{what}: {differing} channels differ from a renderer with those settings"
        );
    }
}

#[test]
fn redisplay_needs_a_frame_at_the_current_size() {
    let gpu = common::gpu();
    let scene = seafrost::testbed::harbour();
    let mut r = Renderer::new(&gpu, &scene, SIZE, common::image_settings()).expect("Renderer::new");
    let nothing = |e: Result<(), RenderError>| match e {
        Err(RenderError::Settings(m)) => assert!(m.contains("no frame rendered"), "{m}"),
        other => panic!("expected a settings error, got {other:?}"),
    };
    nothing(r.redisplay(&gpu, &scene));
    let input = FrameInput::from_scene(&scene, TIME, 0, 30.0, false);
    r.render(&gpu, &scene, &input).expect("render");
    r.redisplay(&gpu, &scene).expect("redisplay after a frame");
    r.resize(&gpu, (SIZE.0 / 2, SIZE.1 / 2)).expect("resize");
    nothing(r.redisplay(&gpu, &scene));
    // Invalid settings are refused, as by `render`.
    r.render(&gpu, &scene, &input).expect("render");
    r.settings.exposure.fixed_ev = f32::NAN;
    r.settings.exposure.auto = false;
    assert!(matches!(
        r.redisplay(&gpu, &scene),
        Err(RenderError::Settings(_))
    ));
    common::assert_no_gpu_errors(&gpu);
}
