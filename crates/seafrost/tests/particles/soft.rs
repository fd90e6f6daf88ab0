//! Soft particles: the fade of `particles.draw` against the Depth target matches the CPU
//! formula (`particles::cpu::soft_fade`, Lorach's contrast curve over `soft_distance` m).
//!
//! One large additive, unlit sprite stands over a black ground plane seen at an angle, so
//! that the ground passes behind and through it. Three frames: without the emitter, with a
//! hard cut (`soft_distance` 0) and with a soft one. With additive blending each frame's HDR
//! minus the first is the sprite's own contribution; the soft one over the hard one is the
//! fade alone (the sprite's shape, colour and fog divide out). It is compared per pixel with
//! `soft_fade(linear_depth(depth), view distance of the sprite, soft_distance)` from the
//! Depth target read back.

use crate::common::{assert_no_gpu_errors, gpu};
use glam::Vec3;
use seafrost::gpu::readback;
use seafrost::particles::cpu;
use seafrost::render::{FrameInput, RenderSettings, Renderer};
use seafrost::scene::emitter::{Blend, Emitter, OnWater};
use seafrost::scene::{Camera, CameraPath, Material, MeshData, Object, Scene, Sun};

const CAMERA: Vec3 = Vec3::new(0.0, 3.0, 6.0);
const TARGET: Vec3 = Vec3::new(0.0, 0.6, 0.0);
const SOFT: f32 = 1.5;

fn scene(soft: Option<f32>) -> Scene {
    let mut s = Scene {
        name: "soft".into(),
        ..Default::default()
    };
    s.sea.enabled = false;
    s.sun = Sun {
        intensity: 0.0,
        ..Default::default()
    };
    s.camera = Camera {
        fov_y_deg: 60.0,
        near: 0.1,
        far: 500.0,
        fps: 30.0,
        path: CameraPath::fixed(CAMERA, TARGET),
    };
    let ground = s.add_mesh(MeshData::plane("ground", 40.0, 4));
    let black = s.add_material(Material {
        name: "black".into(),
        base_color: [0.0, 0.0, 0.0, 1.0],
        ..Default::default()
    });
    s.add_object(Object {
        name: "ground".into(),
        mesh: ground,
        material: black,
        ..Default::default()
    });
    if let Some(d) = soft {
        s.emitters.push(Emitter {
            position: TARGET.to_array(),
            rate: 1.0,
            lifetime: 10.0,
            velocity: [0.0; 3],
            velocity_spread: 0.0,
            gravity: [0.0; 3],
            drag: 0.0,
            size: [4.0, 4.0],
            color_start: [8.0, 8.0, 8.0, 1.0],
            color_end: [8.0, 8.0, 8.0, 1.0],
            lit: 0.0,
            blend: Blend::Additive,
            soft_distance: d,
            on_water: OnWater::Ignore,
            ..Default::default()
        });
    }
    s
}

/// HDR green channel of one frame at t = 2 s (the particle born at 1 s).
fn render(gpu: &seafrost::gpu::Gpu, s: &Scene, size: (u32, u32)) -> Vec<f32> {
    let mut r = Renderer::new(gpu, s, size, RenderSettings::default()).unwrap();
    let input = FrameInput::from_scene(s, 2.0, 0, 30.0, true);
    r.render(gpu, s, &input).unwrap();
    assert_no_gpu_errors(gpu);
    let hdr = readback::read_rgba_f32(gpu, r.hdr()).unwrap();
    hdr.iter().map(|p| p[1]).collect()
}

/// The view distance (along the camera's axis) of the ground y = 0 through the centre of
/// pixel (x, y), infinite where the ray misses it: what the Depth target holds, linearized,
/// computed from the camera alone (GL cannot copy a depth texture back).
fn ground_view_distance(x: u32, y: u32, size: (u32, u32)) -> f32 {
    let fwd = (TARGET - CAMERA).normalize();
    let right = fwd.cross(Vec3::Y).normalize();
    let up = right.cross(fwd);
    let t = (30.0f32).to_radians().tan();
    let aspect = size.0 as f32 / size.1 as f32;
    let nx = (x as f32 + 0.5) / size.0 as f32 * 2.0 - 1.0;
    let ny = 1.0 - (y as f32 + 0.5) / size.1 as f32 * 2.0;
    let dir = fwd + right * (nx * t * aspect) + up * (ny * t);
    if dir.y >= 0.0 {
        return f32::INFINITY;
    }
    // dir's component along fwd is 1: the ray parameter is the view distance
    -CAMERA.y / dir.y
}

/// Stated tolerance: 0.01 on the fade, where the hard sprite adds at least 2 (the HDR target
/// is 16-bit float: 8 · 2⁻¹¹ of rounding over a contribution of 2).
#[test]
fn fade_matches_the_cpu_formula() {
    let gpu = gpu();
    let size = (160, 90);
    let base = render(&gpu, &scene(None), size);
    let hard = render(&gpu, &scene(Some(0.0)), size);
    let soft = render(&gpu, &scene(Some(SOFT)), size);
    let scene_z = |i: usize| ground_view_distance(i as u32 % size.0, i as u32 / size.0, size);
    let fwd = (TARGET - CAMERA).normalize();
    let particle = (TARGET - CAMERA).dot(fwd);
    let (mut checked, mut partial, mut worst) = (0, 0, 0.0f32);
    for i in 0..base.len() {
        let h = hard[i] - base[i];
        if h < 2.0 {
            continue;
        }
        let got = (soft[i] - base[i]) / h;
        let want = cpu::soft_fade(scene_z(i), particle, SOFT);
        worst = worst.max((got - want).abs());
        checked += 1;
        if want > 0.1 && want < 0.9 {
            partial += 1;
        }
    }
    eprintln!("{checked} pixels checked, {partial} partly faded, worst |Δ| {worst:.4}");
    assert!(checked > 500 && partial > 100, "{checked} / {partial}");
    assert!(worst < 0.01, "worst fade error {worst}");
    // and behind the ground the sprite is gone
    let hidden = (0..base.len())
        .filter(|&i| scene_z(i) < particle - 0.05 && (hard[i] - base[i]).abs() > 1e-3)
        .count();
    assert_eq!(hidden, 0, "pixels of the sprite behind the ground");
}
