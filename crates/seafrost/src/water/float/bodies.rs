//! Dynamic floating objects in the renderer (issue 14 part 2): every object with
//! `floating = { mode = "dynamic", ... }` is a buoyant box ([`seafrost_ocean::FloatingBody`]:
//! exact submerged volume under the fitted plane, gravity, drag, semi-implicit Euler in f64)
//! on the same ocean the water pass draws.
//!
//! **Determinism.** The pose at scene time T is a function of T alone (and of the scene, the
//! water settings and the constants here), never of the frame cadence, of jumps in time or of
//! the machine's speed:
//! - the bodies step at a fixed [`STEP_S`] = 1/120 s, counted in whole steps from t = 0; the
//!   pose at T blends the states of steps ⌊T/h⌋ and ⌊T/h⌋ + 1 (so it is continuous in T);
//! - they feel the ocean at a fixed cadence: this module keeps its own twin of the renderer's
//!   ocean (the same [`seafrost_ocean::OceanParams`], so the same surface to the bit) and
//!   evaluates it every [`WATER_EVERY`] steps (1/30 s); a step between two such frames feels
//!   their linear blend ([`super::blend::Blend`]). The sum of sines is cheap and is sampled at
//!   each step's own time. The CPU FFT costs some 60 µs at 64² (docs/PERFORMANCE.md) but
//!   milliseconds at 512²: a quarter of the evaluations keeps a warm-up affordable there;
//! - **bounded warm-up.** Integrating from t = 0 to T costs O(T) — too slow for
//!   `seafrost render --time 3600` at a large grid, and for every backward jump of the viewer.
//!   Instead a body's history is cut into *runs*: run r (r ≥ 1) starts at step r·E
//!   ([`EPOCH_STEPS`], E = 30 s) from the object's *kinematic* pose (its animated place and
//!   heading, on the plane that best fits its footprint there, at its waterline at rest) and is what is shown during
//!   [(r + 1)·E, (r + 2)·E); run 0 starts at 0 and is shown during [0, 2E). A shown run has
//!   run for at least E: a damped floating body forgets where it started, and two runs driven
//!   by the same waves converge. Heave forgets fastest (~10 % of critical damping, its start
//!   remains as e^(−ζωt) ≈ 10⁻⁵ after 30 s); pitch and roll slowest, at the rotational drag's
//!   rate `f·c_r/2` (0.25 /s for the default drag a third under water: e^(−7.5) ≈ 6·10⁻⁴ of the
//!   initial difference after 30 s). While run r is shown, run r + 1 is advanced alongside it
//!   (the same water frames), and over the last [`FADE_STEPS`] (2 s) before the switch at
//!   (r + 2)·E the shown pose fades from run r to run r + 1, so the switch is continuous; the
//!   runs then differ by well under a millimetre at the body's corners
//!   (`tests/water/water_bodies.rs` measures it). Any T is reached from scratch in at most
//!   2E = 60 s of simulation (1 800 FFT evaluations at 1/30 s, with the 9-point plane fit per
//!   step and body).
//!
//!   This needs a body with one way to float: a uniform cube of 0.21–0.79 of the water's
//!   density floats tilted, one of several ways, and two runs need not settle the same way
//!   (give it a flat shape or a low centre of mass, as the island's floats have).
//! - free bodies ([`Follow::Free`], the viewer's dropped crate) have no kinematic pose to
//!   restart from: they run from their release (O(T − release)), and hold their pose before.
//!
//! Each run keeps its states for the last [`HISTORY_STEPS`] steps, so the frame's pose at
//! t − dt (object motion blur, hull spray) is the very state shown a frame ago, never a
//! re-simulation from elsewhere; a jump back past the history re-runs from the run's start,
//! which by the above gives the same states to the bit.
//!
//! **What moves.** [`Follow::Animation`] bodies (the default) take their horizontal position
//! and heading from the object's animation — the island's boat follows its path, a float its
//! mooring — and simulate heave, pitch and roll: after each step the centre of mass's x, z and
//! horizontal velocity are set from the animated pose, and the orientation's twist about the
//! world's vertical (its swing–twist decomposition, q = swing · twist) is replaced by the
//! animated heading's, the yaw rate with it. The water only pushes vertically (Archimedes) and
//! through drag, so this is what a boat's own propulsion and rudder would do. [`Follow::Free`]
//! bodies simulate all six degrees of freedom.
//!
//! The water is handed to the body as one `&dyn WaterSurface` per step time
//! ([`Twin::with_surface`]), so an interaction field (the wake, issue 14 part 1:
//! `seafrost_ocean::interaction::Disturbed` around the ocean) composes there.

use super::blend::Blend;
use super::wake::{EpochField, PushTrack, WakeConfig, Worlds, push_pressure};
use crate::scene::{Buoyant, Follow, Scene};
use crate::water::interaction::{InteractionSettings, Pushing};
use crate::water::{WaterSettings, WaveModel};
use glam::{DQuat, DVec3, Mat4, Quat, Vec3};
use seafrost_ocean::{BodyState, BuoyancyParams, FloatingBody, Ocean, OceanFrame, WaterSurface};
use std::collections::VecDeque;

mod sync;

/// The bodies' fixed step, seconds.
pub const STEP_S: f64 = 1.0 / 120.0;
/// Steps between two ocean evaluations (1/30 s).
pub const WATER_EVERY: i64 = 4;
/// Steps between two runs' starts (30 s): the bounded warm-up.
pub const EPOCH_STEPS: i64 = 3600;
/// Steps over which the shown pose fades from one run to the next before a switch (2 s).
pub const FADE_STEPS: i64 = 240;
/// States each run keeps behind its newest (2 s at 1/120 s).
pub const HISTORY_STEPS: i64 = 240;
/// Steps of a free body's pushes kept ([`super::wake::PushTrack`], 130 s): more than the
/// bodies' fields look back (two epochs) and the renderer's longest warm-up (120 s).
pub const PUSH_STEPS: i64 = 15_600;
/// Downward speed of a body's bottom, m/s, above which its entry into the water is a splash
/// ([`Bodies::impacts`]).
pub const SPLASH_SPEED: f64 = 1.5;

/// The whole step containing `t` and the fraction of it past that step.
pub fn step_of(t: f32) -> (i64, f64) {
    let x = t as f64 / STEP_S;
    let j = x.floor();
    (j as i64, x - j)
}

/// The run shown at step `j` of a body that restarts every [`EPOCH_STEPS`].
fn epoch_run(j: i64) -> i64 {
    (j.div_euclid(EPOCH_STEPS) - 1).max(0)
}

/// The ocean twin the bodies feel.
enum Twin {
    Fft {
        ocean: Box<Ocean>,
        /// (frame index n, the ocean at n · WATER_EVERY · STEP_S · time_scale).
        frames: Vec<(i64, OceanFrame)>,
    },
    Sines(seafrost_ocean::SinesOcean),
    /// No sea to float on: a flat one at 0 (sea level is added outside).
    Flat,
}

/// What the twin was built from (a change rebuilds it and restarts every body).
#[derive(Clone, PartialEq)]
struct TwinKey {
    model: WaveModel,
    ocean: seafrost_ocean::OceanParams,
    sines: u32,
    time_scale: f32,
    level: f32,
}

/// The shore the twin's waves are drawn with near the beach.
pub type ShoreKey = (std::sync::Arc<seafrost_ocean::shore::ShoreWaves>, f32);

/// The twin's surface at `t` (the water's time) with the shore, if any.
fn shored<R>(
    w: &dyn WaterSurface,
    shore: Option<&ShoreKey>,
    t: f64,
    f: impl FnOnce(&dyn WaterSurface) -> R,
) -> R {
    match shore {
        Some((waves, fft_depth)) => f(&crate::water::shore::surface::Shored {
            base: w,
            shore: waves,
            fft_depth: *fft_depth,
            t,
        }),
        None => f(w),
    }
}

struct FlatSea;

impl WaterSurface for FlatSea {
    fn sample(&self, x: f32, z: f32) -> seafrost_ocean::SurfaceSample {
        seafrost_ocean::SurfaceSample {
            position: [x, 0.0, z],
            normal: [0.0, 1.0, 0.0],
            jacobian: 1.0,
            grid_point: [x, z],
            velocity: None,
            residual: 0.0,
            iterations: 0,
        }
    }
}

/// The ocean raised by `level` (the twin is in the ocean's frame, the bodies in the world's).
struct Raised<'a> {
    w: &'a dyn WaterSurface,
    level: f32,
}

impl WaterSurface for Raised<'_> {
    fn sample(&self, x: f32, z: f32) -> seafrost_ocean::SurfaceSample {
        let mut s = self.w.sample(x, z);
        s.position[1] += self.level;
        s
    }
    fn height_at(&self, x: f32, z: f32) -> f32 {
        self.w.height_at(x, z) + self.level
    }
    fn velocity_at(&self, x: f32, z: f32) -> Option<[f32; 3]> {
        self.w.velocity_at(x, z)
    }
}

impl Twin {
    fn new(key: &TwinKey) -> Result<Twin, String> {
        Ok(match key.model {
            WaveModel::Fft => {
                let mut p = key.ocean.clone();
                p.threads = 1;
                Twin::Fft {
                    ocean: Box::new(Ocean::new(p).map_err(|e| e.to_string())?),
                    frames: Vec::new(),
                }
            }
            WaveModel::Sines => Twin::Sines(
                seafrost_ocean::SinesOcean::new(&key.ocean, key.sines as usize)
                    .map_err(|e| e.to_string())?,
            ),
        })
    }

    /// Compute (or keep) the ocean frames step `j` needs.
    fn prepare_step(&mut self, j: i64, time_scale: f64) {
        let Twin::Fft { ocean, frames } = self else {
            return;
        };
        let n0 = j.div_euclid(WATER_EVERY);
        let need: &[i64] = if j.rem_euclid(WATER_EVERY) == 0 {
            &[n0]
        } else {
            &[n0, n0 + 1]
        };
        for &n in need {
            if frames.iter().any(|(k, _)| *k == n) {
                continue;
            }
            // Reuse the buffers of a frame no longer needed (the oldest).
            let mut f = if frames.len() >= 3 {
                let (i, _) = frames
                    .iter()
                    .enumerate()
                    .filter(|(_, (k, _))| !need.contains(k))
                    .min_by_key(|(_, (k, _))| *k)
                    .expect("three frames, at most two needed");
                frames.swap_remove(i).1
            } else {
                OceanFrame::default()
            };
            let t = (n * WATER_EVERY) as f64 * STEP_S * time_scale;
            ocean.step_into(t, &mut f);
            frames.push((n, f));
        }
    }

    /// The water at step `j` (after [`Twin::prepare_step`]), world heights (`level` added),
    /// near the beach as drawn there (`shore`).
    fn with_surface<R>(
        &self,
        j: i64,
        time_scale: f64,
        level: f32,
        shore: Option<&ShoreKey>,
        f: impl FnOnce(&dyn WaterSurface) -> R,
    ) -> R {
        let t = j as f64 * STEP_S * time_scale;
        self.with_waves(j, time_scale, |w| {
            shored(w, shore, t, |w| f(&Raised { w, level }))
        })
    }

    /// The waves at step `j`, in the ocean's frame.
    fn with_waves<R>(&self, j: i64, time_scale: f64, f: impl FnOnce(&dyn WaterSurface) -> R) -> R {
        match self {
            Twin::Fft { frames, .. } => {
                let n0 = j.div_euclid(WATER_EVERY);
                let r = j.rem_euclid(WATER_EVERY);
                let get = |n: i64| -> &OceanFrame {
                    &frames
                        .iter()
                        .find(|(k, _)| *k == n)
                        .expect("prepare_step computed it")
                        .1
                };
                let a = get(n0);
                if r == 0 {
                    f(a)
                } else {
                    let blend = Blend {
                        a,
                        b: get(n0 + 1),
                        w: r as f32 / WATER_EVERY as f32,
                    };
                    f(&blend)
                }
            }
            Twin::Sines(o) => {
                let s = o.surface((j as f64 * STEP_S * time_scale) as f32);
                f(&s)
            }
            Twin::Flat => f(&FlatSea),
        }
    }
}

/// One run of one body (see the module's notes).
struct Run {
    /// Its index (0, 1, ...; always 0 for a free body).
    index: i64,
    body: FloatingBody,
    /// The step of `body.state`.
    step: i64,
    /// (step, state), oldest first, the newest being `body.state`.
    history: VecDeque<(i64, BodyState)>,
    /// A free body's pushes on the water ([`super::wake`]); empty for an animated one.
    pushes: PushTrack,
}

impl Run {
    fn state_at(&self, j: i64) -> Option<BodyState> {
        let first = self.history.front()?.0;
        if j < first {
            return None;
        }
        self.history.get((j - first) as usize).map(|(_, s)| *s)
    }
}

/// One dynamic object.
struct Track {
    object: usize,
    b: Buoyant,
    /// The object's scale (its animated matrix's at t = 0).
    scale: Vec3,
    runs: Vec<Run>,
}

impl Track {
    /// The step of a free body's release.
    fn release_step(&self) -> i64 {
        (self.b.release as f64 / STEP_S).round() as i64
    }

    /// The run shown at step `j`, or None where the object holds its animated pose (before
    /// t = 0, or before a free body's release).
    fn run_at(&self, j: i64) -> Option<i64> {
        match self.b.follow {
            Follow::Free => (j >= self.release_step()).then_some(0),
            Follow::Animation => (j >= 0).then(|| epoch_run(j)),
        }
    }

    fn run_start(&self, r: i64) -> i64 {
        match self.b.follow {
            Follow::Free => self.release_step(),
            Follow::Animation => r * EPOCH_STEPS,
        }
    }
}

/// A body's entry into the water this frame, fast enough to splash.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Impact {
    pub object: usize,
    /// Where its bottom met the water (world): under the middle of its lowest corners.
    pub position: Vec3,
    /// Its downward speed then, m/s.
    pub speed: f32,
}

/// The renderer's dynamic floating objects and their simulation state.
#[derive(Default)]
pub struct Bodies {
    twin: Option<(TwinKey, Twin)>,
    /// The wave field the runs feel, if any ([`super::wake`]), and its epochs' fields.
    wake: Option<WakeConfig>,
    /// The shore's swell and hand-over depth the twin's waves take near the beach, if any
    /// (`crate::water::shore::surface`).
    shore: Option<ShoreKey>,
    fields: Vec<(i64, EpochField)>,
    /// What the tracks were built from: (object, body, its animated matrix at 0).
    signature: Vec<(usize, Buoyant, Mat4)>,
    tracks: Vec<Track>,
    /// World matrices of this frame, per object (None: not dynamic, or holding its animated
    /// pose): at t and at t − dt.
    now: Vec<Option<Mat4>>,
    prev: Vec<Option<Mat4>>,
    /// Entries into the water between t − dt and t.
    impacts: Vec<Impact>,
    /// Steps taken this frame (all bodies and runs).
    pub steps_last_frame: u64,
    /// Wave-field steps taken this frame (all runs' fields).
    pub field_steps_last_frame: u64,
    /// The last error of a step (a body the water cannot take: it holds its animated pose).
    pub error: Option<String>,
}

/// The object's animated world matrix (no floating), as `Scene::object_transform`.
fn animated(scene: &Scene, i: usize, t: f64) -> Mat4 {
    scene.object_transform(i, t as f32)
}

/// The twist of `q` about the world's vertical: the heading part of q = swing · twist.
fn twist(q: DQuat) -> DQuat {
    let t = DQuat::from_xyzw(0.0, q.y, 0.0, q.w);
    let n = (t.y * t.y + t.w * t.w).sqrt();
    if n < 1e-12 {
        DQuat::IDENTITY
    } else {
        DQuat::from_xyzw(0.0, t.y / n, 0.0, t.w / n)
    }
}

/// Normalised linear blend of two rotations (the shorter way).
fn nlerp(a: DQuat, b: DQuat, w: f64) -> DQuat {
    let b = if a.dot(b) < 0.0 { -b } else { b };
    (a * (1.0 - w) + b * w).normalize()
}

fn dquat(q: [f64; 4]) -> DQuat {
    DQuat::from_xyzw(q[0], q[1], q[2], q[3])
}

/// The object's local point of the body's centre of mass (the box's centre plus the offset).
fn com_local(b: &Buoyant) -> Vec3 {
    Vec3::from(b.centre) + Vec3::from(b.centre_of_mass)
}

impl Bodies {
    pub fn new() -> Bodies {
        Bodies::default()
    }

    /// Dynamic objects being simulated.
    pub fn count(&self) -> usize {
        self.tracks.len()
    }

    /// Object `i`'s simulated world matrices (at t, at t − dt), if it is dynamic and has a
    /// state this frame.
    pub fn pose(&self, i: usize) -> (Option<Mat4>, Option<Mat4>) {
        (
            self.now.get(i).copied().flatten(),
            self.prev.get(i).copied().flatten(),
        )
    }

    /// Per-object world matrices at t (see [`Bodies::pose`]).
    pub fn now(&self) -> &[Option<Mat4>] {
        &self.now
    }

    /// Per-object world matrices at t − dt.
    pub fn prev(&self) -> &[Option<Mat4>] {
        &self.prev
    }

    /// Object `i`'s shown run against the next one (warming up beside it) at their newest
    /// common step: the distance between their centres of mass (m) and the angle between
    /// their orientations (degrees). None: no second run now. What a run switch would move
    /// the body by at that step.
    pub fn switch_gap(&self, i: usize) -> Option<(f64, f64)> {
        let tr = self.tracks.iter().find(|t| t.object == i)?;
        let [a, b] = [
            tr.runs.iter().min_by_key(|r| r.index)?,
            tr.runs.iter().max_by_key(|r| r.index)?,
        ];
        if a.index == b.index {
            return None;
        }
        let j = a.step.min(b.step);
        let (sa, sb) = (a.state_at(j)?, b.state_at(j)?);
        let d = DVec3::from_array(sa.position).distance(DVec3::from_array(sb.position));
        let angle = dquat(sa.rotation)
            .angle_between(dquat(sb.rotation))
            .to_degrees();
        Some((d, angle))
    }

    /// The wave field object `i`'s shown run feels at its newest step ([`super::wake`];
    /// None: no field, flat, or not dynamic).
    pub fn field_of(&self, i: usize) -> Option<&crate::water::interaction::Snapshot> {
        let tr = self.tracks.iter().find(|t| t.object == i)?;
        let run = tr.runs.iter().min_by_key(|r| r.index)?;
        let e = epoch_run(run.step);
        self.fields.iter().find(|(fe, _)| *fe == e)?.1.snapshot()
    }

    /// Bodies that struck the water this frame.
    pub fn impacts(&self) -> &[Impact] {
        &self.impacts
    }

    /// Simulate every dynamic object of `scene` to scene times `t − dt` and `t` on the water
    /// of `water` (None: the scene has no water; the objects hold their animated poses) with
    /// its surface at `sea_level`, with no wave field.
    pub fn prepare(
        &mut self,
        scene: &Scene,
        water: Option<&WaterSettings>,
        sea_level: f32,
        t: f32,
        dt: f32,
    ) {
        self.prepare_with_wake(scene, water, None, sea_level, t, dt);
    }

    /// [`Bodies::prepare`], the bodies also feeling the wave field of `wake` (the
    /// interaction's settings, and the scene objects' kinematic matrices at a time): every
    /// run runs a field of its own ([`super::wake`]). None, or settings with the field
    /// disabled: the ocean alone.
    pub fn prepare_with_wake(
        &mut self,
        scene: &Scene,
        water: Option<&WaterSettings>,
        wake: Option<(&InteractionSettings, Worlds)>,
        sea_level: f32,
        t: f32,
        dt: f32,
    ) {
        self.steps_last_frame = 0;
        self.field_steps_last_frame = 0;
        self.impacts.clear();
        self.sync_scene(scene);
        let n = scene.objects.len();
        self.now = vec![None; n];
        self.prev = vec![None; n];
        let Some(ws) = water else {
            return;
        };
        // (a time the steps cannot count to holds every body at its animated pose)
        if self.tracks.is_empty() || !(t.is_finite() && t.abs() < 1e9) {
            return;
        }
        let key = TwinKey {
            model: ws.model,
            ocean: ws.ocean.clone(),
            sines: ws.sine_count,
            time_scale: ws.time_scale,
            level: sea_level,
        };
        self.sync_water(key);
        let wake = wake.filter(|(s, _)| s.enabled);
        self.sync_wake(wake.map(|(s, _)| s));
        let worlds = wake.map(|(_, w)| w);
        let tp = if dt.is_finite() && dt > 0.0 {
            t - dt
        } else {
            t
        };
        let (jp, _) = step_of(tp);
        let (jn, _) = step_of(t);
        // The runs each track needs and the steps they must reach.
        for ti in 0..self.tracks.len() {
            let mut needs: Vec<(i64, i64, i64)> = Vec::new(); // (run, lo, hi)
            let mut add = |r: i64, lo: i64, hi: i64| match needs.iter_mut().find(|n| n.0 == r) {
                Some(n) => {
                    n.1 = n.1.min(lo);
                    n.2 = n.2.max(hi);
                }
                None => needs.push((r, lo, hi)),
            };
            let tr = &self.tracks[ti];
            for j in [jp, jn] {
                if let Some(r) = tr.run_at(j) {
                    add(r, j, j + 1);
                }
            }
            // The next run, warming up beside the shown one (it needs only to keep up).
            if let Some(r) = tr.run_at(jn)
                && tr.b.follow == Follow::Animation
                && tr.run_start(r + 1) <= jn + 1
            {
                add(r + 1, jn + 1, jn + 1);
            }
            self.tracks[ti]
                .runs
                .retain(|run| needs.iter().any(|n| n.0 == run.index));
            for &(r, lo, _) in &needs {
                let ok = self.tracks[ti]
                    .runs
                    .iter()
                    .any(|run| run.index == r && (run.step <= lo || run.state_at(lo).is_some()));
                if !ok {
                    self.tracks[ti].runs.retain(|run| run.index != r);
                    match self.start_run(scene, ti, r) {
                        Ok(run) => self.tracks[ti].runs.push(run),
                        Err(e) => self.error = Some(e),
                    }
                }
            }
        }
        self.advance(scene, worlds, jn + 1);
        // Poses, and the history kept.
        for tr in &mut self.tracks {
            let i = tr.object;
            self.now[i] = Self::pose_of(scene, tr, t);
            self.prev[i] = Self::pose_of(scene, tr, tp);
            for run in &mut tr.runs {
                while run.history.len() as i64 > HISTORY_STEPS + (jn - jp).max(0) + 2 {
                    run.history.pop_front();
                }
                run.pushes.forget_before(jn.min(jp) - PUSH_STEPS);
            }
        }
        self.find_impacts(tp, t);
    }

    /// A run's first state: the object's kinematic pose at the run's start (its animated
    /// place and heading, its box at the equilibrium draft on the water there) for an
    /// animated body, the animated pose itself for a free one.
    fn start_run(&mut self, scene: &Scene, ti: usize, r: i64) -> Result<Run, String> {
        let tr = &self.tracks[ti];
        let start = tr.run_start(r);
        let b = tr.b;
        let m = animated(scene, tr.object, start as f64 * STEP_S);
        let (scale, rot, _) = m.to_scale_rotation_translation();
        let he = (Vec3::from(b.half_extents) * scale).to_array();
        let com = (Vec3::from(b.centre_of_mass) * scale).to_array();
        let box_centre = m.transform_point3(Vec3::from(b.centre));
        let (position, rotation) = match b.follow {
            Follow::Free => (box_centre.as_dvec3(), rot.as_dquat()),
            Follow::Animation => {
                // On the plane that best fits its footprint, at its waterline at rest: the
                // kinematic pose, less to forget than an upright one.
                let (key, twin) = self.twin.as_mut().expect("sync_water ran");
                twin.prepare_step(start, key.time_scale as f64);
                let f = crate::scene::Floating {
                    half_extents: [b.half_extents[0], b.half_extents[2]],
                    draft: b.waterline(),
                    tilt: 1.0,
                    dynamic: None,
                };
                let flat = Mat4::from_scale_rotation_translation(
                    scale,
                    twist(rot.as_dquat()).as_quat(),
                    m.w_axis.truncate(),
                );
                let shore = self.shore.as_ref();
                let posed =
                    twin.with_surface(start, key.time_scale as f64, key.level, shore, |w| {
                        super::float_pose(w, flat, &f, 0.0)
                    });
                let (_, q, _) = posed.to_scale_rotation_translation();
                (
                    posed.transform_point3(Vec3::from(b.centre)).as_dvec3(),
                    q.as_dquat(),
                )
            }
        };
        let mut body =
            FloatingBody::new(he, b.mass, position.to_array(), rotation.to_array(), STEP_S)
                .map_err(|e| format!("floating body {}: {e}", scene.objects[tr.object].name))?;
        body.set_centre_of_mass(com)
            .map_err(|e| format!("floating body {}: {e}", scene.objects[tr.object].name))?;
        body.drag = b.drag;
        body.time = start as f64 * STEP_S;
        let mut history = VecDeque::new();
        history.push_back((start, body.state));
        Ok(Run {
            index: r,
            body,
            step: start,
            history,
            pushes: PushTrack::default(),
        })
    }

    /// Step every run, all on the same water frames (each with its own wave field, stepped
    /// first to the body step's time, when `worlds` is given), until each has reached `hi`.
    fn advance(&mut self, scene: &Scene, worlds: Option<Worlds>, hi: i64) {
        let Some((key, twin)) = self.twin.as_mut() else {
            return;
        };
        let Some(j0) = self
            .tracks
            .iter()
            .flat_map(|t| t.runs.iter().map(|r| r.step))
            .min()
        else {
            return;
        };
        let k = key.time_scale as f64;
        let level = key.level;
        let params = BuoyancyParams::default();
        let mut steps = 0u64;
        let mut field_steps = 0u64;
        let mut error = None;
        let dynamic: Vec<usize> = self.tracks.iter().map(|t| t.object).collect();
        let cfg = self.wake.as_ref();
        let shore = self.shore.as_ref();
        let fields = &mut self.fields;
        // Epochs' fields no run needs any more.
        fields.retain(|(e, _)| *e + 1 >= epoch_run(j0));
        for j in j0..hi {
            if !self
                .tracks
                .iter()
                .any(|t| t.runs.iter().any(|r| r.step == j))
            {
                continue;
            }
            twin.prepare_step(j, k);
            // The field of step j's epoch, at step j's time (restarted if it is past it).
            let field = match (cfg, worlds) {
                (Some(c), Some(worlds)) => {
                    let e = epoch_run(j);
                    let kj = c.step_of(j as f64 * STEP_S);
                    let start = c.step_of((e * EPOCH_STEPS) as f64 * STEP_S);
                    let i = match fields.iter().position(|(fe, _)| *fe == e) {
                        Some(i) if fields[i].1.step_index() <= kj => i,
                        Some(i) => {
                            fields[i].1 = EpochField::new(c, start);
                            i
                        }
                        None => {
                            fields.push((e, EpochField::new(c, start)));
                            fields.len() - 1
                        }
                    };
                    let tracks = &self.tracks;
                    let pushing = |tau: f32| Self::pushing_of(tracks, worlds(tau), tau);
                    field_steps += fields[i].1.advance_to(c, scene, &pushing, &dynamic, kj);
                    fields[i].1.snapshot()
                }
                _ => None,
            };
            twin.with_surface(j, k, level, shore, |w| {
                for tr in &mut self.tracks {
                    for run in tr.runs.iter_mut().filter(|r| r.step == j) {
                        let before = run.body.state;
                        let stepped = match field {
                            Some(f) => run
                                .body
                                .step(&seafrost_ocean::Disturbed { base: w, field: f }, &params),
                            None => run.body.step(w, &params),
                        };
                        let info = match stepped {
                            Ok(info) => info,
                            Err(e) => {
                                error = Some(format!(
                                    "floating body {}: {e}",
                                    scene.objects[tr.object].name
                                ));
                                continue;
                            }
                        };
                        if tr.b.follow == Follow::Free {
                            let world = Self::world_of(tr.scale, &tr.b, &before);
                            let p = push_pressure(
                                info.submerged,
                                run.body.half_extents,
                                params.gravity,
                            );
                            run.pushes.record(j, world, p);
                        }
                        run.step += 1;
                        if tr.b.follow == Follow::Animation {
                            prescribe(scene, tr.object, &tr.b, &mut run.body, run.step);
                        }
                        run.history.push_back((run.step, run.body.state));
                        steps += 1;
                    }
                }
            });
        }
        if error.is_some() {
            self.error = error;
        }
        self.steps_last_frame += steps;
        self.field_steps_last_frame += field_steps;
    }

    /// The object's world matrix at `t` from the run shown then; its animated pose where it
    /// holds it (before t = 0, before a free body's release). None: no state (a body the
    /// water could not take).
    fn pose_of(scene: &Scene, tr: &Track, t: f32) -> Option<Mat4> {
        let (j, frac) = step_of(t);
        let Some(r) = tr.run_at(j) else {
            return Some(animated(scene, tr.object, t as f64));
        };
        let m = animated(scene, tr.object, t as f64);
        let (scale, _, _) = m.to_scale_rotation_translation();
        let (p, q) = Self::run_pose(tr, r, j, frac)?;
        // Before a switch, fade to the next run (run r is shown until step (r + 2)·E).
        let into_fade = (j - ((r + 2) * EPOCH_STEPS - FADE_STEPS)) as f64 + frac;
        let (p, q) = match tr.b.follow {
            Follow::Animation if into_fade > 0.0 => match Self::run_pose(tr, r + 1, j, frac) {
                Some((pn, qn)) => {
                    let w = (into_fade / FADE_STEPS as f64).min(1.0);
                    (p + (pn - p) * w, nlerp(q, qn, w))
                }
                None => (p, q),
            },
            _ => (p, q),
        };
        let c = com_local(&tr.b);
        Some(
            Mat4::from_scale_rotation_translation(scale, q.as_quat(), p.as_vec3())
                * Mat4::from_translation(-c),
        )
    }

    /// The world matrix of a body in `state`.
    fn world_of(scale: Vec3, b: &Buoyant, state: &BodyState) -> Mat4 {
        let p = DVec3::from_array(state.position).as_vec3();
        let q = dquat(state.rotation).as_quat();
        Mat4::from_scale_rotation_translation(scale, q, p) * Mat4::from_translation(-com_local(b))
    }

    /// Where the scene's objects push the water at scene time `tau` ([`super::wake`]): at
    /// `kinematic` (their kinematic matrices then), free bodies at their simulated poses and
    /// pressures (none before their release, or where no state is kept). The bodies must
    /// have been prepared to `tau` or past it.
    pub fn pushing(&self, kinematic: Vec<Mat4>, tau: f32) -> Pushing {
        Self::pushing_of(&self.tracks, kinematic, tau)
    }

    fn pushing_of(tracks: &[Track], kinematic: Vec<Mat4>, tau: f32) -> Pushing {
        let mut p = Pushing::kinematic(kinematic);
        for tr in tracks.iter().filter(|t| t.b.follow == Follow::Free) {
            if tr.object >= p.worlds.len() {
                continue;
            }
            if p.pressure.is_empty() {
                p.pressure = vec![None; p.worlds.len()];
            }
            let run = tr.runs.iter().find(|r| r.index == 0);
            match run.and_then(|r| r.pushes.at(f64::from(tau), STEP_S)) {
                Some((m, q)) => (p.worlds[tr.object], p.pressure[tr.object]) = (m, Some(q)),
                None => p.pressure[tr.object] = Some(0.0),
            }
        }
        p
    }

    /// Run `r`'s centre of mass and orientation at step `j` plus `frac` of a step.
    fn run_pose(tr: &Track, r: i64, j: i64, frac: f64) -> Option<(DVec3, DQuat)> {
        let run = tr.runs.iter().find(|run| run.index == r)?;
        let (a, b) = (run.state_at(j)?, run.state_at(j + 1)?);
        let pa = DVec3::from_array(a.position);
        let pb = DVec3::from_array(b.position);
        Some((
            pa + (pb - pa) * frac,
            nlerp(dquat(a.rotation), dquat(b.rotation), frac),
        ))
    }

    /// Bodies whose lowest corner went from above the water at t − dt to below it at t,
    /// faster than [`SPLASH_SPEED`].
    fn find_impacts(&mut self, tp: f32, t: f32) {
        let dt = (t - tp) as f64;
        if dt <= 0.0 {
            return;
        }
        let Some((key, twin)) = self.twin.as_mut() else {
            return;
        };
        let (k, level) = (key.time_scale as f64, key.level);
        for tr in &self.tracks {
            let i = tr.object;
            let (Some(now), Some(before)) = (self.now[i], self.prev[i]) else {
                continue;
            };
            // The lowest corner's height, at the middle of the corners as low (within 2 cm):
            // a crate falling flat strikes with its whole bottom.
            let lowest = |m: Mat4| -> Vec3 {
                let he = Vec3::from(tr.b.half_extents);
                let c = Vec3::from(tr.b.centre);
                let corners: Vec<Vec3> = (0..8)
                    .map(|s| {
                        let sign = |bit: i32, v: f32| if s & bit == 0 { -v } else { v };
                        m.transform_point3(
                            c + Vec3::new(sign(1, he.x), sign(2, he.y), sign(4, he.z)),
                        )
                    })
                    .collect();
                let y = corners.iter().map(|p| p.y).fold(f32::MAX, f32::min);
                let low: Vec<&Vec3> = corners.iter().filter(|p| p.y < y + 0.02).collect();
                let mid = low.iter().fold(Vec3::ZERO, |a, p| a + **p) / low.len() as f32;
                Vec3::new(mid.x, y, mid.z)
            };
            let (a, b) = (lowest(before), lowest(now));
            let speed = (a.y - b.y) as f64 / dt;
            if speed <= SPLASH_SPEED {
                continue;
            }
            let (jp, _) = step_of(tp);
            let (jn, _) = step_of(t);
            twin.prepare_step(jp, k);
            let shore = self.shore.as_ref();
            let above = twin.with_surface(jp, k, level, shore, |w| a.y > w.height_at(a.x, a.z));
            twin.prepare_step(jn, k);
            let h = twin.with_surface(jn, k, level, shore, |w| w.height_at(b.x, b.z));
            if above && b.y <= h {
                self.impacts.push(Impact {
                    object: i,
                    position: Vec3::new(b.x, h, b.z),
                    speed: speed as f32,
                });
            }
        }
    }
}

/// Set an animated body's horizontal position, velocity and heading from its animation at
/// step `j` (see the module's notes).
fn prescribe(scene: &Scene, object: usize, b: &Buoyant, body: &mut FloatingBody, j: i64) {
    let t = j as f64 * STEP_S;
    let c = com_local(b);
    let m0 = animated(scene, object, t);
    let m1 = animated(scene, object, t + STEP_S);
    let p0 = m0.transform_point3(c).as_dvec3();
    let p1 = m1.transform_point3(c).as_dvec3();
    let s = &mut body.state;
    s.position[0] = p0.x;
    s.position[2] = p0.z;
    s.velocity[0] = (p1.x - p0.x) / STEP_S;
    s.velocity[2] = (p1.z - p0.z) / STEP_S;
    let rot = |m: Mat4| -> DQuat {
        let (_, r, _): (Vec3, Quat, Vec3) = m.to_scale_rotation_translation();
        twist(r.as_dquat())
    };
    let (h0, h1) = (rot(m0), rot(m1));
    let q = dquat(s.rotation);
    let swing = q * twist(q).conjugate();
    let nq = (swing * h0).normalize();
    s.rotation = nq.to_array();
    let d = h1 * h0.conjugate();
    let sign = if d.w < 0.0 { -1.0 } else { 1.0 };
    s.angular_velocity[1] = 2.0 * sign * d.y / STEP_S;
}

/// The counter of dynamic floating objects simulated this frame (`seafrost bench`).
pub const COUNTER: &str = "floating_bodies";
