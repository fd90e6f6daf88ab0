//! Small fixed scenes for tests and benchmarks of the renderer itself, independent of the
//! island's art. Every shading model, shadows from the sun and from point lights, a moving
//! and a spinning object.

use crate::scene::*;
use glam::{Quat, Vec3};

/// A courtyard: ground, boxes, spheres of each shading model, `lights` point lights in a ring.
pub fn courtyard(lights: usize) -> Scene {
    let mut s = Scene {
        name: "courtyard".into(),
        ..Default::default()
    };
    s.sea.enabled = false;
    let ground = s.add_mesh(MeshData::plane("ground", 40.0, 8));
    let cube = s.add_mesh(MeshData::cuboid("cube", Vec3::splat(0.5)));
    let ball = s.add_mesh(MeshData::sphere("ball", 0.5, 24, 16));
    let post = s.add_mesh(MeshData::cylinder("post", 0.15, 3.0, 12));
    let stone = s.add_material(Material {
        name: "stone".into(),
        base_color: [0.45, 0.42, 0.38, 1.0],
        roughness: 0.85,
        ..Default::default()
    });
    let red = s.add_material(Material {
        name: "red_ggx".into(),
        base_color: [0.7, 0.08, 0.05, 1.0],
        roughness: 0.35,
        ..Default::default()
    });
    let metal = s.add_material(Material {
        name: "gold_ggx".into(),
        base_color: [1.0, 0.77, 0.34, 1.0],
        roughness: 0.25,
        metallic: 1.0,
        ..Default::default()
    });
    let blinn = s.add_material(Material {
        name: "blue_blinn".into(),
        model: ShadingModel::BlinnPhong,
        base_color: [0.1, 0.25, 0.7, 1.0],
        roughness: 0.3,
        ..Default::default()
    });
    let leaf = s.add_material(Material {
        name: "leaf".into(),
        model: ShadingModel::Foliage,
        base_color: [0.2, 0.5, 0.1, 1.0],
        roughness: 0.6,
        translucency: 0.6,
        wrap: 0.5,
        double_sided: true,
        ..Default::default()
    });
    let lamp = s.add_material(Material {
        name: "lamp".into(),
        emissive: [40.0, 30.0, 18.0],
        base_color: [1.0; 4],
        ..Default::default()
    });
    s.add_object(Object {
        name: "ground".into(),
        mesh: ground,
        material: stone,
        ..Default::default()
    });
    let place = |p: Vec3| Transform::from_translation(p);
    s.add_object(Object {
        name: "box".into(),
        mesh: cube,
        material: red,
        transform: Transform {
            scale: Vec3::new(2.0, 2.0, 2.0),
            ..place(Vec3::new(-2.5, 1.0, 0.0))
        },
        ..Default::default()
    });
    s.add_object(Object {
        name: "spinner".into(),
        mesh: cube,
        material: blinn,
        transform: Transform {
            rotation: Quat::from_rotation_y(0.4),
            ..place(Vec3::new(2.5, 0.5, 1.5))
        },
        animation: Animation::Spin {
            axis: Vec3::Y,
            speed: 1.0,
        },
        ..Default::default()
    });
    s.add_object(Object {
        name: "gold".into(),
        mesh: ball,
        material: metal,
        transform: place(Vec3::new(0.5, 0.5, 2.0)),
        ..Default::default()
    });
    s.add_object(Object {
        name: "mover".into(),
        mesh: ball,
        material: red,
        transform: place(Vec3::new(0.0, 0.5, -3.0)),
        animation: Animation::Path {
            points: vec![Vec3::new(-3.0, 0.0, 0.0), Vec3::new(3.0, 0.0, 0.0)],
            duration: 4.0,
            face: false,
        },
        ..Default::default()
    });
    let mut leaf_mesh = MeshData::plane("leaf", 1.5, 1);
    leaf_mesh.transform(glam::Mat4::from_rotation_x(1.2));
    let leafm = s.add_mesh(leaf_mesh);
    s.add_object(Object {
        name: "leaf".into(),
        mesh: leafm,
        material: leaf,
        transform: place(Vec3::new(-0.5, 1.2, 3.5)),
        ..Default::default()
    });
    let lamp_mesh = s.add_mesh(MeshData::sphere("lamp", 0.12, 8, 6));
    for i in 0..lights {
        let a = i as f32 / lights.max(1) as f32 * std::f32::consts::TAU;
        let p = Vec3::new(a.cos() * 5.0, 0.0, a.sin() * 5.0);
        s.add_object(Object {
            name: format!("post{i}"),
            mesh: post,
            material: stone,
            transform: place(p),
            ..Default::default()
        });
        s.add_object(Object {
            name: format!("lamp{i}"),
            mesh: lamp_mesh,
            material: lamp,
            transform: place(p + Vec3::Y * 3.1),
            cast_shadows: false,
            ..Default::default()
        });
        let hue = [
            [1.0, 0.7, 0.4],
            [0.5, 0.7, 1.0],
            [0.6, 1.0, 0.5],
            [1.0, 0.5, 0.8],
        ][i % 4];
        s.point_lights.push(PointLight {
            name: format!("light{i}"),
            position: p + Vec3::Y * 2.8,
            color: hue,
            intensity: 8.0,
            radius: 9.0,
            cast_shadows: i < 4,
            ..Default::default()
        });
    }
    s.sun = Sun {
        time_of_day: 16.0,
        ..Default::default()
    };
    s.camera = Camera {
        fov_y_deg: 55.0,
        near: 0.1,
        far: 500.0,
        fps: 30.0,
        path: CameraPath {
            keys: vec![
                CameraKey {
                    position: Vec3::new(0.0, 4.0, 11.0),
                    target: Vec3::new(0.0, 0.5, 0.0),
                },
                CameraKey {
                    position: Vec3::new(9.0, 5.0, 6.0),
                    target: Vec3::new(0.0, 0.5, 0.0),
                },
            ],
            duration: 10.0,
        },
    };
    s
}

/// A shore for the water: a beach sloping into the sea, a post standing in the water in
/// front of a bright wall (the refraction leak test), rocks at the waterline, a low sun.
pub fn harbour() -> Scene {
    let mut s = Scene {
        name: "harbour".into(),
        ..Default::default()
    };
    s.sea.enabled = true;
    s.sea.level = 0.0;
    // The beach: a 60 m plane tilted so that it enters the water 6 m in front of the camera.
    let mut beach = MeshData::plane("beach", 60.0, 24);
    beach.transform(
        glam::Mat4::from_translation(Vec3::new(0.0, -1.5, -15.0))
            * glam::Mat4::from_rotation_x(0.12),
    );
    let beach = s.add_mesh(beach);
    let sand = s.add_material(Material {
        name: "sand".into(),
        base_color: [0.76, 0.66, 0.48, 1.0],
        roughness: 0.9,
        ..Default::default()
    });
    s.add_object(Object {
        name: "beach".into(),
        mesh: beach,
        material: sand,
        ..Default::default()
    });
    let post = s.add_mesh(MeshData::cylinder("post", 0.25, 5.0, 16));
    let wood = s.add_material(Material {
        name: "dark_wood".into(),
        base_color: [0.12, 0.07, 0.04, 1.0],
        roughness: 0.8,
        ..Default::default()
    });
    s.add_object(Object {
        name: "post".into(),
        mesh: post,
        material: wood,
        transform: Transform::from_translation(Vec3::new(0.0, -2.5, -14.0)),
        ..Default::default()
    });
    let wall = s.add_mesh(MeshData::cuboid("wall", Vec3::new(12.0, 4.0, 0.3)));
    let white = s.add_material(Material {
        name: "bright".into(),
        base_color: [0.9, 0.9, 0.9, 1.0],
        emissive: [3.0, 3.0, 3.0],
        ..Default::default()
    });
    s.add_object(Object {
        name: "wall".into(),
        mesh: wall,
        material: white,
        transform: Transform::from_translation(Vec3::new(0.0, 0.0, -24.0)),
        ..Default::default()
    });
    let rock = s.add_mesh(MeshData::sphere("rock", 1.2, 16, 10));
    let stone = s.add_material(Material {
        name: "rock".into(),
        base_color: [0.35, 0.33, 0.3, 1.0],
        roughness: 0.9,
        ..Default::default()
    });
    for (i, p) in [
        Vec3::new(-5.0, -0.4, -9.0),
        Vec3::new(4.5, -0.6, -11.0),
        Vec3::new(7.0, 0.2, -6.0),
    ]
    .into_iter()
    .enumerate()
    {
        s.add_object(Object {
            name: format!("rock{i}"),
            mesh: rock,
            material: stone,
            transform: Transform::from_translation(p),
            ..Default::default()
        });
    }
    s.sun = Sun {
        time_of_day: 16.5,
        azimuth_deg: 200.0,
        ..Default::default()
    };
    s.camera = Camera {
        fov_y_deg: 55.0,
        near: 0.1,
        far: 2000.0,
        fps: 30.0,
        path: CameraPath::fixed(Vec3::new(0.0, 2.2, 0.0), Vec3::new(0.0, -0.2, -14.0)),
    };
    s
}

// ---- motion blur and sun shaft test scenes (post/motion_blur, post/sun_shafts) ------------

/// Camera pose looking from `position` at `target`.
pub fn look(position: Vec3, target: Vec3) -> CameraPose {
    CameraPose {
        position,
        target,
        roll: 0.0,
    }
}

/// A straight-line path for [`Animation::Path`]: five collinear points `step` apart along
/// `dir`, one second each, so that for t in [1, 3] the motion is exactly linear, at
/// `step` m/s, passing the rest position at t = 2.
fn linear_path(dir: Vec3, step: f32) -> Animation {
    let points = (-2..=2).map(|i| dir * (i as f32 * step)).collect();
    Animation::Path {
        points,
        duration: 5.0,
        face: false,
    }
}

fn dark_scene(name: &str) -> Scene {
    let mut s = Scene {
        name: name.into(),
        ..Default::default()
    };
    s.sea.enabled = false;
    // No sun: black sky, no shadows, no shafts; emissive surfaces only.
    s.sun = Sun {
        intensity: 0.0,
        ..Default::default()
    };
    s.camera = Camera {
        fov_y_deg: 60.0,
        near: 0.1,
        far: 500.0,
        fps: 30.0,
        path: CameraPath::fixed(Vec3::new(0.0, 0.0, 10.0), Vec3::ZERO),
    };
    s
}

/// Motion blur ground truth: a 2 m white emissive square facing the camera at 10 m, sliding
/// along +x at `speed` m/s (exactly linear for t in [1, 3], centred at t = 2), over a black sky.
pub fn moving_quad(speed: f32) -> Scene {
    let mut s = dark_scene("moving_quad");
    let mut quad = MeshData::plane("quad", 2.0, 1);
    quad.transform(glam::Mat4::from_rotation_x(std::f32::consts::FRAC_PI_2));
    let quad = s.add_mesh(quad);
    let white = s.add_material(Material {
        name: "white".into(),
        base_color: [0.0, 0.0, 0.0, 1.0],
        emissive: [1.0, 1.0, 1.0],
        double_sided: true,
        ..Default::default()
    });
    s.add_object(Object {
        name: "quad".into(),
        mesh: quad,
        material: white,
        cast_shadows: false,
        animation: linear_path(Vec3::X, speed),
        ..Default::default()
    });
    s
}

/// The same square standing still, for camera blur ground truth (move the camera instead).
pub fn still_quad() -> Scene {
    let mut s = moving_quad(0.0);
    s.objects[0].animation = Animation::None;
    s.name = "still_quad".into();
    s
}

/// No leak: a grey emissive pillar (static, in front, 6 m from the camera) and a bright
/// orange block sliding behind it along +x at `speed` m/s (linear for t in [1, 3]).
pub fn occluded_mover(speed: f32) -> Scene {
    let mut s = dark_scene("occluded_mover");
    let pillar = s.add_mesh(MeshData::cuboid("pillar", Vec3::new(0.6, 3.0, 0.3)));
    let grey = s.add_material(Material {
        name: "grey".into(),
        base_color: [0.0, 0.0, 0.0, 1.0],
        emissive: [0.3, 0.3, 0.3],
        ..Default::default()
    });
    s.add_object(Object {
        name: "pillar".into(),
        mesh: pillar,
        material: grey,
        cast_shadows: false,
        transform: Transform::from_translation(Vec3::new(0.0, 0.0, 4.0)),
        ..Default::default()
    });
    let block = s.add_mesh(MeshData::cuboid("block", Vec3::new(1.0, 1.0, 0.5)));
    let orange = s.add_material(Material {
        name: "orange".into(),
        base_color: [0.0, 0.0, 0.0, 1.0],
        emissive: [8.0, 3.0, 0.5],
        ..Default::default()
    });
    s.add_object(Object {
        name: "block".into(),
        mesh: block,
        material: orange,
        cast_shadows: false,
        animation: linear_path(Vec3::X, speed),
        ..Default::default()
    });
    s
}

/// First-person mask: lit ground with a row of coloured boxes, and a lantern held by the
/// camera (`first_person`, view space, lower right) that must stay sharp while the world blurs.
pub fn first_person_yard() -> Scene {
    let mut s = Scene {
        name: "first_person_yard".into(),
        ..Default::default()
    };
    s.sea.enabled = false;
    let ground = s.add_mesh(MeshData::plane("ground", 80.0, 8));
    let stone = s.add_material(Material {
        name: "stone".into(),
        base_color: [0.45, 0.42, 0.38, 1.0],
        roughness: 0.85,
        ..Default::default()
    });
    s.add_object(Object {
        name: "ground".into(),
        mesh: ground,
        material: stone,
        ..Default::default()
    });
    let cube = s.add_mesh(MeshData::cuboid("cube", Vec3::splat(0.5)));
    let colours = [
        [0.7, 0.1, 0.05, 1.0],
        [0.1, 0.5, 0.1, 1.0],
        [0.1, 0.2, 0.7, 1.0],
        [0.8, 0.7, 0.1, 1.0],
    ];
    for i in 0..9 {
        let m = s.add_material(Material {
            name: format!("box{i}"),
            base_color: colours[i % 4],
            roughness: 0.5,
            ..Default::default()
        });
        let x = (i as f32 - 4.0) * 2.5;
        s.add_object(Object {
            name: format!("box{i}"),
            mesh: cube,
            material: m,
            transform: Transform::from_translation(Vec3::new(x, 0.5, -8.0 - (i % 3) as f32 * 3.0)),
            ..Default::default()
        });
    }
    let lantern = s.add_mesh(MeshData::cuboid("lantern", Vec3::new(0.08, 0.12, 0.08)));
    let brass = s.add_material(Material {
        name: "lantern".into(),
        base_color: [0.8, 0.6, 0.3, 1.0],
        emissive: [6.0, 4.0, 1.5],
        ..Default::default()
    });
    s.add_object(Object {
        name: "lantern".into(),
        mesh: lantern,
        material: brass,
        first_person: true,
        cast_shadows: false,
        transform: Transform::from_translation(Vec3::new(0.25, -0.18, -0.6)),
        ..Default::default()
    });
    s.sun = Sun {
        time_of_day: 15.0,
        ..Default::default()
    };
    s.camera = Camera {
        fov_y_deg: 60.0,
        near: 0.05,
        far: 500.0,
        fps: 30.0,
        path: CameraPath::fixed(Vec3::new(0.0, 1.6, 4.0), Vec3::new(0.0, 1.0, -8.0)),
    };
    s
}
