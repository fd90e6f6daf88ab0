//! GPU passes against their CPU twins, on the renderer's own outputs:
//!
//! * skinning: the `scene.skinning` compute pass's vertices (this frame and the previous one)
//!   against `render::skin::skin_vertex_cpu` with the scene's joint matrices at t and t − dt;
//! * sky: the radiance table `fs_lut` writes each frame against `render::sky::atmosphere`,
//!   texel by texel, for a high and a low sun.

use crate::common;

use glam::{Mat4, Quat, Vec3};
use seafrost::gpu::readback;
use seafrost::render::{FrameInput, RenderSettings, Renderer};
use seafrost::scene::*;

/// A skinned tube along +y (0..2 m) over a chain of 4 joints, every vertex influenced by all
/// four with smooth weights, the joint ids permuted per vertex (so the u16 packing matters),
/// and an animation that rotates and translates the chain.
fn skinned_scene() -> Scene {
    let mut s = Scene {
        name: "skin".into(),
        ..Default::default()
    };
    s.sea.enabled = false;
    let mut tube = MeshData::cylinder("tube", 0.2, 2.0, 16);
    let centres = [0.0f32, 0.7, 1.3, 1.8];
    let mut joints = Vec::new();
    let mut weights = Vec::new();
    for (i, p) in tube.positions.iter().enumerate() {
        let w: Vec<f32> = centres
            .iter()
            .map(|c| (-(p[1] - c).powi(2) / 0.18).exp() + 0.01)
            .collect();
        let sum: f32 = w.iter().sum();
        let perm = [i % 4, (i + 1) % 4, (i + 3) % 4, (i + 2) % 4];
        joints.push(perm.map(|j| j as u16));
        weights.push(perm.map(|j| w[j] / sum));
    }
    tube.joints = Some(joints);
    tube.weights = Some(weights);
    let mesh = s.add_mesh(tube);
    let mat = s.add_material(Material::default());
    // Rest pose: the chain stands along +y; inverse binds undo the bind pose.
    let mut global = Mat4::IDENTITY;
    let mut skin_joints = Vec::new();
    for (k, c) in centres.iter().enumerate() {
        let local = Transform::from_translation(Vec3::new(
            0.0,
            if k == 0 { *c } else { c - centres[k - 1] },
            0.0,
        ));
        global *= local.matrix();
        skin_joints.push(Joint {
            name: format!("j{k}"),
            parent: k.checked_sub(1),
            rest: local,
            inverse_bind: global.inverse(),
        });
    }
    let rot = |axis: Vec3, a: f32| Quat::from_axis_angle(axis.normalize(), a);
    let times = vec![0.0, 0.5, 1.0, 2.0];
    let mut channels = vec![JointChannel {
        joint: 0,
        times: times.clone(),
        values: ChannelValues::Translation(vec![
            Vec3::ZERO,
            Vec3::new(0.2, 0.1, 0.0),
            Vec3::new(-0.1, 0.0, 0.3),
            Vec3::ZERO,
        ]),
    }];
    for j in 1..4 {
        let axis = [Vec3::Z, Vec3::new(1.0, 0.0, 1.0), Vec3::X][j - 1];
        channels.push(JointChannel {
            joint: j,
            times: times.clone(),
            values: ChannelValues::Rotation(vec![
                Quat::IDENTITY,
                rot(axis, 0.9),
                rot(axis, -0.6),
                Quat::IDENTITY,
            ]),
        });
    }
    channels.push(JointChannel {
        joint: 2,
        times: vec![0.0, 2.0],
        values: ChannelValues::Scale(vec![Vec3::ONE, Vec3::splat(1.3)]),
    });
    s.skins.push(Skin {
        name: "chain".into(),
        joints: skin_joints,
        animation: Some(SkinAnimation {
            name: "wave".into(),
            duration: 2.0,
            channels,
        }),
    });
    s.add_object(Object {
        name: "tube".into(),
        mesh,
        material: mat,
        skin: Some(0),
        transform: Transform::from_translation(Vec3::new(0.0, 0.0, -3.0)),
        ..Default::default()
    });
    s.camera = Camera {
        path: CameraPath::fixed(Vec3::new(0.0, 1.0, 3.0), Vec3::new(0.0, 1.0, -3.0)),
        ..Default::default()
    };
    s
}

#[test]
fn gpu_skinning_matches_cpu_twin() {
    let gpu = common::gpu();
    let scene = skinned_scene();
    let mut r = Renderer::new(&gpu, &scene, (64, 36), RenderSettings::default()).expect("renderer");
    let (time, dt) = (0.73, 1.0 / 30.0);
    let pose = scene.camera_at(0.0);
    r.render(
        &gpu,
        &scene,
        &FrameInput {
            time,
            dt,
            camera: pose,
            prev_camera: pose,
            frame_index: 0,
        },
    )
    .expect("render");
    common::assert_no_gpu_errors(&gpu);
    let mesh = &scene.meshes[0];
    let n = mesh.vertex_count();
    let (current, previous) = r.skinned_vertices(0).expect("object 0 is skinned");
    for (which, buffer, t) in [
        ("current", current, time),
        ("previous", previous, time - dt),
    ] {
        let gpu_v =
            readback::read_buffer_f32(&gpu, buffer, n * 12).expect("read back skinned vertices");
        let mats = scene.skin_matrices(0, t);
        let (joints, weights) = (
            mesh.joints.as_ref().unwrap(),
            mesh.weights.as_ref().unwrap(),
        );
        let mut worst = 0.0f32;
        let mut moved = 0.0f32;
        for i in 0..n {
            let g = &gpu_v[i * 12..i * 12 + 12];
            let p = seafrost::render::skin::skin_vertex_cpu(
                mesh.positions[i],
                joints[i],
                weights[i],
                &mats,
            );
            let m: Mat4 = (0..4)
                .map(|k| mats[joints[i][k] as usize] * weights[i][k])
                .fold(Mat4::ZERO, |a, b| a + b);
            let nrm = m.transform_vector3(Vec3::from(mesh.normals[i])).normalize();
            let t4 = mesh.tangents[i];
            let tan = m
                .transform_vector3(Vec3::new(t4[0], t4[1], t4[2]))
                .normalize();
            let expected = [
                p[0],
                p[1],
                p[2],
                nrm.x,
                nrm.y,
                nrm.z,
                mesh.uvs[i][0],
                mesh.uvs[i][1],
                tan.x,
                tan.y,
                tan.z,
                t4[3],
            ];
            for k in 0..12 {
                let err = (g[k] - expected[k]).abs();
                worst = worst.max(err);
                // Positions are ~2 m: 1e-5 is a few f32 ulps; unit vectors likewise.
                assert!(
                    err <= 1e-5,
                    "{which} vertex {i} float {k}: gpu {} cpu {} (vertex {:?})",
                    g[k],
                    expected[k],
                    &g[..3]
                );
            }
            moved = moved.max((Vec3::from(p) - Vec3::from(mesh.positions[i])).length());
        }
        eprintln!(
            "skinning {which}: {n} vertices, worst abs error {worst:.2e}, largest displacement {moved:.2} m"
        );
        assert!(
            moved > 0.3,
            "{which}: the pose barely differs from the bind pose ({moved} m); the test tests little"
        );
    }
    common::assert_no_gpu_errors(&gpu);
}

/// CPU twin of `fs_lut` (sky.wgsl) at texel (i, j).
fn lut_texel_cpu(i: u32, j: u32, sun: Vec3, rayleigh: f32, mie: f32, sun_intensity: f32) -> Vec3 {
    let (w, h) = seafrost::render::sky::LUT_SIZE;
    let (u, v) = ((i as f32 + 0.5) / w as f32, (j as f32 + 0.5) / h as f32);
    let phi = (u - 0.5) * std::f32::consts::TAU;
    let theta = v * std::f32::consts::PI;
    let mut d = Vec3::new(
        theta.sin() * phi.sin(),
        theta.cos(),
        -theta.sin() * phi.cos(),
    );
    let mut k = 1.0;
    if d.y < 0.0 {
        k = 0.35;
        d = (Vec3::new(d.x, 0.0, d.z) + Vec3::new(0.0, 0.001, 0.0)).normalize();
    }
    let night = Vec3::new(0.0015, 0.002, 0.004);
    (seafrost::render::sky::atmosphere(d, sun, rayleigh, mie) * sun_intensity + night) * k
}

#[test]
fn sky_lut_matches_cpu_atmosphere() {
    let gpu = common::gpu();
    let (lw, lh) = seafrost::render::sky::LUT_SIZE;
    for (hour, rayleigh, mie) in [(11.0f32, 1.0f32, 1.0f32), (17.6, 1.5, 3.0)] {
        let mut scene = skinned_scene();
        scene.sun.time_of_day = hour;
        let mut st = RenderSettings::default();
        st.sky.rayleigh = rayleigh;
        st.sky.mie = mie;
        let r = common::render_scene(&gpu, &scene, st, 0.0, (64, 36));
        let lut = readback::read_rgba_f32(&gpu, r.sky_lut()).expect("read back the sky LUT");
        common::assert_no_gpu_errors(&gpu);
        assert_eq!(lut.len(), (lw * lh) as usize);
        let sun = scene.sun.direction_at(0.0);
        // f16 storage (Mesa truncates: up to one ulp, 2⁻¹⁰ ≈ 9.8e-4) plus 5e-4 for the f32
        // integration on both sides (same sample counts; heights |p| − R_earth lose their
        // last bits at 6.36e6 m, but identically on CPU and GPU up to FMA contraction).
        let rel = 2f32.powi(-10) + 5e-4;
        let mut worst = (0.0f32, String::new());
        for j in 0..lh {
            for i in 0..lw {
                let cpu = lut_texel_cpu(i, j, sun, rayleigh, mie, scene.sun.intensity);
                let g = lut[(j * lw + i) as usize];
                for c in 0..3 {
                    let err = (g[c] - cpu[c]).abs() / cpu[c].abs();
                    if err > worst.0 {
                        worst = (
                            err,
                            format!("texel ({i}, {j}) channel {c}: gpu {} cpu {}", g[c], cpu[c]),
                        );
                    }
                }
            }
        }
        eprintln!(
            "sky LUT at {hour} h (sun {sun:.3}): worst relative error {:.2e} at {}",
            worst.0, worst.1
        );
        assert!(
            worst.0 <= rel,
            "sky LUT at {hour} h differs from the CPU atmosphere: {}",
            worst.1
        );
    }
}
