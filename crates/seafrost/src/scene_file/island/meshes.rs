//! The island's procedural meshes: the rocks, the bush and the simple shapes, the lamp post,
//! the pier deck, the boat house, the windmill, the palms and the boat.

use super::{PierFrame, cm3};
use crate::scene::procedural::{HullParams, PalmFrondParams, PalmTrunkParams, RockParams};
use crate::scene_file::{BoxDesc, CylinderDesc, MeshDesc, SphereDesc};
use glam::{Quat, Vec3};

/// Every mesh of the island, in file order; `trunks` are the palm trunks ([`palm_trunks`]).
pub(super) fn meshes(pier: &PierFrame, trunks: &[PalmTrunkParams]) -> Vec<MeshDesc> {
    let mut meshes = shapes();
    meshes.push(lamp_post());
    meshes.push(pier_deck(pier));
    meshes.extend(boat_house());
    meshes.extend(windmill());
    meshes.extend(palms(trunks));
    meshes.extend(boat());
    meshes
}

/// The rocks and the bush (unit-radius procedural rocks, scaled per object) and the simple
/// shapes: pier post, barrel, crate, lamp globe, flagpole.
fn shapes() -> Vec<MeshDesc> {
    let rock_mesh =
        |name: &str, seed: u32, subdivisions: u32, roughness: f32, stretch: [f32; 3]| MeshDesc {
            rock: Some(RockParams {
                radius: 1.0,
                seed,
                subdivisions,
                roughness,
                stretch,
                flatten: 0.3,
            }),
            ..shape(name)
        };
    vec![
        rock_mesh("rock_a", 11, 3, 0.4, [1.0, 0.75, 1.1]),
        rock_mesh("rock_b", 12, 3, 0.35, [1.2, 0.6, 0.9]),
        rock_mesh("rock_c", 13, 2, 0.45, [0.9, 1.0, 0.9]),
        rock_mesh("rock_d", 14, 2, 0.3, [1.0, 0.5, 1.0]),
        rock_mesh("bush", 21, 2, 0.55, [1.0, 0.8, 1.0]),
        MeshDesc {
            cylinder: Some(CylinderDesc {
                radius: 0.16,
                height: 1.0,
                segments: 10,
                top_radius: None,
            }),
            ..shape("pier_post")
        },
        MeshDesc {
            cylinder: Some(CylinderDesc {
                radius: 0.36,
                height: 0.95,
                segments: 14,
                top_radius: Some(0.34),
            }),
            ..shape("barrel")
        },
        MeshDesc {
            cuboid: Some(BoxDesc {
                size: [0.8, 0.8, 0.8],
            }),
            ..shape("crate")
        },
        MeshDesc {
            sphere: Some(SphereDesc {
                radius: 0.17,
                segments: 12,
                rings: 8,
            }),
            ..shape("lamp_globe")
        },
        // A glass fishing float (a blended material: `scene.transparent`).
        MeshDesc {
            sphere: Some(SphereDesc {
                radius: 0.35,
                segments: 20,
                rings: 12,
            }),
            ..shape("glass_float")
        },
        MeshDesc {
            cylinder: Some(CylinderDesc {
                radius: 0.055,
                height: 6.5,
                segments: 8,
                top_radius: Some(0.04),
            }),
            ..shape("flagpole")
        },
    ]
}

/// The lamp post: a base plate, a pole, and a little crown under the globe.
fn lamp_post() -> MeshDesc {
    MeshDesc {
        parts: vec![
            part_box([0.3, 0.08, 0.3], [0.0, 0.04, 0.0]),
            MeshDesc {
                cylinder: Some(CylinderDesc {
                    radius: 0.05,
                    height: 2.95,
                    segments: 8,
                    top_radius: Some(0.035),
                }),
                ..Default::default()
            },
            MeshDesc {
                cylinder: Some(CylinderDesc {
                    radius: 0.05,
                    height: 0.12,
                    segments: 8,
                    top_radius: Some(0.12),
                }),
                translation: [0.0, 2.92, 0.0],
                ..Default::default()
            },
        ],
        ..shape("lamp_post")
    }
}

/// The pier deck, in pier-local coordinates (x out to sea, z across, the deck's top at y 0):
/// planks, two stringers, a crossbeam over each pair of posts, and the railing.
fn pier_deck(pier: &PierFrame) -> MeshDesc {
    let (len, width) = (pier.length, 3.0f32);
    let mut deck_parts = vec![];
    let planks = (len / 0.25) as usize;
    for k in 0..planks {
        let x = 0.125 + k as f32 * 0.25;
        deck_parts.push(part_box([0.22, 0.06, width], [x, -0.03, 0.0]));
    }
    for z in [-1.3f32, 1.3] {
        deck_parts.push(part_box([len, 0.24, 0.2], [len * 0.5, -0.18, z]));
    }
    for &x in &pier.post_xs {
        deck_parts.push(part_box([0.22, 0.2, width + 0.4], [x, -0.4, 0.0]));
    }
    // Railing on the north side, posts every 2 m.
    let mut x = 1.0;
    while x < len {
        deck_parts.push(part_box([0.08, 0.95, 0.08], [x, 0.475, -1.42]));
        x += 2.0;
    }
    deck_parts.push(part_box([len - 1.0, 0.07, 0.1], [len * 0.5, 0.95, -1.42]));
    MeshDesc {
        parts: deck_parts,
        ..shape("pier_deck")
    }
}

/// The boat house: walls with a door gap look (two boxes), and a pitched roof.
fn boat_house() -> Vec<MeshDesc> {
    vec![
        MeshDesc {
            parts: vec![
                part_box([4.4, 2.6, 3.4], [0.0, 1.3, 0.0]),
                part_box([0.9, 1.9, 0.06], [0.6, 0.95, 1.72]),
            ],
            ..shape("house_walls")
        },
        MeshDesc {
            parts: vec![
                MeshDesc {
                    cuboid: Some(BoxDesc {
                        size: [5.0, 0.12, 2.2],
                    }),
                    translation: [0.0, 0.52, 0.9],
                    rotation_deg: Some([28.0, 0.0, 0.0]),
                    ..Default::default()
                },
                MeshDesc {
                    cuboid: Some(BoxDesc {
                        size: [5.0, 0.12, 2.2],
                    }),
                    translation: [0.0, 0.52, -0.9],
                    rotation_deg: Some([-28.0, 0.0, 0.0]),
                    ..Default::default()
                },
            ],
            ..shape("house_roof")
        },
    ]
}

/// The windmill: a tapered tower, a conical roof, and four sails on a hub.
fn windmill() -> Vec<MeshDesc> {
    let mut sail_parts = vec![MeshDesc {
        cylinder: Some(CylinderDesc {
            radius: 0.3,
            height: 0.6,
            segments: 10,
            top_radius: None,
        }),
        rotation_deg: Some([90.0, 0.0, 0.0]),
        translation: [0.0, 0.0, 0.3],
        ..Default::default()
    }];
    let mut spar_parts = vec![];
    for k in 0..4 {
        let roll = k as f32 * 90.0;
        let r = Quat::from_rotation_z(roll.to_radians());
        let spar = r * Vec3::new(0.0, 2.9, 0.0);
        spar_parts.push(MeshDesc {
            cuboid: Some(BoxDesc {
                size: [0.16, 5.6, 0.16],
            }),
            translation: cm3(spar),
            rotation_deg: Some([0.0, 0.0, roll]),
            ..Default::default()
        });
        let sail = r * Vec3::new(0.65, 3.3, 0.0);
        sail_parts.push(MeshDesc {
            cuboid: Some(BoxDesc {
                size: [1.1, 4.4, 0.04],
            }),
            translation: cm3(sail),
            rotation_deg: Some([0.0, 0.0, roll]),
            ..Default::default()
        });
    }
    vec![
        MeshDesc {
            cylinder: Some(CylinderDesc {
                radius: 2.4,
                height: 9.0,
                segments: 20,
                top_radius: Some(1.7),
            }),
            ..shape("windmill_tower")
        },
        MeshDesc {
            cylinder: Some(CylinderDesc {
                radius: 2.0,
                height: 2.6,
                segments: 20,
                top_radius: Some(0.0),
            }),
            ..shape("windmill_roof")
        },
        MeshDesc {
            parts: sail_parts,
            ..shape("windmill_sails")
        },
        MeshDesc {
            parts: spar_parts,
            ..shape("windmill_spars")
        },
    ]
}

/// Palms: three trunk shapes (the crowns sit on their tops, [`PalmTrunkParams::top`]).
pub(super) fn palm_trunks() -> [PalmTrunkParams; 3] {
    [
        PalmTrunkParams {
            height: 7.5,
            radius: 0.22,
            bend: 1.8,
            segments: 8,
            rings: 14,
        },
        PalmTrunkParams {
            height: 6.2,
            radius: 0.2,
            bend: 1.1,
            segments: 8,
            rings: 12,
        },
        PalmTrunkParams {
            height: 8.4,
            radius: 0.24,
            bend: 2.4,
            segments: 8,
            rings: 16,
        },
    ]
}

/// The palm meshes: a trunk for each of `trunks`, and two crowns.
fn palms(trunks: &[PalmTrunkParams]) -> Vec<MeshDesc> {
    let mut meshes = vec![];
    for (i, t) in trunks.iter().enumerate() {
        meshes.push(MeshDesc {
            palm_trunk: Some(t.clone()),
            ..shape(&format!("palm_trunk_{i}"))
        });
    }
    meshes.push(MeshDesc {
        palm_fronds: Some(PalmFrondParams {
            count: 9,
            length: 3.4,
            droop: 0.55,
            leaflets: 14,
            seed: 1,
        }),
        ..shape("palm_crown_0")
    });
    meshes.push(MeshDesc {
        palm_fronds: Some(PalmFrondParams {
            count: 11,
            length: 3.0,
            droop: 0.7,
            leaflets: 12,
            seed: 2,
        }),
        ..shape("palm_crown_1")
    });
    meshes
}

/// The boat: a hull, a cabin and a mast.
fn boat() -> Vec<MeshDesc> {
    vec![
        MeshDesc {
            hull: Some(HullParams {
                length: 6.0,
                beam: 2.2,
                depth: 0.9,
            }),
            ..shape("boat_hull")
        },
        MeshDesc {
            parts: vec![
                part_box([1.6, 1.1, 1.4], [0.0, 0.55, 0.0]),
                part_box([1.8, 0.08, 1.6], [0.0, 1.14, 0.0]),
            ],
            ..shape("boat_cabin")
        },
        MeshDesc {
            cylinder: Some(CylinderDesc {
                radius: 0.05,
                height: 3.2,
                segments: 8,
                top_radius: Some(0.03),
            }),
            ..shape("boat_mast")
        },
    ]
}

fn shape(name: &str) -> MeshDesc {
    MeshDesc {
        name: name.into(),
        ..Default::default()
    }
}

fn part_box(size: [f32; 3], at: [f32; 3]) -> MeshDesc {
    MeshDesc {
        cuboid: Some(BoxDesc { size }),
        translation: at,
        ..Default::default()
    }
}
