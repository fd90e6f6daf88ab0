//! What lies under the water by the pier, for the flight's dive: reefs of rocks on the sloping
//! seabed, coral on two of them, swaying clusters of seaweed and kelp (thin flattened blades,
//! the foliage material), a small wreck with a barrel beside it, and a keel and rudder under
//! the boat's hull.
//!
//! Everything is placed in the pier's frame (x out to sea along the pier, z across it, +z
//! toward the boat's circle), where the seabed falls from the waterline at x ≈ 8 m to about
//! −12 m at the pier's end, on the ground as [`Ground::h`] gives it. The seabed's own seeded
//! [`Rng`] makes every random draw here, so the rest of the island keeps its layout. About 7800
//! triangles in 19 draws (`scene_island_flight.rs` holds them under 10 000 and 25).

use super::{Ground, PierFrame, cm, cm3, deg};
use crate::scene::noise::Rng;
use crate::scene::procedural::{HullParams, PalmTrunkParams, RockParams};
use crate::scene_file::{AnimDesc, BoxDesc, CylinderDesc, MeshDesc, ObjectDesc, Ref, Scale};
use glam::Vec3;

/// A reef: its centre (pier-local x, z), its rocks ((dx, dz) from the centre, size, and
/// whether it is a big one, with more triangles), and whether coral grows on it.
struct Reef {
    at: (f32, f32),
    rocks: &'static [(f32, f32, f32, bool)],
    coral: bool,
}

const REEFS: [Reef; 4] = [
    Reef {
        at: (21.0, 9.5),
        rocks: &[
            (0.0, 0.0, 1.5, true),
            (1.9, 0.9, 0.8, false),
            (-1.2, 1.6, 0.6, false),
        ],
        coral: true,
    },
    Reef {
        at: (31.0, 7.0),
        rocks: &[
            (0.0, 0.0, 1.8, true),
            (-2.2, -0.6, 1.0, false),
            (1.4, 1.8, 0.7, false),
            (2.4, -1.2, 0.5, false),
        ],
        coral: true,
    },
    Reef {
        at: (37.0, -6.0),
        rocks: &[(0.0, 0.0, 2.0, true), (2.3, 1.0, 0.9, false)],
        coral: false,
    },
    Reef {
        at: (24.0, -11.0),
        rocks: &[
            (0.0, 0.0, 1.2, true),
            (-1.6, -1.1, 0.7, false),
            (1.3, -1.5, 0.5, false),
        ],
        coral: false,
    },
];

/// The seaweed clusters: pier-local (x, z), the mesh ("seaweed" or "kelp") and a scale.
const WEEDS: [(f32, f32, &str, f32); 8] = [
    (17.5, 6.5, "seaweed", 1.0),
    (23.5, 12.0, "seaweed", 1.2),
    (28.5, 4.5, "kelp", 1.0),
    (33.5, 9.5, "kelp", 1.2),
    (22.0, -5.0, "seaweed", 1.1),
    (30.0, -7.5, "kelp", 0.9),
    (19.5, -9.5, "seaweed", 0.9),
    (35.0, -2.5, "seaweed", 1.3),
];

/// Where the wreck lies (pier-local x, z), off the pier's end on the boat's side.
const WRECK: (f32, f32) = (38.5, 12.5);

/// The seabed's meshes: two kinds of weed, coral, a reef mesh per reef, the wreck, the keel.
pub(super) fn meshes(ground: &Ground, pier: &PierFrame) -> Vec<MeshDesc> {
    let mut rng = Rng::new(1108);
    let mut meshes = vec![
        weed("seaweed", 9, (0.7, 1.5), 0.045, &mut rng),
        weed("kelp", 6, (1.6, 2.8), 0.075, &mut rng),
        coral(&mut rng),
    ];
    for (i, reef) in REEFS.iter().enumerate() {
        let centre = pier.world(reef.at.0, 0.0, reef.at.1);
        let floor = ground.h(centre.x, centre.z);
        let parts = reef
            .rocks
            .iter()
            .enumerate()
            .map(|(k, &(dx, dz, size, big))| {
                let off = pier.dir * dx + pier.side * dz;
                let under = ground.h(centre.x + off.x, centre.z + off.z) - floor;
                MeshDesc {
                    rock: Some(RockParams {
                        radius: 1.0,
                        seed: 40 + (i * 8 + k) as u32,
                        subdivisions: if big { 2 } else { 1 },
                        roughness: cm(rng.range(0.3, 0.45)),
                        stretch: [
                            cm(rng.range(0.9, 1.3)),
                            cm(rng.range(0.55, 0.8)),
                            cm(rng.range(0.8, 1.1)),
                        ],
                        flatten: 0.3,
                    }),
                    translation: cm3(Vec3::new(off.x, under - 0.25 * size, off.z)),
                    rotation_deg: Some([0.0, deg(rng.range(0.0, 360.0)), 0.0]),
                    scale: Scale::Uniform(cm(size)),
                    ..Default::default()
                }
            })
            .collect();
        meshes.push(MeshDesc {
            name: format!("reef_{i}"),
            parts,
            ..Default::default()
        });
    }
    meshes.push(wreck());
    meshes.push(keel());
    meshes
}

/// A cluster of `blades` thin ribbons (palm-trunk tubes flattened to a quarter of their
/// width, bending away from the centre) `heights` tall, rooted within 0.4 m of the origin.
fn weed(name: &str, blades: u32, heights: (f32, f32), radius: f32, rng: &mut Rng) -> MeshDesc {
    let parts = (0..blades)
        .map(|k| {
            let yaw = k as f32 / blades as f32 * 360.0 + rng.range(-20.0, 20.0);
            let r = rng.range(0.05, 0.4);
            let a = yaw.to_radians();
            let height = rng.range(heights.0, heights.1);
            MeshDesc {
                palm_trunk: Some(PalmTrunkParams {
                    height: cm(height),
                    radius,
                    // Flattened in x below, so the bend is given 4× (it shrinks with it).
                    bend: cm(height * rng.range(0.15, 0.4) * 4.0),
                    segments: 4,
                    rings: 2,
                }),
                // Squashed to a ribbon across its bend, then turned and placed.
                scale: Scale::PerAxis([0.25, 1.0, 1.0]),
                translation: [cm(r * a.cos()), -0.05, cm(-r * a.sin())],
                rotation_deg: Some([0.0, deg(yaw), deg(rng.range(-6.0, 6.0))]),
                ..Default::default()
            }
        })
        .collect();
    MeshDesc {
        name: name.into(),
        parts,
        ..Default::default()
    }
}

/// Coral: a low mound with finger-like branches (coarse rocks, stretched up).
fn coral(rng: &mut Rng) -> MeshDesc {
    let mut parts = vec![MeshDesc {
        rock: Some(RockParams {
            radius: 0.45,
            seed: 90,
            subdivisions: 1,
            roughness: 0.25,
            stretch: [1.0, 0.55, 1.0],
            flatten: 0.35,
        }),
        ..Default::default()
    }];
    for k in 0..6 {
        let a = k as f32 / 6.0 * std::f32::consts::TAU + rng.range(-0.3, 0.3);
        let r = rng.range(0.15, 0.35);
        parts.push(MeshDesc {
            rock: Some(RockParams {
                radius: cm(rng.range(0.1, 0.16)),
                seed: 91 + k,
                subdivisions: 1,
                roughness: 0.3,
                stretch: [0.45, cm(rng.range(1.6, 2.6)), 0.45],
                flatten: 0.0,
            }),
            translation: cm3(Vec3::new(r * a.cos(), 0.25, r * a.sin())),
            rotation_deg: Some([
                deg(rng.range(-18.0, 18.0)),
                0.0,
                deg(rng.range(-18.0, 18.0)),
            ]),
            ..Default::default()
        });
    }
    MeshDesc {
        name: "coral".into(),
        parts,
        ..Default::default()
    }
}

/// The wreck: a small open boat (a hull, two thwarts, a broken mast stub and a loose plank).
fn wreck() -> MeshDesc {
    let plank = |size: [f32; 3], at: [f32; 3], rot: [f32; 3]| MeshDesc {
        cuboid: Some(BoxDesc { size }),
        translation: at,
        rotation_deg: Some(rot),
        ..Default::default()
    };
    MeshDesc {
        name: "wreck".into(),
        parts: vec![
            MeshDesc {
                hull: Some(HullParams {
                    length: 4.6,
                    beam: 1.7,
                    depth: 0.75,
                }),
                ..Default::default()
            },
            plank([0.22, 0.05, 1.5], [-0.6, -0.18, 0.0], [0.0, 0.0, 0.0]),
            plank([0.22, 0.05, 1.3], [0.9, -0.12, 0.0], [0.0, 8.0, 0.0]),
            plank([1.6, 0.04, 0.2], [-1.8, 0.35, 0.9], [0.0, 25.0, 12.0]),
            MeshDesc {
                cylinder: Some(CylinderDesc {
                    radius: 0.06,
                    height: 1.1,
                    segments: 6,
                    top_radius: Some(0.04),
                }),
                translation: [0.4, -0.4, 0.0],
                rotation_deg: Some([0.0, 0.0, -12.0]),
                ..Default::default()
            },
        ],
        ..Default::default()
    }
}

/// The boat's keel and rudder, under its hull (which is 0.9 m deep at the stern, 0.6 m at
/// the bow, below the deck at y = 0): a fin from the keel line down to 1.15 m, and a blade
/// behind the stern.
fn keel() -> MeshDesc {
    MeshDesc {
        name: "boat_keel".into(),
        parts: vec![
            MeshDesc {
                cuboid: Some(BoxDesc {
                    size: [3.0, 0.45, 0.08],
                }),
                translation: [-0.5, -0.92, 0.0],
                ..Default::default()
            },
            MeshDesc {
                cuboid: Some(BoxDesc {
                    size: [0.45, 0.6, 0.05],
                }),
                translation: [-3.2, -0.6, 0.0],
                ..Default::default()
            },
            MeshDesc {
                cuboid: Some(BoxDesc {
                    size: [0.35, 0.05, 0.05],
                }),
                translation: [-3.05, -0.25, 0.0],
                ..Default::default()
            },
        ],
        ..Default::default()
    }
}

fn obj(name: &str, mesh: &str, mat: &str, at: Vec3) -> ObjectDesc {
    ObjectDesc::new(name, mesh, mat, cm3(at))
}

/// The seabed's objects: each reef's rocks and coral, the weed clusters (swaying, each at its
/// own pace), the wreck and its barrel, and the keel under the boat.
pub(super) fn objects(ground: &Ground, pier: &PierFrame) -> Vec<ObjectDesc> {
    let mut rng = Rng::new(1109);
    let mut objects = vec![];
    let on_floor = |x: f32, z: f32| {
        let w = pier.world(x, 0.0, z);
        Vec3::new(w.x, ground.h(w.x, w.z), w.z)
    };
    for (i, reef) in REEFS.iter().enumerate() {
        let c = on_floor(reef.at.0, reef.at.1);
        let mut rocks = obj(&format!("reef.{i}"), &format!("reef_{i}"), "rock", c);
        rocks.cast_shadows = true;
        objects.push(rocks);
        if reef.coral {
            // On the biggest rock's flank, toward the open water, and one at its foot.
            let (_, _, size, _) = reef.rocks[0];
            for (k, (dx, dz, up, s)) in [
                (0.35 * size, 0.5 * size, 0.45 * size, 1.3),
                (-0.9 * size, -0.4 * size, 0.0, 0.9),
            ]
            .into_iter()
            .enumerate()
            {
                let mut at = on_floor(reef.at.0 + dx, reef.at.1 + dz);
                at.y = at.y.max(c.y + up - 0.2 * size) - 0.05;
                let mut o = obj(&format!("coral.{i}{k}"), "coral", "coral", at);
                o.rotation_deg = Some([0.0, deg(rng.range(0.0, 360.0)), 0.0]);
                o.scale = Scale::Uniform(cm(s));
                objects.push(o);
            }
        }
    }
    for (k, &(x, z, mesh, s)) in WEEDS.iter().enumerate() {
        let mut o = obj(
            &format!("{mesh}.{k}"),
            mesh,
            mesh,
            on_floor(x, z) - Vec3::Y * 0.05,
        );
        o.rotation_deg = Some([0.0, deg(rng.range(0.0, 360.0)), 0.0]);
        o.scale = Scale::Uniform(cm(s));
        // The swell rocks the weed to and fro: across the pier, a few degrees.
        o.animation = Some(AnimDesc::Swing {
            axis: [1.0, 0.0, 0.0],
            amplitude_deg: deg(rng.range(5.0, 9.0)),
            period: cm(rng.range(4.5, 6.5)),
            phase_deg: deg(rng.range(0.0, 360.0)),
        });
        o.cast_shadows = false;
        objects.push(o);
    }
    // The wreck lies over on its side, half sunk into the sand, bow toward the shore.
    let w = on_floor(WRECK.0, WRECK.1);
    let mut wreck = obj("wreck", "wreck", "wreck_wood", w + Vec3::Y * 0.2);
    wreck.rotation_deg = Some([6.0, deg(pier.yaw_deg + 160.0), 28.0]);
    objects.push(wreck);
    let b = on_floor(WRECK.0 - 2.6, WRECK.1 - 1.4);
    let mut barrel = obj("wreck.barrel", "barrel", "barrel_wood", b + Vec3::Y * 0.3);
    barrel.rotation_deg = Some([90.0, deg(pier.yaw_deg + 35.0), 0.0]);
    objects.push(barrel);
    let mut keel = obj("boat_keel", "boat_keel", "antifouling", Vec3::ZERO);
    keel.parent = Some(Ref::from("boat"));
    objects.push(keel);
    objects
}
