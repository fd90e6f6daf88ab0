//! First-person mask: a lantern held by the camera (`first_person`, `testbed::first_person_yard`)
//! stays sharp while the camera turns fast and the world blurs. Camera blur's depth mask gives
//! pixels nearer than `near_mask` no velocity (the seed's "if current pixel depth < nearby
//! threshold write 0") and keeps their unblurred colour; the lantern is not drawn by object blur
//! because its view-space transform did not change.
//!
//! The counter-test turns the mask off (`near_mask` = 0): the lantern then blurs, so the test
//! can tell.

use crate::common;

use seafrost::gpu::readback;
use seafrost::render::{FrameInput, RenderSettings, Renderer};
use seafrost::testbed;

struct Frame {
    hdr: Vec<[f32; 4]>,
    ids: Vec<u32>,
    camera_blur: bool,
}

fn render(s: RenderSettings) -> Frame {
    let gpu = common::gpu();
    let scene = testbed::first_person_yard();
    let pose = scene.camera_at(0.0);
    // Turn left at 4 rad/s: ≈ 10 px of blur at the image centre, more toward the edges.
    let turn = |a: f32| {
        let d = (pose.target - pose.position).normalize();
        let r = glam::Quat::from_rotation_y(a) * d;
        testbed::look(pose.position, pose.position + r * 10.0)
    };
    let input = FrameInput {
        time: 1.0,
        dt: 1.0 / 30.0,
        camera: turn(0.0),
        prev_camera: turn(-4.0 / 30.0),
        frame_index: 0,
    };
    let mut r = Renderer::new(&gpu, &scene, (common::W, common::H), s).expect("Renderer::new");
    r.render(&gpu, &scene, &input).expect("render");
    common::assert_no_gpu_errors(&gpu);
    Frame {
        hdr: common::read_hdr(&gpu, &r),
        ids: readback::read_r32(&gpu, &r.targets().id).unwrap(),
        camera_blur: r
            .stats
            .passes
            .iter()
            .any(|p| p.name == "post.camera_blur" && p.ran),
    }
}

/// (largest change on the lantern, mean change over the world's surfaces).
fn changes(a: &Frame, b: &Frame, lantern: u32) -> (f32, f32, usize) {
    let mut worst: f32 = 0.0;
    let (mut sum, mut n, mut lantern_px) = (0.0, 0, 0);
    for i in 0..a.ids.len() {
        let d = (0..3)
            .map(|c| (a.hdr[i][c] - b.hdr[i][c]).abs())
            .fold(0.0, f32::max);
        if a.ids[i] == lantern {
            worst = worst.max(d);
            lantern_px += 1;
        } else if a.ids[i] != 0 {
            sum += d;
            n += 1;
        }
    }
    (worst, sum / n.max(1) as f32, lantern_px)
}

#[test]
fn a_first_person_lantern_stays_sharp_while_the_world_blurs() {
    let scene = testbed::first_person_yard();
    let lantern = scene
        .objects
        .iter()
        .position(|o| o.first_person)
        .expect("the yard has a lantern") as u32
        + 1;
    let mut off = RenderSettings::default();
    off.camera_blur.enabled = false;
    let sharp = render(off);
    let blurred = render(RenderSettings::default());
    assert!(blurred.camera_blur, "camera blur did not run");
    let (worst, world, lantern_px) = changes(&blurred, &sharp, lantern);
    eprintln!("lantern: {lantern_px} px, largest change {worst:e}; world: mean change {world:.4}");
    assert!(lantern_px > 100, "the lantern is not in view");
    assert!(worst == 0.0, "the lantern changed by {worst}");
    assert!(world > 0.01, "the world did not blur ({world})");

    // Without the mask the lantern smears.
    let mut unmasked = RenderSettings::default();
    unmasked.camera_blur.near_mask = 0.0;
    unmasked.camera_blur.mask_ramp = 0.0;
    let (worst_unmasked, _, _) = changes(&render(unmasked), &sharp, lantern);
    eprintln!("without the mask the lantern changes by up to {worst_unmasked:.3}");
    assert!(
        worst_unmasked > 0.5,
        "the mask test cannot fail: {worst_unmasked}"
    );
}
