//! No leak: a bright block sliding behind a static pillar (`testbed::occluded_mover`) must not
//! smear onto the pillar. The pillar's pixels (by object id) stay exactly as in the sharp
//! frame, while the block's smear is visible beside it. The seed's gather uses the instance id
//! for this; ours also ignores taps on nearer, other surfaces and dilates only where the world
//! is behind the moving surface.

use crate::common;

use seafrost::gpu::readback;
use seafrost::render::{FrameInput, RenderSettings, Renderer};
use seafrost::testbed;

#[test]
fn a_mover_behind_a_static_pillar_does_not_leak_onto_it() {
    let gpu = common::gpu();
    let scene = testbed::occluded_mover(60.0);
    let pose = scene.camera_at(0.0);
    let mut s = RenderSettings::default();
    s.object_blur.max_length = 0.3;
    let mut off = s.clone();
    off.object_blur.enabled = false;
    // t = 1.98: the block (x = −1.2 m) is half hidden behind the pillar.
    let input = FrameInput {
        time: 1.98,
        dt: 1.0 / 30.0,
        camera: pose,
        prev_camera: pose,
        frame_index: 0,
    };
    let render = |s: RenderSettings| {
        let mut r = Renderer::new(&gpu, &scene, (common::W, common::H), s).expect("Renderer::new");
        r.render(&gpu, &scene, &input).expect("render");
        common::assert_no_gpu_errors(&gpu);
        r
    };
    let rb = render(s);
    assert!(
        rb.stats
            .passes
            .iter()
            .any(|p| p.name == "post.object_blur.gather" && p.ran)
    );
    let blurred = common::read_hdr(&gpu, &rb);
    let ids = readback::read_r32(&gpu, &rb.targets().id).unwrap();
    let sharp = common::read_hdr(&gpu, &render(off));
    // Drawable ids are object index + 1: the pillar is object 0, the block object 1.
    let (pillar, block) = (1u32, 2u32);
    let mut pillar_px = 0;
    let mut worst: f32 = 0.0;
    let mut smeared = 0;
    let mut block_px = 0;
    for i in 0..ids.len() {
        if ids[i] == pillar {
            pillar_px += 1;
            for c in 0..3 {
                worst = worst.max((blurred[i][c] - sharp[i][c]).abs());
            }
        } else if ids[i] == 0 && blurred[i][0] > 0.2 {
            // Black sky now showing the block's orange smear.
            smeared += 1;
        } else if ids[i] == block {
            block_px += 1;
        }
    }
    eprintln!(
        "pillar pixels: {pillar_px}, largest change on the pillar: {worst:e}; block pixels: {block_px}; sky pixels smeared: {smeared}"
    );
    assert!(
        pillar_px > 1000 && block_px > 100,
        "the scene is not framed as intended"
    );
    assert!(worst <= 1e-6, "the block leaked onto the pillar by {worst}");
    assert!(
        smeared > 100,
        "the block did not blur ({smeared} smeared pixels)"
    );
}
