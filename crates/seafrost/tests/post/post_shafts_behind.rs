//! Sun shafts fade with the sun's position: with the sun behind the camera the effect records
//! nothing (`post.sun_shafts` does not run) and the HDR image is bit-identical to a render with
//! shafts off; facing the sun it runs and brightens the image around it.

use crate::common;

use glam::Vec3;
use seafrost::render::{FrameInput, RenderSettings, Renderer};
use seafrost::testbed;

struct Shot {
    hdr: Vec<[f32; 4]>,
    ran: bool,
}

fn shoot(toward_sun: bool, shafts: bool) -> Shot {
    let gpu = common::gpu();
    let scene = testbed::courtyard(0);
    let time = 1.0;
    let sun = scene.sun.direction_at(time);
    let p = Vec3::new(0.0, 1.5, 0.0);
    let flat = Vec3::new(sun.x, 0.0, sun.z).normalize();
    // Face the sun (a little below it, so posts occlude it), or turn the back on it.
    let dir = if toward_sun {
        (sun - Vec3::Y * 0.15).normalize()
    } else {
        -flat
    };
    let pose = testbed::look(p, p + dir * 10.0);
    let mut s = RenderSettings::default();
    s.sun_shafts.enabled = shafts;
    let input = FrameInput {
        time,
        dt: 1.0 / 30.0,
        camera: pose,
        prev_camera: pose,
        frame_index: 0,
    };
    let mut r = Renderer::new(&gpu, &scene, (common::W, common::H), s).expect("Renderer::new");
    r.render(&gpu, &scene, &input).expect("render");
    common::assert_no_gpu_errors(&gpu);
    Shot {
        hdr: common::read_hdr(&gpu, &r),
        ran: r
            .stats
            .passes
            .iter()
            .any(|p| p.name == "post.sun_shafts" && p.ran),
    }
}

#[test]
fn with_the_sun_behind_the_camera_there_are_no_shafts() {
    let behind = shoot(false, true);
    assert!(
        !behind.ran,
        "post.sun_shafts ran with the sun behind the camera"
    );
    let off = shoot(false, false);
    assert!(
        behind.hdr == off.hdr,
        "the image changed with the sun behind the camera"
    );
}

#[test]
fn facing_the_sun_the_shafts_run_and_add_light() {
    let on = shoot(true, true);
    let off = shoot(true, false);
    assert!(on.ran, "post.sun_shafts did not run facing the sun");
    let mean = |h: &[[f32; 4]]| h.iter().map(|p| p[0] + p[1] + p[2]).sum::<f32>() / h.len() as f32;
    let (a, b) = (mean(&on.hdr), mean(&off.hdr));
    eprintln!("mean HDR facing the sun: shafts {a:.3}, no shafts {b:.3}");
    assert!(a > b * 1.01, "the shafts added nothing: {a} vs {b}");
}
