//! The water's own screen motion (`water.surface`'s second target, which camera blur and TAA
//! add to their reprojection of the depth), against a CPU twin.
//!
//! The twin: for a pixel where the GPU saw water, march the pixel's ray to the CPU surface of
//! the frame (`Renderer::water_surface`), take the grid point under that surface point, move it
//! by the previous frame's displacement (`Renderer::water_surface_prev`, the same FFT frame at
//! t − dt) and project both points with the frame's view-projection. The default spectrum is
//! symmetric, so its slope pattern does not drift (`textures::pattern_drift` is 0) and the
//! motion is the displacement's alone.
//!
//! The frame is at 2 fps (dt = 0.5 s), so that the surface moves several pixels.

use crate::common::{self, H, W};
use crate::transparent_water::pool;
use glam::{Vec2, Vec3};
use seafrost::gpu::readback;
use seafrost::render::{FrameInput, RenderSettings, Renderer};
use seafrost::water::Waves;
use seafrost_ocean::WaterSurface;

const DT: f32 = 0.5;
const TIME: f32 = 4.0;

/// The first point where `origin + t·dir` goes under the surface, by marching and bisection.
fn hit_surface(s: &impl WaterSurface, origin: Vec3, dir: Vec3) -> Option<Vec3> {
    let below = |t: f32| {
        let p = origin + dir * t;
        p.y - s.height_at(p.x, p.z)
    };
    let (mut a, mut t) = (0.0f32, 0.05f32);
    while t < 200.0 {
        if below(t) < 0.0 {
            let mut b = t;
            for _ in 0..40 {
                let m = 0.5 * (a + b);
                if below(m) < 0.0 {
                    b = m;
                } else {
                    a = m;
                }
            }
            return Some(origin + dir * (0.5 * (a + b)));
        }
        a = t;
        t += 0.05;
    }
    None
}

#[test]
fn the_waters_screen_motion_matches_its_cpu_twin() {
    let gpu = common::gpu();
    let scene = pool(None);
    let mut st = RenderSettings::default();
    st.camera_blur.enabled = false;
    st.object_blur.enabled = false;
    st.water.reflection = false;
    let mut r = Renderer::new(&gpu, &scene, (W, H), st).expect("renderer");
    let pose = scene.camera_at(TIME);
    let input = FrameInput {
        time: TIME,
        dt: DT,
        camera: pose,
        prev_camera: pose,
        frame_index: 0,
    };
    r.render(&gpu, &scene, &input).expect("render");
    common::assert_no_gpu_errors(&gpu);
    let motion = readback::read_rgba_f32(&gpu, r.water_motion().expect("water motion"))
        .expect("read back the water's motion");
    common::assert_no_gpu_errors(&gpu);

    let now = r.water_surface().expect("water");
    let Waves::Fft(before) = r.water_surface_prev().expect("water").waves else {
        panic!("the default water is the FFT ocean");
    };
    let vp = common::view_proj(&scene, &pose, (W, H));
    let inv = vp.inverse();
    let screen = |p: Vec3| {
        let c = vp * p.extend(1.0);
        let ndc = c.truncate().truncate() / c.w;
        Vec2::new(ndc.x * 0.5 * W as f32, -ndc.y * 0.5 * H as f32)
    };

    let (mut errors, mut lengths) = (Vec::new(), Vec::new());
    let mut without_water = 0;
    for y in (H / 2 + 6..H).step_by(6) {
        for x in (4..W).step_by(8) {
            let m = motion[(y * W + x) as usize];
            let (origin, dir) = common::pixel_ray(inv, x, y, (W, H));
            let Some(hit) = hit_surface(&now, origin, dir) else {
                continue;
            };
            if m[2] < 0.5 {
                without_water += 1;
                continue;
            }
            let g = now.sample(hit.x, hit.z).grid_point;
            let p = before.displaced_point(g[0], g[1]);
            let was = Vec3::from(p);
            let cpu = screen(hit) - screen(was);
            let gpu_px = Vec2::new(m[0] * W as f32, m[1] * H as f32);
            errors.push((gpu_px - cpu).length());
            lengths.push(cpu.length());
            assert!(m.iter().all(|v| v.is_finite()), "pixel ({x}, {y}): {m:?}");
        }
    }
    assert!(
        errors.len() > 200,
        "the water fills the lower half: {} samples",
        errors.len()
    );
    assert!(
        without_water * 50 < errors.len(),
        "{without_water} pixels over the CPU surface carry no water motion"
    );
    let median = |v: &mut Vec<f32>| {
        v.sort_by(f32::total_cmp);
        v[v.len() / 2]
    };
    let p90 = |v: &Vec<f32>| v[v.len() * 9 / 10];
    let (me, ml) = (median(&mut errors), median(&mut lengths));
    let (e90, l90) = (p90(&errors), p90(&lengths));
    eprintln!(
        "water motion, {} samples: |motion| median {ml:.2} px (p90 {l90:.2}), GPU − CPU median \
         {me:.3} px (p90 {e90:.3})",
        errors.len()
    );
    assert!(ml > 0.5, "the surface moves on screen: median {ml} px");
    // The GPU interpolates the motion linearly across the grid's triangles; the twin evaluates
    // the bilinear displacement at the exact point (measured: median 0.08 px, p90 0.31 px,
    // of 13 and 19 px, on both backends).
    assert!(
        me < 0.02 * ml,
        "median error {me} px against {ml} px of motion"
    );
    assert!(
        e90 < 0.05 * l90,
        "p90 error {e90} px against {l90} px of motion"
    );
}
