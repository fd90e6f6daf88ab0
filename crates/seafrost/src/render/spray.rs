//! The frame's spray and splashes (issue 13 part 3): the bursts `crate::water::spray` finds on
//! the CPU ocean each frame, for the two spray emitters the renderer adds to the particle
//! system (`crate::particles::spray`) when `[render.spray] enabled` and the scene has a sea.
//!
//! What raises them: crest spray around the camera in the ocean's wind; hull splashes at
//! every floating object's waterline, and bow spray where its bow cuts through the water
//! (the island's boat throws it); entry
//! splashes where an animated object's lowest vertex crosses the surface downward, and where a
//! dynamic floating body strikes the water (`crate::water::float::bodies::Impact`); surf at
//! the points where static geometry crosses the sea plane (found once per renderer). The
//! water is the water pass's CPU ocean at t and t − dt (`Water::surface_now`/`surface_prev`),
//! or a flat sea at the scene's level without the FFT water.

use crate::particles::spray::{feed_of, mist_emitter, splash_emitter};
use crate::scene::Scene;
use crate::scene::emitter::Emitter;
use crate::water::spray::{self as ws, Burst, HullPoint, SpraySettings};
use glam::{Mat4, Vec2, Vec3};
use seafrost_ocean::{SurfaceSample, WaterSurface};

/// Shore points' spacing (m).
pub const SHORE_SPACING: f32 = 3.0;
/// Objects with more vertices are not tested for entering the water (their lowest point
/// would cost a pass over their vertices every frame).
pub const ENTRY_MAX_VERTICES: usize = 4096;

/// The spray's state across frames.
#[derive(Debug, Default)]
pub struct SprayState {
    /// The shore points (computed on the first frame that needs them).
    shore: Option<Vec<Vec3>>,
    /// The spray emitters (splash, mist) and this frame's bursts of each.
    pub emitters: Vec<Emitter>,
    pub bursts: Vec<Vec<Burst>>,
}

/// A flat sea at `level` (no FFT water): still, J = 1.
struct Flat(f32);

impl WaterSurface for Flat {
    fn sample(&self, x: f32, z: f32) -> SurfaceSample {
        SurfaceSample {
            position: [x, self.0, z],
            normal: [0.0, 1.0, 0.0],
            jacobian: 1.0,
            grid_point: [x, z],
            velocity: Some([0.0; 3]),
            residual: 0.0,
            iterations: 0,
        }
    }
}

/// The lowest vertex of every animated, non-floating, non-skinned object at t and t − dt.
pub fn lowest_points(scene: &Scene, worlds: &[Mat4], prev: &[Mat4]) -> Vec<HullPoint> {
    let mut out = vec![];
    for (i, o) in scene.objects.iter().enumerate() {
        let animated = !matches!(o.animation, crate::scene::Animation::None)
            || o.parent
                .and_then(|p| scene.objects.get(p))
                .is_some_and(|p| !matches!(p.animation, crate::scene::Animation::None));
        if !animated || o.floating.is_some() || o.skin.is_some() {
            continue;
        }
        let (Some(m), Some(mp), Some(mesh)) =
            (worlds.get(i), prev.get(i), scene.meshes.get(o.mesh))
        else {
            continue;
        };
        if mesh.positions.is_empty() || mesh.positions.len() > ENTRY_MAX_VERTICES {
            continue;
        }
        // the vertex lowest now, now and a frame ago (so the speed is that point's)
        let key = |p: &[f32; 3]| m.transform_point3(Vec3::from(*p)).y;
        let j = (0..mesh.positions.len())
            .min_by(|&a, &b| key(&mesh.positions[a]).total_cmp(&key(&mesh.positions[b])))
            .unwrap_or(0);
        let now = m.transform_point3(Vec3::from(mesh.positions[j]));
        let before = mp.transform_point3(Vec3::from(mesh.positions[j]));
        out.push(HullPoint { now, before });
    }
    out
}

/// What the frame's bursts are computed from.
pub struct SprayInputs<'a> {
    pub scene: &'a Scene,
    pub settings: &'a SpraySettings,
    /// The ocean's wind: speed (m/s) and direction (xz).
    pub wind: (f32, [f32; 2]),
    /// The water at t and t − dt (None: a flat sea at the scene's level).
    pub water: Option<(&'a dyn WaterSurface, &'a dyn WaterSurface)>,
    pub worlds: &'a [Mat4],
    pub prev_worlds: &'a [Mat4],
    /// Dynamic floating bodies that struck the water this frame.
    pub impacts: &'a [crate::water::float::bodies::Impact],
    pub camera: Vec3,
    pub frame: u64,
    pub dt: f32,
}

impl SprayState {
    /// This frame's spray emitters and bursts; false (none) when the spray is off or the
    /// scene has no sea.
    pub fn prepare(&mut self, i: &SprayInputs) -> bool {
        let s = i.settings;
        self.bursts.clear();
        if !s.enabled || !i.scene.sea.enabled || i.dt.is_nan() || i.dt <= 0.0 {
            self.emitters.clear();
            return false;
        }
        let (speed, dir) = i.wind;
        let d = Vec2::from(dir).normalize_or_zero();
        let wind = d * speed;
        self.emitters = vec![splash_emitter(), mist_emitter([wind.x * 0.5, wind.y * 0.5])];
        self.bursts = vec![Vec::new(), Vec::new()];
        let level = i.scene.sea.level;
        let flat = Flat(level);
        let (now, before): (&dyn WaterSurface, &dyn WaterSurface) =
            i.water.unwrap_or((&flat, &flat));
        let mut all = Vec::new();
        if i.water.is_some() {
            all.extend(ws::crest_bursts(
                now,
                Vec2::new(i.camera.x, i.camera.z),
                wind,
                s,
                i.frame as u32,
                i.dt,
            ));
        }
        let hull = ws::hull_points(i.scene, i.worlds, i.prev_worlds);
        all.extend(ws::hull_bursts(now, before, &hull, s, i.dt));
        let bows: Vec<HullPoint> = hull.iter().step_by(ws::POINTS_PER_HULL).copied().collect();
        all.extend(ws::bow_bursts(now, &bows, s, i.dt));
        for p in lowest_points(i.scene, i.worlds, i.prev_worlds) {
            all.extend(ws::entry_bursts(now, before, p, s, i.dt));
        }
        for im in i.impacts {
            all.extend(ws::impact_bursts(im.position, im.speed, s));
        }
        let shore = self
            .shore
            .get_or_insert_with(|| ws::shore_points(i.scene, level, SHORE_SPACING));
        if i.water.is_some() {
            all.extend(ws::surf_bursts(now, before, shore, s, i.dt));
        }
        for b in all {
            self.bursts[feed_of(b.kind)].push(b);
        }
        true
    }
}
