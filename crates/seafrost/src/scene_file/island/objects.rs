//! The island's objects: the terrain tiles, the rocks, the pier and its props, the boat
//! house, the frozen corner, the windmill, the palms and bushes, the boat, and the glTF flags.
//! Every draw of the seeded [`Rng`] is made here, in the order [`objects`] calls the sections.

use super::{Ground, PierFrame, cm, cm3, deg};
use crate::scene::noise::Rng;
use crate::scene::procedural::PalmTrunkParams;
use crate::scene::terrain::TerrainParams;
use crate::scene_file::{
    AnimDesc, DragDesc, FloatingDesc, FrostDesc, GltfDesc, ObjectDesc, Ref, Scale, ScheduleDesc,
};
use glam::{Vec2, Vec3};

/// A pier lamp's light: its name and where it shines from (pier-local).
pub(super) struct PierLamp {
    pub name: String,
    pub at: [f32; 3],
}

/// Where the windmill stands: its xz position and the lowest ground around its foot.
pub(super) struct MillSite {
    pub at: Vec2,
    pub base: f32,
}

/// Every object of the island, in file order, and the pier lamps' lights. The random draws
/// (rocks, then palms, then bushes) take `rng` in this order.
pub(super) fn objects(
    ground: &Ground,
    pier: &PierFrame,
    mill: &MillSite,
    trunks: &[PalmTrunkParams],
    rng: &mut Rng,
) -> (Vec<ObjectDesc>, Vec<PierLamp>) {
    let mut objects = terrain_tiles(ground.terrain);
    let (rocks, placed) = rocks(ground, pier, rng);
    objects.extend(rocks);
    let (on_pier, lamps) = pier_props(ground, pier);
    objects.extend(on_pier);

    // The boat house, on the sand beside the pier root.
    let house = pier.world(-6.0, 0.0, 9.0);
    objects.extend(boat_house(ground, pier, house));
    objects.extend(frozen_corner(ground, pier, house));
    objects.extend(windmill(pier, mill));

    // Palms along the beach by the pier, bushes on the grass.
    let mut trees: Vec<Vec2> = vec![Vec2::new(house.x, house.z), mill.at];
    objects.extend(palms(ground, pier, trunks, &placed, &mut trees, rng));
    objects.extend(bushes(ground, &mut trees, rng));
    objects.extend(boat(pier));
    objects.extend(glass_floats(pier));
    (objects, lamps)
}

/// Three glass fishing floats on the water by the pier end, riding the waves half under.
fn glass_floats(pier: &PierFrame) -> Vec<ObjectDesc> {
    [(-4.0, 3.2), (1.5, -3.4), (-9.0, -3.8)]
        .iter()
        .enumerate()
        .map(|(k, &(x, z))| {
            let w = pier.world(pier.length + x, 0.0, z);
            let mut o = obj(
                &format!("glass_float.{k}"),
                "glass_float",
                "float_glass",
                cm3(Vec3::new(w.x, 0.05, w.z)),
            );
            // Dynamic, moored where it is: a 0.56 m box of the ball's size whose mass puts its
            // waterline where the kinematic float's was, 5 cm below its centre, its centre
            // of mass 12 cm low (a uniform cube of its density would float tilted).
            let half = 0.28;
            let draft = half - 0.05;
            let mut f = FloatingDesc::dynamic(
                [half; 3],
                cm(draft * crate::scene::buoyant::WATER_DENSITY * 4.0 * half * half),
            );
            f.centre_of_mass = Some([0.0, -0.12, 0.0]);
            f.drag = Some(DragDesc {
                linear: 2.0,
                quadratic: 0.4,
                angular: 2.0,
            });
            o.floating = Some(f);
            o.cast_shadows = false;
            o
        })
        .collect()
}

fn obj(name: &str, mesh: &str, mat: &str, at: [f32; 3]) -> ObjectDesc {
    ObjectDesc::new(name, mesh, mat, at)
}

/// The ground, in tiles so that each light and cascade draws only the pieces it reaches.
fn terrain_tiles(terrain: &TerrainParams) -> Vec<ObjectDesc> {
    let mut objects: Vec<ObjectDesc> = terrain
        .tile_names()
        .iter()
        .map(|m| {
            obj(
                &m.replacen("island", "terrain", 1),
                m,
                "terrain",
                [0.0, 0.0, 0.0],
            )
        })
        .map(|mut o| {
            // The reflection draws the coarse whole-terrain LOD instead (one draw, not 16).
            o.in_reflection = crate::scene::InReflection::Hidden;
            o
        })
        .collect();
    let mut lod = obj(
        "terrain.reflection",
        &format!("{}.reflection", terrain.name),
        "terrain",
        [0.0, 0.0, 0.0],
    );
    lod.in_reflection = crate::scene::InReflection::Only;
    lod.cast_shadows = false;
    objects.push(lod);
    objects
}

/// Whether a rock of radius `r` at `p` keeps clear of the `placed` ones ((xz, radius)).
fn free(placed: &[(Vec2, f32)], p: Vec2, r: f32) -> bool {
    placed.iter().all(|(q, rq)| q.distance(p) > (r + rq) * 0.9)
}

/// Rock number `n` at `p` (xz), `size` across and sunk `sink` of that into the ground; its
/// mesh, tilt, turn and scale are drawn from `rng`.
fn rock(ground: &Ground, rng: &mut Rng, n: usize, p: Vec2, size: f32, sink: f32) -> ObjectDesc {
    let rock_names = ["rock_a", "rock_b", "rock_c", "rock_d"];
    let mesh = rock_names[(rng.f32() * 4.0) as usize % 4];
    let floor = ground.h(p.x, p.y);
    let mut o = obj(
        &format!("rock.{n:02}"),
        mesh,
        "rock",
        cm3(Vec3::new(p.x, floor - sink * size, p.y)),
    );
    o.rotation_deg = Some([
        deg(rng.range(-8.0, 8.0)),
        deg(rng.range(0.0, 360.0)),
        deg(rng.range(-8.0, 8.0)),
    ]);
    let s = [
        cm(size * rng.range(0.85, 1.15)),
        cm(size * rng.range(0.8, 1.0)),
        cm(size * rng.range(0.85, 1.15)),
    ];
    o.scale = Scale::PerAxis(s);
    o
}

/// The rocks: cliff rocks, boulders and outcrops, each clear of the others; and where they
/// lie ((xz, radius), the boulders' with a metre more), which the palms keep clear of too.
fn rocks(ground: &Ground, pier: &PierFrame, rng: &mut Rng) -> (Vec<ObjectDesc>, Vec<(Vec2, f32)>) {
    let mut objects = vec![];
    // Cliff rocks along the south coast, in and at the edge of the water.
    let cliff_az = ground.terrain.cliff_azimuth_deg;
    let mut placed: Vec<(Vec2, f32)> = vec![]; // (xz, radius) of rocks, to keep them apart
    let mut tries = 0;
    while placed.len() < 9 && tries < 400 {
        tries += 1;
        let az = cliff_az + rng.range(-32.0, 32.0);
        let r = ground.coast_distance(az) + rng.range(-4.0, 3.0);
        let p = Vec2::new(az.to_radians().sin(), az.to_radians().cos()) * r;
        let size = rng.range(2.5, 5.5);
        if free(&placed, p, size) {
            placed.push((p, size));
            let o = rock(ground, rng, objects.len(), p, size, 0.35);
            objects.push(o);
        }
    }
    // Boulders on the beaches and in the shallows (not on the pier line).
    tries = 0;
    let mut boulders = 0;
    while boulders < 10 && tries < 600 {
        tries += 1;
        let az = rng.range(20.0, 160.0);
        let r = ground.coast_distance(az) + rng.range(-10.0, 6.0);
        let p = Vec2::new(az.to_radians().sin(), az.to_radians().cos()) * r;
        let size = rng.range(0.6, 1.6);
        if free(&placed, p, size + 1.0) && !pier.near_line(p) && ground.slope(p.x, p.y) < 0.5 {
            placed.push((p, size + 1.0));
            let o = rock(ground, rng, objects.len(), p, size, 0.3);
            objects.push(o);
            boulders += 1;
        }
    }
    // Outcrops on the upper slopes.
    tries = 0;
    let mut outcrops = 0;
    while outcrops < 4 && tries < 600 {
        tries += 1;
        let p = Vec2::new(rng.range(-70.0, 70.0), rng.range(-70.0, 60.0));
        let g = ground.h(p.x, p.y);
        let size = rng.range(1.5, 3.0);
        if g > 12.0 && ground.slope(p.x, p.y) > 0.35 && free(&placed, p, size) {
            placed.push((p, size));
            let o = rock(ground, rng, objects.len(), p, size, 0.45);
            objects.push(o);
            outcrops += 1;
        }
    }
    (objects, placed)
}

/// The pier's objects (the deck on its posts, the lamps, the flagpole, the cargo) and the
/// lamps' lights.
fn pier_props(ground: &Ground, pier: &PierFrame) -> (Vec<ObjectDesc>, Vec<PierLamp>) {
    let mut objects = vec![];
    // The pier and everything on it (pier-local coordinates, x out to sea).
    let mut deck = obj(
        "pier",
        "pier_deck",
        "wood",
        cm3(pier.world(0.0, pier.deck, 0.0)),
    );
    deck.rotation_deg = Some([0.0, pier.yaw_deg, 0.0]);
    objects.push(deck);
    for (k, &x) in pier.post_xs.iter().enumerate() {
        for (side, z) in [("n", -1.45f32), ("s", 1.45)] {
            let w = pier.world(x, 0.0, z);
            let floor = ground.h(w.x, w.z);
            let bottom = floor - 0.6;
            let top = pier.deck - 0.25;
            let mut o = obj(
                &format!("pier_post.{k:02}{side}"),
                "pier_post",
                "wood_dark",
                [x, cm(bottom - pier.deck), z],
            );
            o.parent = Some(Ref::from("pier"));
            o.scale = Scale::PerAxis([1.0, cm(top - bottom), 1.0]);
            objects.push(o);
        }
    }
    let lamp_xs = [9.0f32, 21.0, 33.0];
    let mut lamps = vec![];
    for (k, &x) in lamp_xs.iter().enumerate() {
        for (side, z) in [("n", -1.2f32), ("s", 1.2)] {
            let xx = if side == "n" { x } else { x + 6.0 };
            let name = format!("lamp.{k}{side}");
            let mut p = obj(
                &format!("{name}.post"),
                "lamp_post",
                "lamp_paint",
                [xx, 0.0, z],
            );
            p.parent = Some(Ref::from("pier"));
            objects.push(p);
            let mut g = obj(
                &format!("{name}.globe"),
                "lamp_globe",
                "lamp_glass",
                [xx, 3.2, z],
            );
            g.parent = Some(Ref::from("pier"));
            g.cast_shadows = false;
            objects.push(g);
            lamps.push(PierLamp {
                name,
                at: [xx, 3.5, z],
            });
        }
    }
    let mut pole = obj(
        "flagpole",
        "flagpole",
        "iron",
        [pier.length - 0.6, 0.0, 0.9],
    );
    pole.parent = Some(Ref::from("pier"));
    objects.push(pole);
    let cargo: [(&str, &str, [f32; 3], [f32; 3]); 7] = [
        ("barrel.0", "barrel", [40.5, 0.0, 0.7], [0.0, 0.0, 0.0]),
        ("barrel.1", "barrel", [41.3, 0.0, 0.2], [0.0, 40.0, 0.0]),
        ("barrel.2", "barrel", [39.8, 0.36, -0.3], [90.0, 15.0, 0.0]),
        ("crate.0", "crate", [27.0, 0.4, 0.8], [0.0, 12.0, 0.0]),
        ("crate.1", "crate", [27.1, 1.2, 0.75], [0.0, -9.0, 0.0]),
        ("crate.2", "crate", [28.0, 0.4, 0.9], [0.0, 30.0, 0.0]),
        ("barrel.3", "barrel", [14.0, 0.0, -0.9], [0.0, 0.0, 0.0]),
    ];
    for (name, mesh, at, rot) in cargo {
        let mat = if mesh == "crate" {
            "wood_dark"
        } else {
            "barrel_wood"
        };
        let mut o = obj(name, mesh, mat, at);
        o.parent = Some(Ref::from("pier"));
        o.rotation_deg = Some(rot);
        objects.push(o);
    }
    (objects, lamps)
}

/// The boat house at `house` (on the sand beside the pier root), and barrels beside it.
fn boat_house(ground: &Ground, pier: &PierFrame, house: Vec3) -> Vec<ObjectDesc> {
    let mut objects = vec![];
    let mut base = f32::MAX;
    for (dx, dz) in [
        (-2.5, -2.0),
        (2.5, -2.0),
        (-2.5, 2.0),
        (2.5, 2.0),
        (0.0, 0.0),
    ] {
        let w = house + pier.dir * dx + pier.side * dz;
        base = base.min(ground.h(w.x, w.z));
    }
    let mut walls = obj(
        "house",
        "house_walls",
        "wood_dark",
        cm3(Vec3::new(house.x, base - 0.3, house.z)),
    );
    walls.rotation_deg = Some([0.0, deg(pier.yaw_deg + 90.0), 0.0]);
    objects.push(walls);
    let mut roof = obj("house_roof", "house_roof", "roof_tiles", [0.0, 2.6, 0.0]);
    roof.parent = Some(Ref::from("house"));
    objects.push(roof);
    for (k, (dx, dz)) in [(3.2f32, -1.0f32), (3.4, 0.2), (-2.8, 2.4)]
        .iter()
        .enumerate()
    {
        let w = house + pier.side * *dx + pier.dir * *dz;
        let mut b = obj(
            &format!("beach_barrel.{k}"),
            "barrel",
            "barrel_wood",
            cm3(Vec3::new(w.x, ground.h(w.x, w.z) - 0.05, w.z)),
        );
        b.rotation_deg = Some([0.0, deg(k as f32 * 47.0), 0.0]);
        objects.push(b);
    }
    objects
}

/// A frost layer of `amount`, on a `schedule` or always.
fn frozen(amount: f32, schedule: Option<ScheduleDesc>) -> FrostDesc {
    FrostDesc {
        amount,
        snow_space: Default::default(),
        schedule,
    }
}

/// The frozen corner (seed: "Frozen Surfaces"): reused props on the sand behind the boat
/// house, frozen by the one switch, a barrel that freezes and thaws on a loop, and a second
/// copy of the glTF flag ([`flags`]), frozen too.
fn frozen_corner(ground: &Ground, pier: &PierFrame, house: Vec3) -> Vec<ObjectDesc> {
    let mut objects = vec![];
    let corner = house - pier.side * 5.5 - pier.dir * 1.0;
    for (k, (name, mesh, mat, dx, dz, y, yaw)) in [
        (
            "frozen.crate.0",
            "crate",
            "wood_dark",
            0.0f32,
            0.0f32,
            0.4f32,
            10.0f32,
        ),
        (
            "frozen.crate.1",
            "crate",
            "wood_dark",
            0.1,
            0.05,
            1.2,
            -14.0,
        ),
        (
            "frozen.barrel",
            "barrel",
            "barrel_wood",
            1.6,
            -0.6,
            0.0,
            30.0,
        ),
        ("frozen.rock", "rock_a", "rock", -1.8, 0.9, 0.1, 0.0),
    ]
    .into_iter()
    .enumerate()
    {
        let w = corner + pier.side * dz + pier.dir * dx;
        let mut o = obj(
            name,
            mesh,
            mat,
            cm3(Vec3::new(w.x, ground.h(w.x, w.z) + y - 0.05, w.z)),
        );
        o.rotation_deg = Some([0.0, deg(yaw + k as f32 * 3.0), 0.0]);
        o.frost = Some(frozen(1.0, None));
        objects.push(o);
    }
    let w = corner + pier.dir * 3.2 + pier.side * 0.4;
    let mut looping = obj(
        "frozen.barrel.loop",
        "barrel",
        "barrel_wood",
        cm3(Vec3::new(w.x, ground.h(w.x, w.z) - 0.05, w.z)),
    );
    looping.frost = Some(frozen(
        1.0,
        Some(ScheduleDesc {
            mode: crate::frozen::FreezeMode::Loop,
            start: 0.0,
            duration: 3.0,
            hold: 2.0,
        }),
    ));
    objects.push(looping);
    let flag_pole_at = corner - pier.dir * 2.2 + pier.side * 0.6;
    let mut pole = obj(
        "frozen.flagpole",
        "flagpole",
        "iron",
        cm3(Vec3::new(
            flag_pole_at.x,
            ground.h(flag_pole_at.x, flag_pole_at.z) - 0.1,
            flag_pole_at.z,
        )),
    );
    pole.frost = Some(frozen(1.0, None));
    objects.push(pole);
    objects
}

/// The windmill: on the slope above the pier, the flattest spot at 10-18 m.
pub(super) fn windmill_site(ground: &Ground) -> MillSite {
    let mut best = (f32::MAX, Vec2::ZERO);
    for i in 0..60 {
        for j in 0..60 {
            let p = Vec2::new(20.0 + i as f32, -30.0 + j as f32);
            let g = ground.h(p.x, p.y);
            if (10.0..18.0).contains(&g) {
                let score = ground.slope(p.x, p.y) + 0.004 * p.distance(Vec2::new(45.0, 5.0));
                if score < best.0 {
                    best = (score, p);
                }
            }
        }
    }
    let wp = best.1;
    let mut wbase = f32::MAX;
    for k in 0..8 {
        let a = k as f32 / 8.0 * std::f32::consts::TAU;
        wbase = wbase.min(ground.h(wp.x + 2.4 * a.cos(), wp.y + 2.4 * a.sin()));
    }
    MillSite {
        at: wp,
        base: wbase,
    }
}

/// The windmill at `mill`: its tower, the roof, and the spars that turn with the sails.
fn windmill(pier: &PierFrame, mill: &MillSite) -> Vec<ObjectDesc> {
    let (wp, wbase) = (mill.at, mill.base);
    let mut objects = vec![];
    // Face the sails toward the pier.
    let to_pier = (Vec2::new(pier.root.x, pier.root.z) - wp).normalize();
    let tower_yaw = deg(to_pier.x.atan2(to_pier.y).to_degrees());
    let mut tower = obj(
        "windmill",
        "windmill_tower",
        "plaster",
        cm3(Vec3::new(wp.x, wbase - 0.4, wp.y)),
    );
    tower.rotation_deg = Some([0.0, tower_yaw, 0.0]);
    objects.push(tower);
    let mut wroof = obj(
        "windmill_roof",
        "windmill_roof",
        "roof_tiles",
        [0.0, 9.0, 0.0],
    );
    wroof.parent = Some(Ref::from("windmill"));
    objects.push(wroof);
    let mut spars = obj(
        "windmill_spars",
        "windmill_spars",
        "wood_dark",
        [0.0, 8.4, 2.1],
    );
    spars.parent = Some(Ref::from("windmill"));
    spars.animation = Some(AnimDesc::Spin {
        axis: [0.0, 0.0, 1.0],
        speed_deg: 40.0,
    });
    objects.push(spars);
    let mut sails = obj(
        "windmill_sails",
        "windmill_sails",
        "sail_cloth",
        [0.0, 0.0, 0.0],
    );
    sails.parent = Some(Ref::from("windmill_spars"));
    objects.push(sails);
    objects
}

/// Palms along the beach by the pier, clear of the `placed` rocks, the pier line and the
/// `trees` (to which they are added); their lean, sway and crowns are drawn from `rng`.
fn palms(
    ground: &Ground,
    pier: &PierFrame,
    trunks: &[PalmTrunkParams],
    placed: &[(Vec2, f32)],
    trees: &mut Vec<Vec2>,
    rng: &mut Rng,
) -> Vec<ObjectDesc> {
    let mut objects = vec![];
    let mut palms = 0;
    let mut tries = 0;
    while palms < 9 && tries < 2000 {
        tries += 1;
        let az = rng.range(40.0, 150.0);
        let r = ground.coast_distance(az) - rng.range(6.0, 22.0);
        let p = Vec2::new(az.to_radians().sin(), az.to_radians().cos()) * r;
        let g = ground.h(p.x, p.y);
        if !(1.7..5.0).contains(&g) || ground.slope(p.x, p.y) > 0.35 || pier.near_line(p) {
            continue;
        }
        if trees.iter().any(|q| q.distance(p) < 7.0) || !free(placed, p, 1.0) {
            continue;
        }
        trees.push(p);
        let t = palms % 3;
        let trunk = &trunks[t];
        let name = format!("palm.{palms}");
        let mut o = obj(
            &name,
            &format!("palm_trunk_{t}"),
            "bark",
            cm3(Vec3::new(p.x, g - 0.2, p.y)),
        );
        // Lean toward the sea, a bit at random.
        let seaward = p.normalize();
        let yaw = deg((-seaward.y).atan2(seaward.x).to_degrees() + rng.range(-40.0, 40.0));
        o.rotation_deg = Some([0.0, yaw, 0.0]);
        o.animation = Some(AnimDesc::Swing {
            axis: [0.0, 0.0, 1.0],
            amplitude_deg: deg(rng.range(0.8, 1.6)),
            period: cm(rng.range(3.5, 5.5)),
            phase_deg: deg(rng.range(0.0, 360.0)),
        });
        objects.push(o);
        let mut crown = obj(
            &format!("{name}.crown"),
            &format!("palm_crown_{}", palms % 2),
            "palm_leaf",
            cm3(trunk.top()),
        );
        crown.parent = Some(Ref::from(name.as_str()));
        crown.rotation_deg = Some([0.0, deg(rng.range(0.0, 360.0)), 0.0]);
        objects.push(crown);
        palms += 1;
    }
    objects
}

/// Bushes on the grass, clear of the `trees` (to which they are added); their sizes and turns
/// are drawn from `rng`.
fn bushes(ground: &Ground, trees: &mut Vec<Vec2>, rng: &mut Rng) -> Vec<ObjectDesc> {
    let mut objects = vec![];
    let mut bushes = 0;
    let mut tries = 0;
    while bushes < 12 && tries < 3000 {
        tries += 1;
        let az = rng.range(0.0, 360.0);
        let r = ground.coast_distance(az) * rng.range(0.45, 0.9);
        let p = Vec2::new(az.to_radians().sin(), az.to_radians().cos()) * r;
        let g = ground.h(p.x, p.y);
        if !(3.0..20.0).contains(&g)
            || ground.slope(p.x, p.y) > 0.6
            || trees.iter().any(|q| q.distance(p) < 5.0)
        {
            continue;
        }
        trees.push(p);
        let size = rng.range(0.9, 1.8);
        let mut o = obj(
            &format!("bush.{bushes:02}"),
            "bush",
            "bush_leaf",
            cm3(Vec3::new(p.x, g - 0.25 * size, p.y)),
        );
        o.scale = Scale::PerAxis([
            cm(size * rng.range(0.9, 1.3)),
            cm(size * 0.8),
            cm(size * rng.range(0.9, 1.3)),
        ]);
        o.rotation_deg = Some([0.0, deg(rng.range(0.0, 360.0)), 0.0]);
        objects.push(o);
        bushes += 1;
    }
    objects
}

/// The boat: circles off the pier end, facing where it goes.
fn boat(pier: &PierFrame) -> Vec<ObjectDesc> {
    let mut objects = vec![];
    let centre = pier.world(pier.length + 8.0, 0.0, 30.0);
    let n = 8;
    let radius = 18.0;
    let points: Vec<[f32; 3]> = (0..n)
        .map(|k| {
            let a = std::f32::consts::PI - k as f32 / n as f32 * std::f32::consts::TAU;
            cm3(Vec3::new(
                centre.x + radius * a.cos(),
                0.0,
                centre.z + radius * 0.75 * a.sin(),
            ))
        })
        .collect();
    let mut boat = obj("boat", "boat_hull", "hull_paint", [0.0, 0.45, 0.0]);
    boat.rotation_deg = Some([0.0, -90.0, 0.0]);
    // The hull is 6 m × 2.2 m; its deck (the origin) rides 0.45 m above the water. Dynamic:
    // a box of its waterline's length and beam (5.2 m × 1.7 m, 0.7 m deep) of 1.8 t with its
    // centre of mass 0.15 m low (engine and keel), placed so that at rest its waterline is
    // where the kinematic hull's was; its path sets where it goes and its heading, the waves
    // its heave, pitch and roll.
    let (half, mass) = ([2.6, 0.35, 0.85], 1800.0);
    let draft = mass / (crate::scene::buoyant::WATER_DENSITY * 4.0 * half[0] * half[2]);
    let mut f = FloatingDesc::dynamic(half, mass);
    f.centre = Some([0.0, cm(-0.45 - draft + half[1]), 0.0]);
    f.centre_of_mass = Some([0.0, -0.15, 0.0]);
    // Pitch and roll damped at about a quarter of critical: a hull loses its motion to the
    // waves it radiates (and the box has no added mass to slow it); the default drag's 3 %
    // would ring at the box's 1 s pitch period on every steep crest.
    f.drag = Some(DragDesc {
        linear: 3.0,
        quadratic: 0.4,
        angular: 12.0,
    });
    boat.floating = Some(f);
    boat.animation = Some(AnimDesc::Path {
        points,
        duration: 30.0,
        face: true,
    });
    objects.push(boat);
    let mut cabin = obj("boat_cabin", "boat_cabin", "cabin_paint", [-0.9, 0.05, 0.0]);
    cabin.parent = Some(Ref::from("boat"));
    objects.push(cabin);
    let mut mast = obj("boat_mast", "boat_mast", "iron", [1.2, 0.0, 0.0]);
    mast.parent = Some(Ref::from("boat"));
    objects.push(mast);
    objects
}

/// The glTF flags: one flies from the pole at the pier end, the frozen corner's is frozen.
pub(super) fn flags(pier: &PierFrame) -> Vec<GltfDesc> {
    // The flag flies from the pole at the pier end.
    vec![
        GltfDesc {
            path: "assets/flag.glb".into(),
            name: Some("flag".into()),
            translation: [pier.length - 0.6, 6.5 - 1.3, 0.9],
            rotation_deg: Some([0.0, -90.0, 0.0]),
            rotation: None,
            scale: Scale::default(),
            parent: Some(Ref::from("pier")),
            cast_shadows: true,
            frost: None,
        },
        // The frozen corner's flag: the same glTF asset, frozen.
        GltfDesc {
            path: "assets/flag.glb".into(),
            name: Some("frozen_flag".into()),
            translation: [0.0, 6.5 - 1.3, 0.0],
            rotation_deg: Some([0.0, deg(pier.yaw_deg), 0.0]),
            rotation: None,
            scale: Scale::default(),
            parent: Some(Ref::from("frozen.flagpole")),
            cast_shadows: true,
            frost: Some(frozen(1.0, None)),
        },
    ]
}
