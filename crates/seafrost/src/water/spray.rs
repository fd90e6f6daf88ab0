//! Where the water throws spray and splashes (issue 13, part 3), decided on the CPU from the
//! shared ocean, the same surface the physics and the floating objects use. Each frame this
//! gives a list of [`Burst`]s (a place, a mean velocity, a spread and a particle count) that
//! the particle system spawns.
//!
//! The seed lists "water splashes" among its things for the future and "water particles
//! similar to soft-particles". What raises them here:
//! - **Breaking crests** ([`crest_bursts`]): where the surface is compressed, the Jacobian of
//!   the horizontal displacement J below `crest_jacobian` (the same test the wave foam uses,
//!   Tessendorf 2001 §4.5), and the wind is strong enough to tear spray off it. Sampled on a
//!   jittered grid around the camera; the count grows with how far J is below the threshold and
//!   with the wind above its minimum, and the spray leaves with the wind.
//! - **Hulls meeting the waves** ([`hull_bursts`]): at sample points on a floating object's
//!   waterline (its bow first), the vertical speed of the point *relative to the water surface*
//!   under it, `d/dt (y_point − h(x_point, z_point, t))`, by a finite difference over the
//!   frame of the point's pose and the CPU ocean's height at t and t − dt. A point that drives
//!   down into the water faster than `impact_speed` throws a splash whose count grows with
//!   the excess speed and whose spray rises at a fraction of it.
//! - **Bows cutting the water** ([`bow_bursts`]): a floating object's bow point moving
//!   horizontally through the water (its velocity less the surface's) faster than
//!   `bow_speed` throws spray to both sides, rising with the excess. A boat floating on the
//!   waves' best-fit plane follows them, so its relative vertical speed seldom passes
//!   `impact_speed` (none in 3 s of the island's boat); its own way through the water is
//!   what throws a moving boat's bow spray.
//! - **Objects entering the water** ([`entry_bursts`]): an object whose lowest point was above
//!   the surface a frame ago and is below it now, moving down, splashes a ring.
//! - **Surf** ([`surf_bursts`]): fixed points along the shore (the beach's waterline, rocks in
//!   the shallows) throw spray when the water at them rises fast (a wave arriving).
//!
//! Everything here is deterministic: the jitter is a hash of the grid cell and the frame
//! index, never a random stream.

use glam::{Vec2, Vec3};
use seafrost_ocean::WaterSurface;

/// What raised a burst (its emitter's look: crest spray is fine mist, splashes are drops).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BurstKind {
    Crest,
    Hull,
    Entry,
    Surf,
}

/// Particles to spawn this frame at one place.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Burst {
    pub kind: BurstKind,
    pub position: Vec3,
    /// Mean initial velocity, m/s.
    pub velocity: Vec3,
    /// Spread of the initial velocity around the mean, m/s.
    pub spread: f32,
    pub count: u32,
}

crate::settings_struct! {
    /// The spray's settings (`[render.spray]`): the spray and splashes the renderer feeds to
    /// its internal spray emitters (`crate::particles::spray`) when the scene has water.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct SpraySettings in "spray" {
        /// Spray and splashes at all (with water in the scene).
        pub enabled: bool = true => "enabled";
        /// Crest spray on.
        pub crests: bool = true => "crest spray";
        /// Compression below which a crest breaks (J), as the wave foam's `foam_jacobian`.
        pub crest_jacobian: f32 = 0.35 => "crest Jacobian", range(-1.0, 1.0);
        /// Wind below which no spray leaves the crests, m/s.
        pub crest_wind: f32 = 6.0 => "crest wind (m/s)", range(0.1, 60.0);
        /// Crest spray particles per sample at full strength (per 1/30 s).
        pub crest_count: f32 = 12.0 => "crest count", range(0.0, 1000.0);
        /// Spacing of the crest samples, m.
        pub crest_spacing: f32 = 4.0 => "crest spacing (m)", range(0.5, 100.0);
        /// Radius around the camera where crests are sampled, m.
        pub crest_radius: f32 = 80.0 => "crest radius (m)", range(1.0, 1000.0);
        /// Splashes at hulls and on entry on.
        pub splashes: bool = true => "splashes";
        /// Relative vertical speed below which a hull point throws nothing, m/s.
        pub impact_speed: f32 = 0.6 => "impact speed (m/s)", range(0.0, 50.0);
        /// Splash particles per m/s above `impact_speed` (per 1/30 s).
        pub splash_count: f32 = 60.0 => "splash count", range(0.0, 10000.0);
        /// Horizontal speed of a hull's bow through the water above which it throws a bow
        /// wave's spray, m/s.
        pub bow_speed: f32 = 1.5 => "bow speed (m/s)", range(0.0, 50.0);
        /// Bow spray particles per m/s above `bow_speed` (per 1/30 s).
        pub bow_count: f32 = 20.0 => "bow count", range(0.0, 10000.0);
        /// Surf spray on.
        pub surf: bool = true => "surf";
        /// Rise speed of the water at a shore point above which it throws surf, m/s.
        pub surf_speed: f32 = 0.4 => "surf speed (m/s)", range(0.0, 50.0);
        /// Surf particles per shore point per m/s above `surf_speed` (per 1/30 s). The
        /// island's 288 points at `splash_count / 2` asked for 23 000 a second, past the mist
        /// emitter's 8 192 slots; 4 keeps its live spray within them.
        pub surf_count: f32 = 4.0 => "surf count", range(0.0, 10000.0);
    }
}

impl crate::schema::Panel for SpraySettings {
    const TITLE: &'static str = "Spray";
    const ROWS: &'static [crate::schema::Row] = {
        use crate::schema::Row;
        &[
            Row::Keys(&["enabled", "crests", "splashes", "surf"]),
            Row::Keys(&[
                "crest_jacobian",
                "crest_wind",
                "crest_count",
                "crest_spacing",
                "crest_radius",
            ]),
            Row::Keys(&["impact_speed", "splash_count", "bow_speed", "bow_count"]),
            Row::Keys(&["surf_speed", "surf_count"]),
        ]
    };
}

/// A hash in [0, 1) of three integers (PCG-style mixing).
fn hash(a: i32, b: i32, c: u32) -> f32 {
    let mut h = (a as u32).wrapping_mul(0x9E37_79B1)
        ^ (b as u32).wrapping_mul(0x85EB_CA77)
        ^ c.wrapping_mul(0xC2B2_AE3D);
    h ^= h >> 16;
    h = h.wrapping_mul(0x7FEB_352D);
    h ^= h >> 15;
    h = h.wrapping_mul(0x846C_A68B);
    h ^= h >> 16;
    (h >> 8) as f32 / (1u32 << 24) as f32
}

/// Crest spray on a jittered grid of `s.crest_spacing` within `s.crest_radius` of `around`
/// (xz), for wind `wind` (m/s, xz). `frame`: the frame index (the jitter's seed); `dt`: the
/// frame's length, so that the count per second does not depend on the frame rate.
pub fn crest_bursts(
    water: &dyn WaterSurface,
    around: Vec2,
    wind: Vec2,
    s: &SpraySettings,
    frame: u32,
    dt: f32,
) -> Vec<Burst> {
    let speed = wind.length();
    if !s.crests || speed <= s.crest_wind || s.crest_spacing <= 0.0 {
        return vec![];
    }
    let dir = wind / speed;
    let strength = ((speed - s.crest_wind) / s.crest_wind).min(2.0);
    let n = (s.crest_radius / s.crest_spacing).ceil() as i32;
    // Snap the grid to world cells, so samples do not swim with the camera.
    let c0 = (around / s.crest_spacing).floor().as_ivec2();
    let mut out = vec![];
    for j in -n..=n {
        for i in -n..=n {
            let (ci, cj) = (c0.x + i, c0.y + j);
            let p = Vec2::new(
                (ci as f32 + hash(ci, cj, frame)) * s.crest_spacing,
                (cj as f32 + hash(cj, ci, frame ^ 0x5bd1)) * s.crest_spacing,
            );
            if p.distance(around) > s.crest_radius {
                continue;
            }
            let smp = water.sample(p.x, p.y);
            let excess = s.crest_jacobian - smp.jacobian;
            if !(excess > 0.0) {
                continue;
            }
            // Expected count this frame; its fraction decides by the hash.
            let expect =
                s.crest_count * strength * (excess / s.crest_jacobian).min(1.0) * dt * 30.0;
            let count =
                expect.floor() as u32 + (hash(ci, cj, frame ^ 0x2545) < expect.fract()) as u32;
            if count == 0 {
                continue;
            }
            let v = smp.velocity.map(Vec3::from).unwrap_or(Vec3::ZERO);
            out.push(Burst {
                kind: BurstKind::Crest,
                position: Vec3::from(smp.position),
                velocity: v + Vec3::new(dir.x, 0.0, dir.y) * speed * 0.3 + Vec3::Y * 1.0,
                spread: 0.8,
                count,
            });
        }
    }
    out
}

/// A point of a hull's waterline now and one frame ago (world).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HullPoint {
    pub now: Vec3,
    pub before: Vec3,
}

/// The relative vertical speed of a hull point against the water under it (m/s, negative:
/// driving down into the water), from the water now and one frame ago.
pub fn relative_vertical_speed(
    now: &dyn WaterSurface,
    before: &dyn WaterSurface,
    p: HullPoint,
    dt: f32,
) -> f32 {
    let gap_now = p.now.y - now.height_at(p.now.x, p.now.z);
    let gap_before = p.before.y - before.height_at(p.before.x, p.before.z);
    (gap_now - gap_before) / dt.max(1e-4)
}

/// Splashes at hull points driving into the water faster than `s.impact_speed`.
pub fn hull_bursts(
    now: &dyn WaterSurface,
    before: &dyn WaterSurface,
    points: &[HullPoint],
    s: &SpraySettings,
    dt: f32,
) -> Vec<Burst> {
    if !s.splashes {
        return vec![];
    }
    let mut out = vec![];
    for p in points {
        // A point still in the air (a dynamic body falling) has not met the water.
        if p.now.y - now.height_at(p.now.x, p.now.z) > HULL_AIR_GAP {
            continue;
        }
        let w = relative_vertical_speed(now, before, *p, dt);
        let excess = -w - s.impact_speed;
        if excess <= 0.0 {
            continue;
        }
        let count = (s.splash_count * excess * dt * 30.0).round() as u32;
        if count == 0 {
            continue;
        }
        // The water thrown up and out along the hull's own horizontal motion.
        let v = (p.now - p.before) / dt.max(1e-4);
        let out_dir = Vec3::new(v.x, 0.0, v.z) * 0.3;
        out.push(Burst {
            kind: BurstKind::Hull,
            position: Vec3::new(p.now.x, now.height_at(p.now.x, p.now.z), p.now.z),
            velocity: out_dir + Vec3::Y * (0.8 * excess + 0.5),
            spread: 0.5 + 0.3 * excess,
            count,
        });
    }
    out
}

/// How far above the water a hull point may be and still splash, m.
pub const HULL_AIR_GAP: f32 = 0.25;

/// A splash ring where a dynamic floating body's lowest corner struck the water at `speed`
/// (m/s, downward; `crate::water::float::bodies::Impact`): as [`entry_bursts`], its count
/// and height growing with the speed above `s.impact_speed`.
pub fn impact_bursts(position: Vec3, speed: f32, s: &SpraySettings) -> Vec<Burst> {
    let excess = speed - s.impact_speed;
    if !s.splashes || excess.is_nan() || excess <= 0.0 {
        return vec![];
    }
    vec![Burst {
        kind: BurstKind::Entry,
        position,
        velocity: Vec3::Y * (0.6 * excess + 0.5),
        spread: 0.6 * excess + 0.4,
        count: (s.splash_count * excess).round().max(1.0) as u32,
    }]
}

/// Points [`hull_points`] gives per floating object (the bow first).
pub const POINTS_PER_HULL: usize = 6;

/// Bow spray: for each bow point (now, a frame ago) moving horizontally through the water
/// faster than `s.bow_speed`, two bursts thrown forward, out to each side and up.
pub fn bow_bursts(
    now: &dyn WaterSurface,
    bows: &[HullPoint],
    s: &SpraySettings,
    dt: f32,
) -> Vec<Burst> {
    if !s.splashes {
        return vec![];
    }
    let mut out = vec![];
    for p in bows {
        let smp = now.sample(p.now.x, p.now.z);
        let water = smp.velocity.map(Vec3::from).unwrap_or(Vec3::ZERO);
        let v = (p.now - p.before) / dt.max(1e-4) - water;
        let v = Vec3::new(v.x, 0.0, v.z);
        let speed = v.length();
        let excess = speed - s.bow_speed;
        if excess.is_nan() || excess <= 0.0 {
            continue;
        }
        let count = (s.bow_count * excess * dt * 30.0).round() as u32;
        if count == 0 {
            continue;
        }
        let fwd = v / speed;
        let side = Vec3::new(-fwd.z, 0.0, fwd.x);
        let h = Vec3::new(p.now.x, smp.position[1], p.now.z);
        for sign in [-1.0f32, 1.0] {
            out.push(Burst {
                kind: BurstKind::Hull,
                position: h + side * sign * 0.3,
                velocity: fwd * (0.5 * speed)
                    + side * sign * (0.35 * speed)
                    + Vec3::Y * (0.8 + 0.4 * excess),
                spread: 0.3 + 0.15 * excess,
                count: count.div_ceil(2),
            });
        }
    }
    out
}

/// A splash ring where an object's lowest point (`now`, and `before` one frame ago) went
/// from above the water to below it, moving down.
pub fn entry_bursts(
    now: &dyn WaterSurface,
    before: &dyn WaterSurface,
    lowest: HullPoint,
    s: &SpraySettings,
    dt: f32,
) -> Vec<Burst> {
    if !s.splashes {
        return vec![];
    }
    let above_before = lowest.before.y > before.height_at(lowest.before.x, lowest.before.z);
    let h = now.height_at(lowest.now.x, lowest.now.z);
    let below_now = lowest.now.y <= h;
    let down = (lowest.before.y - lowest.now.y) / dt.max(1e-4);
    if !(above_before && below_now) || down <= s.impact_speed {
        return vec![];
    }
    let excess = down - s.impact_speed;
    vec![Burst {
        kind: BurstKind::Entry,
        position: Vec3::new(lowest.now.x, h, lowest.now.z),
        velocity: Vec3::Y * (0.6 * excess + 0.5),
        spread: 0.6 * excess + 0.4,
        count: (s.splash_count * excess).round().max(1.0) as u32,
    }]
}

/// Surf spray at fixed shore points where the water rises faster than `s.surf_speed`.
pub fn surf_bursts(
    now: &dyn WaterSurface,
    before: &dyn WaterSurface,
    shore: &[Vec3],
    s: &SpraySettings,
    dt: f32,
) -> Vec<Burst> {
    if !s.surf {
        return vec![];
    }
    let mut out = vec![];
    for p in shore {
        let rise = (now.height_at(p.x, p.z) - before.height_at(p.x, p.z)) / dt.max(1e-4);
        let excess = rise - s.surf_speed;
        if excess <= 0.0 {
            continue;
        }
        let count = (s.surf_count * excess * dt * 30.0).round() as u32;
        if count == 0 {
            continue;
        }
        out.push(Burst {
            kind: BurstKind::Surf,
            position: Vec3::new(p.x, now.height_at(p.x, p.z).max(p.y), p.z),
            velocity: Vec3::Y * (1.5 + excess),
            spread: 0.9,
            count,
        });
    }
    out
}

/// The waterline of every floating object, now and one frame ago: the ends of its footprint's
/// long axis (the bow first) and the four corners, at the waterline height of its pose
/// ([`crate::scene::Floating::draft`] above its origin, in its own frame). `worlds` and
/// `prev`: the objects' world matrices at t and t − dt.
pub fn hull_points(
    scene: &crate::scene::Scene,
    worlds: &[glam::Mat4],
    prev: &[glam::Mat4],
) -> Vec<HullPoint> {
    let mut out = vec![];
    for (i, o) in scene.objects.iter().enumerate() {
        let Some(f) = &o.floating else {
            continue;
        };
        let (Some(now), Some(before)) = (worlds.get(i), prev.get(i)) else {
            continue;
        };
        let [hx, hz] = f.half_extents;
        for (x, z) in [
            (hx, 0.0),
            (-hx, 0.0),
            (hx * 0.6, hz),
            (hx * 0.6, -hz),
            (-hx * 0.6, hz),
            (-hx * 0.6, -hz),
        ] {
            let local = Vec3::new(x, f.draft, z);
            out.push(HullPoint {
                now: now.transform_point3(local),
                before: before.transform_point3(local),
            });
        }
    }
    out
}

/// Points every `spacing` metres (at most one per cell of that size) where static geometry
/// crosses the sea plane `level`: the beach's waterline, rocks and posts standing in the
/// water. Found once per scene from the triangles' edges that cross the plane.
pub fn shore_points(scene: &crate::scene::Scene, level: f32, spacing: f32) -> Vec<Vec3> {
    use std::collections::BTreeMap;
    let mut cells: BTreeMap<(i32, i32), Vec3> = BTreeMap::new();
    for (i, o) in scene.objects.iter().enumerate() {
        let moving = !matches!(o.animation, crate::scene::Animation::None)
            || o.floating.is_some()
            || o.skin.is_some()
            || o.first_person
            || o.in_reflection == crate::scene::InReflection::Only;
        if moving {
            continue;
        }
        let m = scene.object_transform(i, 0.0);
        let mesh = &scene.meshes[o.mesh];
        let world: Vec<Vec3> = mesh
            .positions
            .iter()
            .map(|p| m.transform_point3(Vec3::from(*p)))
            .collect();
        for tri in mesh.indices.chunks_exact(3) {
            for k in 0..3 {
                let (a, b) = (world[tri[k] as usize], world[tri[(k + 1) % 3] as usize]);
                let (da, db) = (a.y - level, b.y - level);
                if da * db >= 0.0 {
                    continue;
                }
                let p = a + (b - a) * (da / (da - db));
                let cell = (
                    (p.x / spacing).floor() as i32,
                    (p.z / spacing).floor() as i32,
                );
                cells.entry(cell).or_insert(Vec3::new(p.x, level, p.z));
            }
        }
    }
    cells.into_values().collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use seafrost_ocean::SurfaceSample;

    /// A flat sea at `h` with a constant Jacobian.
    struct Flat {
        h: f32,
        j: f32,
    }

    impl WaterSurface for Flat {
        fn sample(&self, x: f32, z: f32) -> SurfaceSample {
            SurfaceSample {
                position: [x, self.h, z],
                normal: [0.0, 1.0, 0.0],
                jacobian: self.j,
                grid_point: [x, z],
                velocity: Some([0.0; 3]),
                residual: 0.0,
                iterations: 0,
            }
        }
    }

    fn drop(speed: f32, dt: f32) -> HullPoint {
        HullPoint {
            now: Vec3::new(0.0, -0.01, 0.0),
            before: Vec3::new(0.0, -0.01 + speed * dt, 0.0),
        }
    }

    #[test]
    fn splash_counts_rise_with_impact_speed() {
        let s = SpraySettings::default();
        let sea = Flat { h: 0.0, j: 1.0 };
        let dt = 1.0 / 30.0;
        let counts: Vec<u32> = [0.3f32, 1.0, 2.0, 4.0, 8.0]
            .iter()
            .map(|&v| {
                hull_bursts(&sea, &sea, &[drop(v, dt)], &s, dt)
                    .iter()
                    .map(|b| b.count)
                    .sum()
            })
            .collect();
        assert_eq!(counts[0], 0, "below the impact speed: nothing");
        for w in counts.windows(2) {
            assert!(w[1] > w[0], "{counts:?}");
        }
    }

    #[test]
    fn bow_spray_rises_with_the_bow_speed_through_the_water() {
        let s = SpraySettings::default();
        let sea = Flat { h: 0.0, j: 1.0 };
        let dt = 1.0 / 30.0;
        let at = |v: f32| HullPoint {
            now: Vec3::new(v * dt, 0.0, 0.0),
            before: Vec3::ZERO,
        };
        let total = |v: f32| -> u32 {
            bow_bursts(&sea, &[at(v)], &s, dt)
                .iter()
                .map(|b| b.count)
                .sum()
        };
        assert_eq!(total(0.0), 0);
        assert_eq!(total(s.bow_speed * 0.9), 0);
        let counts: Vec<u32> = [2.5, 4.0, 8.0].map(total).to_vec();
        assert!(
            counts[0] > 0 && counts[0] < counts[1] && counts[1] < counts[2],
            "{counts:?}"
        );
        // thrown to both sides of the way, forward and up
        let b = bow_bursts(&sea, &[at(4.0)], &s, dt);
        assert_eq!(b.len(), 2);
        assert!(b[0].velocity.z * b[1].velocity.z < 0.0 && b[0].velocity.x > 0.0);
        assert!(b.iter().all(|b| b.velocity.y > 0.0));
    }

    #[test]
    fn rising_water_against_a_still_hull_splashes_too() {
        // The relative speed counts: a hull held still while the water rises 2 m/s past it.
        let s = SpraySettings::default();
        let dt = 1.0 / 30.0;
        let before = Flat {
            h: -2.0 * dt,
            j: 1.0,
        };
        let now = Flat { h: 0.0, j: 1.0 };
        let p = HullPoint {
            now: Vec3::new(0.0, 0.0, 0.0),
            before: Vec3::new(0.0, 0.0, 0.0),
        };
        let w = relative_vertical_speed(&now, &before, p, dt);
        assert!((w + 2.0).abs() < 1e-3, "{w}");
        assert!(!hull_bursts(&now, &before, &[p], &s, dt).is_empty());
    }

    #[test]
    fn entry_needs_crossing_the_surface_downward() {
        let s = SpraySettings::default();
        let sea = Flat { h: 0.0, j: 1.0 };
        let dt = 1.0 / 30.0;
        let falling = HullPoint {
            now: Vec3::new(0.0, -0.05, 0.0),
            before: Vec3::new(0.0, 0.1, 0.0),
        };
        let counts: Vec<u32> = [falling, {
            // Faster: from higher up in the same frame.
            HullPoint {
                before: Vec3::new(0.0, 0.4, 0.0),
                ..falling
            }
        }]
        .iter()
        .map(|p| {
            entry_bursts(&sea, &sea, *p, &s, dt)
                .iter()
                .map(|b| b.count)
                .sum()
        })
        .collect();
        assert!(counts[0] > 0 && counts[1] > counts[0], "{counts:?}");
        // Already under: no new splash.
        let under = HullPoint {
            now: Vec3::new(0.0, -0.5, 0.0),
            before: Vec3::new(0.0, -0.3, 0.0),
        };
        assert!(entry_bursts(&sea, &sea, under, &s, dt).is_empty());
    }

    #[test]
    fn crest_spray_needs_compression_and_wind_and_is_deterministic() {
        let s = SpraySettings::default();
        let dt = 1.0 / 30.0;
        let calm = Flat { h: 0.0, j: 1.0 };
        let breaking = Flat { h: 0.0, j: 0.0 };
        let c = Vec2::new(3.0, -7.0);
        let strong = Vec2::new(12.0, 0.0);
        assert!(
            crest_bursts(&calm, c, strong, &s, 0, dt).is_empty(),
            "no compression"
        );
        assert!(
            crest_bursts(&breaking, c, Vec2::new(4.0, 0.0), &s, 0, dt).is_empty(),
            "too little wind"
        );
        let a = crest_bursts(&breaking, c, strong, &s, 7, dt);
        assert!(!a.is_empty());
        assert_eq!(
            a,
            crest_bursts(&breaking, c, strong, &s, 7, dt),
            "same frame, same bursts"
        );
        assert!(
            a.iter().all(|b| b.velocity.x > 0.0),
            "spray leaves with the wind"
        );
        // Per second, not per frame: 60 fps gives about the same spray per second as 30.
        let per_second = |fps: u32| -> f32 {
            let dt = 1.0 / fps as f32;
            (0..fps)
                .map(|f| {
                    crest_bursts(&breaking, c, strong, &s, f, dt)
                        .iter()
                        .map(|b| b.count)
                        .sum::<u32>() as f32
                })
                .sum()
        };
        let (a30, a60) = (per_second(30), per_second(60));
        assert!((a60 / a30 - 1.0).abs() < 0.1, "30 fps {a30}, 60 fps {a60}");
    }

    #[test]
    fn surf_rises_with_the_water() {
        let s = SpraySettings::default();
        let dt = 1.0 / 30.0;
        let shore = [Vec3::new(1.0, 0.0, 2.0)];
        let still = Flat { h: 0.0, j: 1.0 };
        assert!(surf_bursts(&still, &still, &shore, &s, dt).is_empty());
        let before = Flat {
            h: -1.5 * dt,
            j: 1.0,
        };
        assert!(!surf_bursts(&still, &before, &shore, &s, dt).is_empty());
    }
}

#[cfg(test)]
mod scene_tests {
    use super::*;
    use crate::scene::{MeshData, Object, Scene, Transform};

    #[test]
    fn shore_points_follow_the_waterline_of_static_geometry() {
        let mut s = Scene::default();
        // A 20 m plane tilted so that it crosses y = 0 along x = 0.
        let mut plane = MeshData::plane("beach", 20.0, 20);
        for p in &mut plane.positions {
            p[1] = 0.1 * p[0] + 0.05;
        }
        let mesh = s.add_mesh(plane);
        let mat = s.add_material(Default::default());
        s.add_object(Object {
            name: "beach".into(),
            mesh,
            material: mat,
            transform: Transform::default(),
            ..Default::default()
        });
        let pts = shore_points(&s, 0.0, 2.0);
        assert!(pts.len() >= 9 && pts.len() <= 11, "{} points", pts.len());
        for p in &pts {
            assert!((p.x + 0.5).abs() < 0.05, "{p}");
            assert_eq!(p.y, 0.0);
        }
    }
}
