//! The wave field's GPU simulation against its CPU twin (`seafrost::water::interaction`):
//! 300 fixed steps with the same pushers, moving, and grid moves, give the same field.

use crate::common::{assert_no_gpu_errors, gpu};
use seafrost::water::interaction::InteractionSettings;
use seafrost::water::interaction::gpu::{FieldGpu, MAX_STEPS};
use seafrost::water::interaction::kernel::taps;
use seafrost::water::interaction::twin::{Field, StepParams};

/// Two pushers circling (one of them leaving the grid for a while) on a 64-cell grid that
/// moves by a few cells every 50 steps: after 300 steps the GPU's heights and the twin's
/// differ by at most 1e-5 of the field's largest |h| (measured: see docs/INTERACTION.md), and
/// the published surface carries the same heights.
#[test]
fn gpu_and_cpu_twin_agree_after_300_steps() {
    let gpu = gpu();
    let s = InteractionSettings {
        cells: 64,
        ..Default::default()
    };
    let n = s.grid_cells();
    let t = taps(s.taps);
    let mut field = FieldGpu::new(&gpu);
    field.set_taps(&gpu, &t);
    let mut twin = Field::new(n);
    field.upload(&gpu, &twin.cells);
    let mut pending = vec![];
    for k in 0..300 {
        let a = k as f32 * s.step;
        let shift = if k % 50 == 49 { [3, -2] } else { [0, 0] };
        let pushers = [
            [
                32.0 + 12.0 * a.cos(),
                32.0 + 12.0 * a.sin(),
                1.1,
                s.strength,
            ],
            [20.0 + 50.0 * (0.3 * a).sin(), 40.0, 2.0, 0.5 * s.strength],
        ];
        let p = StepParams::new(&s, t.len(), shift, &pushers);
        twin.step(&t, &p);
        pending.push(p);
        if pending.len() == MAX_STEPS || k == 299 {
            let mut enc = gpu.device.create_command_encoder(&Default::default());
            field.record(&gpu, &mut enc, &pending, n as u32);
            gpu.queue.submit([enc.finish()]);
            pending.clear();
        }
    }
    let got = field.read_state(&gpu, n).expect("read back");
    let surface = field.read_surface(&gpu, n).expect("read back");
    assert_no_gpu_errors(&gpu);
    let range = twin.max_abs();
    let mut worst = 0.0f32;
    let mut worst_surface = 0.0f32;
    for (c, (g, w)) in got.iter().zip(&twin.cells).enumerate() {
        worst = worst.max((g[0] - w[0]).abs()).max((g[1] - w[1]).abs());
        worst_surface = worst_surface.max((surface[4 * c] - w[0]).abs());
    }
    eprintln!(
        "after 300 steps: largest |h| {range:.4} m, GPU − twin {worst:.3e} m ({:.3e} of it), published {worst_surface:.3e} m",
        worst / range
    );
    assert!(range > 0.01, "the pushers made a field: {range}");
    assert!(
        worst <= 1e-5 * range,
        "GPU and twin differ by {worst} (range {range})"
    );
    assert!(worst_surface <= 1e-5 * range, "{worst_surface}");
}

/// `[render.interaction]` arrives in the render settings; a bad value, an unknown key or a
/// wrong type is an error naming the file, line and column and the setting.
#[test]
fn interaction_settings_come_from_the_scene_file_with_located_errors() {
    use seafrost::scene::SceneError;
    use seafrost::scene_file::parse_scene;
    use std::path::Path;
    let head = "version = 1\nname = \"wake\"\n\n[render.interaction]\n";
    let parse = |body: &str| parse_scene(&format!("{head}{body}"), "wake.toml", Path::new("."));
    let ok = parse("cells = 64\ncell_size = 0.5\nstrength = 3.0\n").expect("valid settings");
    let i = ok.settings.interaction;
    assert_eq!((i.cells, i.cell_size, i.strength), (64, 0.5, 3.0));
    assert!(i.enabled, "absent keys keep their defaults");
    for (body, line, column, words) in [
        (
            "enabled = true\ncell_size = 9.0\n",
            6,
            13,
            &["interaction.cell_size", "9"][..],
        ),
        ("taps = 7\n", 5, 8, &["interaction.taps", "7"][..]),
        ("cels = 64\n", 5, 1, &["cels"][..]),
        ("damping = \"lots\"\n", 5, 11, &["expected f32"][..]),
    ] {
        let err = parse(body).expect_err("the scene should not load");
        let text = err.to_string();
        let SceneError::Parse {
            path,
            line: l,
            column: c,
            message,
        } = &err
        else {
            panic!("not a Parse error: {err:?}")
        };
        eprintln!("{text}");
        assert_eq!(path, "wake.toml");
        assert_eq!((*l, *c), (line, column), "{body:?}: {text}");
        assert!(
            text.starts_with(&format!("wake.toml:{line}:{column}")),
            "{text}"
        );
        for w in words {
            assert!(message.contains(w), "{message:?} lacks {w:?}");
        }
    }
}
