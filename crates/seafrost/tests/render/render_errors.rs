//! Bad input to the renderer is an error value, never a panic and never a wgpu validation
//! error: absurd sizes, out-of-range settings, inconsistent scenes.

use crate::common;

use glam::Vec3;
use seafrost::render::{FrameInput, RenderError, RenderSettings, Renderer};
use seafrost::scene::*;

fn small_scene() -> Scene {
    let mut s = Scene {
        name: "tiny".into(),
        ..Default::default()
    };
    s.sea.enabled = false;
    let m = s.add_mesh(MeshData::cuboid("cube", Vec3::splat(0.5)));
    let mat = s.add_material(Material::default());
    s.add_object(Object {
        name: "cube".into(),
        mesh: m,
        material: mat,
        ..Default::default()
    });
    s
}

#[test]
fn absurd_sizes_are_size_errors() {
    let gpu = common::gpu();
    let scene = small_scene();
    for size in [
        (0, 180),
        (320, 0),
        (0, 0),
        (100_000, 180),
        (320, 100_000),
        (u32::MAX, u32::MAX),
    ] {
        match Renderer::new(&gpu, &scene, size, RenderSettings::default()) {
            Err(RenderError::Size(w, h, max)) => {
                assert_eq!((w, h), size);
                assert!(max >= 2048, "the largest size {max} is implausibly small");
                let msg = RenderError::Size(w, h, max).to_string();
                assert!(
                    msg.contains(&w.to_string()) && msg.contains("out of range"),
                    "unhelpful message: {msg}"
                );
            }
            Err(e) => panic!("{size:?}: expected RenderError::Size, got {e}"),
            Ok(_) => panic!("{size:?}: accepted"),
        }
    }
    // The smallest image works.
    let mut r =
        Renderer::new(&gpu, &scene, (1, 1), RenderSettings::default()).expect("a 1x1 renderer");
    r.render(
        &gpu,
        &scene,
        &FrameInput::from_scene(&scene, 0.0, 0, 30.0, false),
    )
    .expect("render 1x1");
    // Resizing: a minimised window (0×0) is ignored, an absurd size is an error.
    r.resize(&gpu, (0, 0)).expect("resize to 0x0 is ignored");
    assert!(matches!(
        r.resize(&gpu, (100_000, 10)),
        Err(RenderError::Size(..))
    ));
    assert_eq!(r.size(), (1, 1));
    common::assert_no_gpu_errors(&gpu);
}

#[test]
fn invalid_settings_are_settings_errors() {
    let gpu = common::gpu();
    let scene = small_scene();
    let cases: Vec<(&str, Box<dyn Fn(&mut RenderSettings)>)> = vec![
        ("shadows.cascades", Box::new(|s| s.shadows.cascades = 7)),
        (
            "shadows.cascade_resolution",
            Box::new(|s| s.shadows.cascade_resolution = 100_000),
        ),
        (
            "shadows.point_resolution",
            Box::new(|s| s.shadows.point_resolution = 0),
        ),
        (
            "shadows.max_point_shadows",
            Box::new(|s| s.shadows.max_point_shadows = 1000),
        ),
        (
            "shadows.pcf_radius",
            Box::new(|s| s.shadows.pcf_radius = f32::NAN),
        ),
        ("shadows.distance", Box::new(|s| s.shadows.distance = -5.0)),
        ("bloom.intensity", Box::new(|s| s.bloom.intensity = 2.0)),
        (
            "exposure.fixed_ev",
            Box::new(|s| s.exposure.fixed_ev = f32::INFINITY),
        ),
        (
            "exposure.max_ev",
            Box::new(|s| s.exposure.max_ev = s.exposure.min_ev - 1.0),
        ),
        ("sky.fog_density", Box::new(|s| s.sky.fog_density = -1.0)),
        ("sky.ambient", Box::new(|s| s.sky.ambient = f32::NAN)),
    ];
    for (name, break_it) in &cases {
        let mut st = RenderSettings::default();
        break_it(&mut st);
        match Renderer::new(&gpu, &scene, (64, 36), st) {
            Err(RenderError::Settings(msg)) => assert!(
                msg.contains(name),
                "{name}: the message does not name the setting: {msg}"
            ),
            Err(e) => panic!("{name}: expected RenderError::Settings, got {e}"),
            Ok(_) => panic!("{name}: accepted"),
        }
    }
    // Settings broken after creation are caught by `render`, before anything is recorded.
    let mut r = Renderer::new(&gpu, &scene, (64, 36), RenderSettings::default()).expect("renderer");
    let input = FrameInput::from_scene(&scene, 0.0, 0, 30.0, false);
    r.settings.bloom.radius = 50.0;
    assert!(matches!(
        r.render(&gpu, &scene, &input),
        Err(RenderError::Settings(_))
    ));
    r.settings = RenderSettings::default();
    r.render(&gpu, &scene, &input)
        .expect("render with valid settings again");
    common::assert_no_gpu_errors(&gpu);
}

#[test]
fn invalid_scenes_are_scene_errors() {
    let gpu = common::gpu();
    let mut cases: Vec<(&str, Scene)> = Vec::new();
    let mut s = small_scene();
    s.objects[0].mesh = 99;
    cases.push(("mesh index out of range", s));
    let mut s = small_scene();
    s.objects[0].material = 5;
    cases.push(("material index out of range", s));
    let mut s = small_scene();
    s.objects[0].skin = Some(0);
    cases.push(("skin index out of range", s));
    let mut s = small_scene();
    s.meshes[0].indices[4] = 1000;
    cases.push(("out of range", s));
    let mut s = small_scene();
    s.meshes[0].positions[3] = [f32::NAN, 0.0, 0.0];
    cases.push(("non-finite", s));
    let mut s = small_scene();
    s.meshes[0].normals.pop();
    cases.push(("normals", s));
    let mut s = small_scene();
    s.meshes[0].indices.clear();
    cases.push(("empty", s));
    let mut s = small_scene();
    s.materials[0].base_color_texture = Some(3);
    cases.push(("texture", s));
    let mut s = small_scene();
    s.textures.push(TextureData {
        name: "short".into(),
        width: 4,
        height: 4,
        rgba8: vec![0; 10],
        srgb: true,
    });
    cases.push(("texture 0", s));
    let mut s = small_scene();
    s.point_lights.push(PointLight {
        parent: Some(7),
        ..Default::default()
    });
    cases.push(("parent", s));
    for (what, scene) in &cases {
        match Renderer::new(&gpu, scene, (64, 36), RenderSettings::default()) {
            Err(RenderError::Scene(e)) => {
                let msg = e.to_string();
                assert!(
                    msg.contains(what),
                    "'{what}': the message does not say what is wrong: {msg}"
                );
            }
            Err(e) => panic!("'{what}': expected RenderError::Scene, got {e}"),
            Ok(_) => panic!("'{what}': an invalid scene was accepted"),
        }
    }
    common::assert_no_gpu_errors(&gpu);
}

/// A device that is lost between frames (here destroyed, as a driver reset would) makes the
/// next frame, its readback, the error check and a new renderer on it return
/// [`seafrost::gpu::GpuError::Lost`], never a panic and never a "validation error".
#[test]
fn a_lost_device_is_an_error_not_a_panic() {
    use seafrost::gpu::GpuError;
    let gpu = seafrost::gpu::Gpu::headless().expect("a GPU");
    let scene = small_scene();
    let mut r = Renderer::new(&gpu, &scene, (32, 18), RenderSettings::default()).unwrap();
    let input = FrameInput::from_scene(&scene, 0.0, 0, 30.0, false);
    r.render(&gpu, &scene, &input).unwrap();
    gpu.check_errors().unwrap();
    assert_eq!(gpu.lost(), None);
    gpu.device.destroy();
    let lost = |what: &str, e: Option<String>| {
        let e = e.unwrap_or_else(|| panic!("{what} on a lost device succeeded"));
        assert!(
            e.starts_with("GPU device lost: the device was destroyed"),
            "{what}: {e}"
        );
    };
    lost(
        "render",
        r.render(&gpu, &scene, &input).err().map(|e| e.to_string()),
    );
    let read = seafrost::gpu::readback::read_rgba8(&gpu, r.output());
    assert!(matches!(read, Err(GpuError::Lost(_))), "{read:?}");
    lost(
        "check_errors",
        gpu.check_errors().err().map(|e| e.to_string()),
    );
    let again = Renderer::new(&gpu, &scene, (32, 18), RenderSettings::default());
    lost("Renderer::new", again.err().map(|e| e.to_string()));
}
