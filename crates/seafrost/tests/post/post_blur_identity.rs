//! Zero motion is the identity: when nothing moves, the blur passes are skipped (they record
//! nothing, so the HDR image is bit-identical to a render with the blurs switched off), and
//! with a zero shutter even a moving camera and moving objects leave the image unchanged.

use crate::common;

use glam::Vec3;
use seafrost::render::{FrameInput, RenderSettings, Renderer};
use seafrost::scene::Scene;
use seafrost::testbed;

fn ran(r: &Renderer, name: &str) -> bool {
    r.stats.passes.iter().any(|p| p.name == name && p.ran)
}

fn hdr_of(
    gpu: &seafrost::gpu::Gpu,
    scene: &Scene,
    s: RenderSettings,
    input: &FrameInput,
) -> (Vec<[f32; 4]>, Renderer) {
    let mut r = Renderer::new(gpu, scene, (common::W, common::H), s).expect("Renderer::new");
    r.render(gpu, scene, input).expect("render");
    common::assert_no_gpu_errors(gpu);
    (common::read_hdr(gpu, &r), r)
}

fn blurs_off() -> RenderSettings {
    let mut s = RenderSettings::default();
    s.camera_blur.enabled = false;
    s.object_blur.enabled = false;
    s
}

#[test]
fn a_still_scene_skips_both_blurs_and_is_unchanged() {
    let gpu = common::gpu();
    // Nothing in the yard moves; the camera holds still.
    let scene = testbed::first_person_yard();
    let input = FrameInput::from_scene(&scene, 1.0, 0, 30.0, true);
    let (on, r) = hdr_of(&gpu, &scene, RenderSettings::default(), &input);
    for name in [
        "post.camera_blur",
        "post.object_blur.velocity",
        "post.object_blur.mask",
        "post.object_blur.dilate",
        "post.object_blur.gather",
    ] {
        assert!(!ran(&r, name), "{name} ran on a still frame");
    }
    let (off, _) = hdr_of(&gpu, &scene, blurs_off(), &input);
    assert!(on == off, "the image changed although nothing moved");
}

#[test]
fn a_static_camera_never_runs_camera_blur_while_objects_move() {
    let gpu = common::gpu();
    // The courtyard's spinner and mover keep moving; the camera holds still (--static-camera).
    let scene = testbed::courtyard(2);
    let mut r = Renderer::new(
        &gpu,
        &scene,
        (common::W, common::H),
        RenderSettings::default(),
    )
    .expect("Renderer::new");
    let mut camera_frames = 0;
    let mut object_frames = 0;
    for i in 0..4 {
        let input = FrameInput::from_scene(&scene, 1.0, i, 30.0, true);
        r.render(&gpu, &scene, &input).expect("render");
        camera_frames += ran(&r, "post.camera_blur") as u32;
        object_frames += ran(&r, "post.object_blur.gather") as u32;
    }
    common::assert_no_gpu_errors(&gpu);
    assert_eq!(
        camera_frames, 0,
        "post.camera_blur ran under a static camera"
    );
    assert_eq!(
        object_frames, 4,
        "object blur should run while the spinner moves"
    );
}

#[test]
fn a_zero_shutter_is_the_identity_even_in_motion() {
    let gpu = common::gpu();
    let scene = testbed::courtyard(2);
    let mut input = FrameInput::from_scene(&scene, 2.0, 0, 30.0, false);
    // A fast turn on top of the scene's own motion.
    input.prev_camera = testbed::look(
        input.camera.position,
        input.camera.target + Vec3::new(3.0, 0.0, 0.0),
    );
    let mut zero = RenderSettings::default();
    zero.camera_blur.shutter = 0.0;
    let (a, r) = hdr_of(&gpu, &scene, zero, &input);
    assert!(!ran(&r, "post.camera_blur") && !ran(&r, "post.object_blur.velocity"));
    let (b, _) = hdr_of(&gpu, &scene, blurs_off(), &input);
    assert!(a == b, "a zero shutter changed the image");
    // With the default shutter the same frame does blur (the test can fail).
    let (c, r) = hdr_of(&gpu, &scene, RenderSettings::default(), &input);
    assert!(ran(&r, "post.camera_blur") && ran(&r, "post.object_blur.gather"));
    assert!(c != b, "blur changed nothing");
}
