//! Small scenes of frozen props, for the frost layer's tests, pictures and cost measurement.

use super::{FreezeMode, FreezeSchedule, Frost, SnowSpace};
use crate::scene::*;
use glam::{Quat, Vec3};

/// Frozen props on a patch of ground at hour `hour` of the day: a GGX box, a Blinn-Phong sphere,
/// a gold (metallic GGX) sphere, a stone post, a foliage leaf, a spinning box with object-space
/// snow, and one warm point light (a lantern) that matters at night. Every prop gets
/// `amount` of frost (0 = the same scene unfrozen); the ground gets half of it.
pub fn props(hour: f32, amount: f32) -> Scene {
    let mut s = Scene {
        name: "frozen_props".into(),
        ..Default::default()
    };
    s.sea.enabled = false;
    let ground = s.add_mesh(MeshData::plane("ground", 24.0, 8));
    let cube = s.add_mesh(MeshData::cuboid("cube", Vec3::splat(0.5)));
    let ball = s.add_mesh(MeshData::sphere("ball", 0.5, 32, 20));
    let post = s.add_mesh(MeshData::cylinder("post", 0.18, 1.6, 20));
    let mut leaf_mesh = MeshData::plane("leaf", 1.0, 1);
    leaf_mesh.transform(glam::Mat4::from_rotation_x(1.15));
    let leaf = s.add_mesh(leaf_mesh);
    let lamp_mesh = s.add_mesh(MeshData::sphere("lamp", 0.06, 8, 6));
    let stone = s.add_material(Material {
        name: "stone".into(),
        base_color: [0.42, 0.4, 0.37, 1.0],
        roughness: 0.85,
        ..Default::default()
    });
    let red = s.add_material(Material {
        name: "red_ggx".into(),
        base_color: [0.6, 0.07, 0.04, 1.0],
        roughness: 0.4,
        ..Default::default()
    });
    let blue = s.add_material(Material {
        name: "blue_blinn".into(),
        model: ShadingModel::BlinnPhong,
        base_color: [0.08, 0.2, 0.6, 1.0],
        roughness: 0.3,
        ..Default::default()
    });
    let gold = s.add_material(Material {
        name: "gold".into(),
        base_color: [1.0, 0.77, 0.34, 1.0],
        roughness: 0.25,
        metallic: 1.0,
        ..Default::default()
    });
    let green = s.add_material(Material {
        name: "leaf".into(),
        model: ShadingModel::Foliage,
        base_color: [0.18, 0.45, 0.08, 1.0],
        roughness: 0.6,
        translucency: 0.6,
        wrap: 0.5,
        double_sided: true,
        ..Default::default()
    });
    let lamp = s.add_material(Material {
        name: "lamp".into(),
        emissive: [30.0, 22.0, 12.0],
        base_color: [1.0; 4],
        ..Default::default()
    });
    let fr = |a: f32| Frost {
        amount: a,
        ..Default::default()
    };
    let at = |x: f32, y: f32, z: f32| Transform::from_translation(Vec3::new(x, y, z));
    s.add_object(Object {
        name: "ground".into(),
        mesh: ground,
        material: stone,
        frost: fr(amount * 0.5),
        ..Default::default()
    });
    s.add_object(Object {
        name: "box".into(),
        mesh: cube,
        material: red,
        transform: Transform {
            rotation: Quat::from_rotation_y(0.5),
            scale: Vec3::splat(1.2),
            ..at(-1.6, 0.6, 0.0)
        },
        frost: fr(amount),
        ..Default::default()
    });
    s.add_object(Object {
        name: "blinn_ball".into(),
        mesh: ball,
        material: blue,
        transform: at(0.0, 0.5, 0.4),
        frost: fr(amount),
        ..Default::default()
    });
    s.add_object(Object {
        name: "gold_ball".into(),
        mesh: ball,
        material: gold,
        transform: Transform {
            scale: Vec3::splat(0.7),
            ..at(1.1, 0.35, 1.3)
        },
        frost: fr(amount),
        ..Default::default()
    });
    s.add_object(Object {
        name: "post".into(),
        mesh: post,
        material: stone,
        transform: at(1.7, 0.0, -0.6),
        frost: fr(amount),
        ..Default::default()
    });
    s.add_object(Object {
        name: "leaf".into(),
        mesh: leaf,
        material: green,
        transform: Transform {
            scale: Vec3::splat(0.6),
            ..at(-0.9, 0.7, 1.7)
        },
        frost: fr(amount),
        ..Default::default()
    });
    s.add_object(Object {
        name: "spinner".into(),
        mesh: cube,
        material: blue,
        transform: Transform {
            rotation: Quat::from_rotation_z(0.6),
            scale: Vec3::splat(0.6),
            ..at(-0.6, 0.45, -1.6)
        },
        animation: Animation::Spin {
            axis: Vec3::new(0.3, 1.0, 0.0),
            speed: 0.7,
        },
        frost: Frost {
            amount,
            snow_space: SnowSpace::Object,
            ..Default::default()
        },
        ..Default::default()
    });
    s.add_object(Object {
        name: "lamp".into(),
        mesh: lamp_mesh,
        material: lamp,
        transform: at(0.6, 1.4, 1.4),
        cast_shadows: false,
        ..Default::default()
    });
    s.point_lights.push(PointLight {
        name: "lantern".into(),
        position: Vec3::new(0.6, 1.4, 1.4),
        color: [1.0, 0.75, 0.45],
        intensity: 3.0,
        radius: 7.0,
        cast_shadows: true,
        ..Default::default()
    });
    s.sun = Sun {
        time_of_day: hour,
        azimuth_deg: 20.0,
        ..Default::default()
    };
    s.camera = Camera {
        fov_y_deg: 50.0,
        near: 0.05,
        far: 300.0,
        fps: 30.0,
        path: CameraPath::fixed(Vec3::new(0.3, 1.7, 4.2), Vec3::new(0.0, 0.5, 0.0)),
    };
    s
}

/// The same props, where the red box freezes and thaws on a loop (2 s transitions, 1 s holds,
/// from t = 0) and everything else stays clear: the dynamic freeze.
pub fn freeze_loop() -> Scene {
    let mut s = props(15.0, 0.0);
    let i = s.objects.iter().position(|o| o.name == "box").expect("box");
    s.objects[i].frost = Frost::scheduled(FreezeSchedule {
        mode: FreezeMode::Loop,
        start: 0.0,
        duration: 2.0,
        hold: 1.0,
    });
    s
}

/// A wall of one material filling the view (for the cost of the layer per covered pixel),
/// frozen or not. The camera looks straight at a 40 m × 40 m box face from 6 m away.
pub fn cost_wall(model: ShadingModel, frozen: bool) -> Scene {
    let mut s = Scene {
        name: if frozen {
            "frost_cost_frozen".into()
        } else {
            "frost_cost_plain".into()
        },
        ..Default::default()
    };
    s.sea.enabled = false;
    let wall = s.add_mesh(MeshData::cuboid("wall", Vec3::new(20.0, 20.0, 0.5)));
    let m = s.add_material(Material {
        name: "wall".into(),
        model,
        base_color: [0.5, 0.45, 0.4, 1.0],
        roughness: 0.5,
        ..Default::default()
    });
    s.add_object(Object {
        name: "wall".into(),
        mesh: wall,
        material: m,
        // Tilted back a little, so that the top of the frame holds some snow.
        transform: Transform {
            rotation: Quat::from_rotation_x(-0.5),
            ..Transform::from_translation(Vec3::new(0.0, 0.0, -0.5))
        },
        frost: Frost {
            amount: if frozen { 1.0 } else { 0.0 },
            ..Default::default()
        },
        ..Default::default()
    });
    s.sun = Sun {
        time_of_day: 14.0,
        ..Default::default()
    };
    s.camera = Camera {
        fov_y_deg: 60.0,
        near: 0.1,
        far: 200.0,
        fps: 30.0,
        path: CameraPath::fixed(Vec3::new(0.0, 0.0, 6.0), Vec3::ZERO),
    };
    s
}
