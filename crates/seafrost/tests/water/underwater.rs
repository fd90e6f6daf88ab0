//! Underwater: the medium against its CPU twin, Snell's window from below, the per-pixel
//! waterline against the CPU wave height at the near plane, and the passes' skips.
//!
//! All run the real renderer on a deep pool (sea at 0, a floor 40 m down and 400 m wide, a
//! noon sun), reading back the HDR colour (before exposure and tonemapping).
//!
//! * `horizontal_view_converges_to_the_in_scatter_colour`: from 3 m and 12 m down, looking
//!   horizontally, the pixel at the horizon sees 10 km of water: its colour equals the CPU
//!   twin's `Medium::inscatter` over that ray (2 % per channel), and it is darker deeper.
//! * `snells_window_from_below`: looking up from 4 m at a calm sea (1 m/s wind, no
//!   detail normals), the surface is bright inside Snell's
//!   window (view angles under 35° from the vertical) and, where total internal reflection
//!   holds (over 58°), at least 4× darker with no pixel as bright as half the window's median.
//! * `waterline_follows_the_wave_height_at_the_near_plane`: with the camera at the surface of
//!   a wavy sea, the pixels that `water.underwater` changes are exactly those whose near-plane
//!   point lies under the CPU's surface (`WaterSurface::height_at`, the physics query):
//!   column by column the waterline is within 1 pixel of the CPU's.
//! * `underwater_passes_skip_above_the_water`: a camera 5 m up records neither
//!   `water.underwater` nor `water.god_rays`; under the water both run.

use crate::common;

use glam::{Mat4, Vec3, Vec4};
use seafrost::gpu::readback;
use seafrost::render::{FrameInput, RenderSettings, Renderer};
use seafrost::scene::{Camera, CameraPath, Material, MeshData, Object, Scene, Sun, Transform};
use seafrost::water::underwater::WaterType;
use seafrost_ocean::WaterSurface;

pub(super) const W: u32 = 320;
pub(super) const H: u32 = 180;

pub(super) fn pool(camera: Vec3, target: Vec3, fov: f32) -> Scene {
    let mut s = Scene {
        name: "deep pool".into(),
        ..Default::default()
    };
    s.sea.enabled = true;
    s.sea.level = 0.0;
    let floor = s.add_mesh(MeshData::plane("floor", 400.0, 8));
    let sand = s.add_material(Material {
        name: "sand".into(),
        base_color: [0.6, 0.55, 0.45, 1.0],
        roughness: 0.9,
        ..Default::default()
    });
    s.add_object(Object {
        name: "floor".into(),
        mesh: floor,
        material: sand,
        transform: Transform::from_translation(Vec3::new(0.0, -40.0, 0.0)),
        ..Default::default()
    });
    s.sun = Sun {
        time_of_day: 12.0,
        ..Default::default()
    };
    s.camera = Camera {
        fov_y_deg: fov,
        near: 0.1,
        far: 2000.0,
        fps: 30.0,
        path: CameraPath::fixed(camera, target),
    };
    s
}

pub(super) fn settings(wind: f32) -> RenderSettings {
    let mut s = RenderSettings::default();
    s.water.ocean.wind_speed = wind as f64;
    s.water.caustics = false;
    s.water.foam_waves = false;
    s.water.foam_shore = false;
    s.underwater.water_type = WaterType::ClearOcean;
    s.underwater.god_rays = false;
    s.underwater.distortion = 0.0;
    s.underwater.meniscus_width = 0.0;
    s.sun_shafts.enabled = false;
    s.camera_blur.enabled = false;
    s.object_blur.enabled = false;
    s.sky.fog_density = 0.0;
    s
}

pub(super) struct Frame {
    pub(super) hdr: Vec<[f32; 4]>,
    skipped: Vec<String>,
}

pub(super) fn render(scene: &Scene, s: RenderSettings) -> (Frame, Renderer) {
    let gpu = common::gpu();
    let mut r = Renderer::new(&gpu, scene, (W, H), s).expect("renderer");
    let input = FrameInput::from_scene(scene, 0.0, 0, 30.0, true);
    r.render(&gpu, scene, &input).expect("render");
    common::assert_no_gpu_errors(&gpu);
    let hdr = readback::read_rgba_f32(&gpu, r.hdr()).expect("readback");
    if let Some(dir) = std::env::var_os("UNDERWATER_PNG") {
        let rgba = readback::read_rgba8(&gpu, r.output()).expect("readback");
        let path =
            std::path::Path::new(&dir).join(format!("{}.png", scene.camera_at(0.0).position.y));
        image::save_buffer(path, &rgba, W, H, image::ExtendedColorType::Rgba8).expect("png");
    }
    let skipped = r.stats.skipped.clone();
    (Frame { hdr, skipped }, r)
}

pub(super) fn px(f: &Frame, x: u32, y: u32) -> Vec3 {
    let c = f.hdr[(y * W + x) as usize];
    Vec3::new(c[0], c[1], c[2])
}

pub(super) fn luma(c: Vec3) -> f32 {
    c.dot(Vec3::new(0.2126, 0.7152, 0.0722))
}

/// The view ray of pixel (x, y)'s centre and its point on the near plane.
pub(super) fn pixel_ray(scene: &Scene, x: u32, y: u32) -> (Vec3, Vec3) {
    let input = FrameInput::from_scene(scene, 0.0, 0, 30.0, true);
    let v = seafrost::render::prepare::view(scene, &input, (W, H), Mat4::IDENTITY);
    let inv = v.view_proj.inverse();
    let ndc = Vec4::new(
        (x as f32 + 0.5) / W as f32 * 2.0 - 1.0,
        1.0 - (y as f32 + 0.5) / H as f32 * 2.0,
        1.0,
        1.0,
    );
    let p = inv * ndc;
    let near = p.truncate() / p.w;
    ((near - v.position).normalize(), near)
}

/// The light entering the water in this scene at t = 0, as the frame uniform has it.
fn surface_light(scene: &Scene, s: &RenderSettings) -> Vec3 {
    let sun = seafrost::render::prepare::sun(scene, &s.sky, 0.0);
    seafrost::water::underwater::medium::surface_light(
        sun.ambient[0],
        s.sky.ambient,
        sun.color,
        sun.dir,
        sun.lit,
    )
}

#[test]
fn horizontal_view_converges_to_the_in_scatter_colour() {
    let mut colours = Vec::new();
    let mut worst = 0.0f32;
    for depth in [3.0f32, 12.0] {
        let cam = Vec3::new(0.0, -depth, 0.0);
        let scene = pool(cam, cam + Vec3::new(0.0, 0.0, -10.0), 50.0);
        let s = settings(4.0);
        let medium = s.underwater.medium(&s.water);
        let e0 = surface_light(&scene, &s);
        let (f, r) = render(&scene, s);
        assert!(!f.skipped.iter().any(|n| n == "water.underwater"));
        let waves = r.water_surface().expect("water");
        // The row just under the horizon: its rays go slightly down and never reach the floor
        // within the grid's and the floor's extent (the sky stands for 10 km of water).
        let y = H / 2;
        for x in [W / 4, W / 2, 3 * W / 4] {
            let (dir, near) = pixel_ray(&scene, x, y);
            let surface = waves.height_at(near.x, near.z);
            let want = medium.inscatter(e0, surface - near.y, -dir.y, 1e4);
            let got = px(&f, x, y);
            let err = ((got - want) / want.max(Vec3::splat(1e-6)))
                .abs()
                .max_element();
            assert!(
                err < 0.02,
                "depth {depth}, pixel ({x}, {y}): GPU {got} vs CPU twin {want} ({:.2} % off)",
                err * 100.0
            );
            worst = worst.max(err);
        }
        colours.push(px(&f, W / 2, H / 2));
    }
    eprintln!(
        "horizon against the CPU twin: worst {:.3} % per channel; luma at 3 m {:.4}, at 12 m {:.4}",
        worst * 100.0,
        luma(colours[0]),
        luma(colours[1])
    );
    assert!(
        luma(colours[1]) < 0.8 * luma(colours[0]),
        "deeper is darker: {} at 12 m vs {} at 3 m",
        colours[1],
        colours[0]
    );
}

#[test]
fn snells_window_from_below() {
    let cam = Vec3::new(0.0, -4.0, 0.0);
    let fov = 110.0f32;
    let scene = pool(cam, cam + Vec3::new(0.0, 10.0, -0.05), fov);
    // Without the detail normals, whose small facets open the window a little wider.
    let mut s = settings(1.0);
    s.water.detail = false;
    let (f, _) = render(&scene, s);
    let up = Vec3::Y;
    let (mut inside, mut outside) = (Vec::new(), Vec::new());
    for y in 0..H {
        for x in 0..W {
            let (dir, _) = pixel_ray(&scene, x, y);
            let angle = dir.dot(up).clamp(-1.0, 1.0).acos().to_degrees();
            let l = luma(px(&f, x, y));
            if angle < 35.0 {
                inside.push(l);
            } else if angle > 58.0 && dir.y > 0.05 {
                outside.push(l);
            }
        }
    }
    assert!(
        inside.len() > 1000 && outside.len() > 1000,
        "{} {}",
        inside.len(),
        outside.len()
    );
    let mean = |v: &[f32]| v.iter().sum::<f32>() / v.len() as f32;
    inside.sort_by(f32::total_cmp);
    let median_in = inside[inside.len() / 2];
    let (m_in, m_out) = (mean(&inside), mean(&outside));
    eprintln!(
        "Snell's window: mean luma inside {m_in:.4} (median {median_in:.4}), under TIR {m_out:.4} ({:.1}x darker)",
        m_in / m_out
    );
    assert!(m_in > 4.0 * m_out, "window {m_in} vs TIR {m_out}");
    let skylike = outside.iter().filter(|&&l| l > 0.5 * median_in).count();
    assert_eq!(
        skylike, 0,
        "sky-bright pixels where total internal reflection holds"
    );
    // The TIR region is not a constant: it reflects the underwater scene and the medium.
    let spread = outside
        .iter()
        .fold(0.0f32, |a, &l| a.max((l - m_out).abs()));
    assert!(spread > 0.0, "TIR is one flat colour");
}

#[test]
fn waterline_follows_the_wave_height_at_the_near_plane() {
    // The camera's eye exactly at the surface: its height there from a first render (the
    // waves at t = 0 are the same in every renderer).
    let s = settings(9.0);
    let probe = Vec3::new(3.0, 0.0, 5.0);
    let (_, r) = render(
        &pool(probe, probe + Vec3::new(0.0, 0.0, -10.0), 50.0),
        s.clone(),
    );
    let h = r
        .water_surface()
        .expect("water")
        .height_at(probe.x, probe.z);
    drop(r);
    let cam = Vec3::new(probe.x, h, probe.z);
    let scene = pool(cam, cam + Vec3::new(0.0, -0.3, -10.0), 50.0);
    let mut off = s.clone();
    off.underwater.enabled = false;
    let (with, r) = render(&scene, s);
    let (without, _) = render(&scene, off);
    let surface = r.water_surface().expect("water");
    let mut worst = 0i64;
    let mut crossings = 0;
    for x in (0..W).step_by(4) {
        // The GPU's waterline: the first row from the top that the underwater pass changed.
        let changed = |y: u32| {
            let (a, b) = (px(&with, x, y), px(&without, x, y));
            (a - b).abs().max_element() > 0.05 * (luma(b) + 1e-3)
        };
        let gpu_row = (0..H).find(|&y| changed(y));
        // The CPU's: the first row whose near-plane point is under the surface above it.
        let cpu_row = (0..H).find(|&y| {
            let (_, p) = pixel_ray(&scene, x, y);
            p.y < surface.height_at(p.x, p.z)
        });
        match (gpu_row, cpu_row) {
            (Some(g), Some(c)) => {
                crossings += 1;
                worst = worst.max((g as i64 - c as i64).abs());
            }
            (g, c) => panic!("column {x}: GPU waterline {g:?}, CPU {c:?}"),
        }
    }
    eprintln!("waterline: {crossings} columns, worst {worst} px from the CPU's");
    assert!(crossings >= (W / 4) as usize);
    assert!(worst <= 1, "the waterline is {worst} px off the CPU's");
}

#[test]
fn underwater_passes_skip_above_the_water() {
    let mut s = settings(4.0);
    s.underwater.god_rays = true;
    let up = Vec3::new(0.0, 5.0, 0.0);
    let (f, _) = render(&pool(up, up + Vec3::new(0.0, -1.0, -10.0), 50.0), s.clone());
    for n in ["water.underwater", "water.god_rays"] {
        assert!(f.skipped.iter().any(|k| k == n), "{n} ran above the water");
    }
    let down = Vec3::new(0.0, -5.0, 0.0);
    let (f, _) = render(&pool(down, down + Vec3::new(0.0, 1.0, -10.0), 50.0), s);
    for n in ["water.underwater", "water.god_rays"] {
        assert!(
            !f.skipped.iter().any(|k| k == n),
            "{n} skipped under the water"
        );
    }
}
