//! The wave field the dynamic bodies feel (issue 14: "a body floating behind the boat feels
//! the wake"; "the boat pitches and rolls on the waves and in its own wake").
//!
//! The renderer's field (`crate::water::interaction`) follows the camera and restarts on a
//! jump of the clock, so it is not a function of the scene time alone, and the bodies' poses
//! must be ([`super::bodies`]: the same pose at T on every run, at any frame rate). So the
//! bodies run fields of their own, by the same scheme and settings (`[render.interaction]`),
//! pushed by the same kinematic patches ([`crate::water::interaction::pushers`]), but:
//! - **one field per epoch**, shared by every body and run: a body step j feels the field of
//!   its epoch e = max(0, ⌊j / E⌋ − 1) (E = 30 s, the bodies' [`super::bodies::EPOCH_STEPS`]),
//!   which starts as still water at e·E. The field a step feels is therefore at least 30 s
//!   old (more than the renderer's 12 s warm-up: its start has rung down), except in the first
//!   30 s of the scene; and the shown run and the one warming up beside it feel the *same*
//!   field, so they still meet at the switch (`tests/water/water_bodies_wake.rs`: 1.6 nm at
//!   the island's first switch). The pushers do not depend on the bodies' simulated states
//!   (they are the objects' kinematic poses), so one field serves them all;
//! - **its grid follows the bodies**, not the camera: it is centred, in whole cells, on the
//!   middle of the box around every dynamic body's kinematic place at each step's time (the
//!   island's boat and its three glass floats fit in the default 102 m grid with room for the
//!   boat's wake). A body outside it feels no field;
//! - it steps at the field's fixed times k·Δt, as the renderer's does; a body step at time
//!   j·h feels the field after its step ⌊j·h / Δt⌋, with each pusher's own hollow filled
//!   ([`crate::water::interaction::fill_hollows`]: a body floats on the water around the hollow
//!   it presses, not in it).
//!
//! **Free bodies** (the dropped crate) have no kinematic pose that says where they are: they
//! push at their simulated poses ([`PushTrack`]), with the pressure of their buoyancy's
//! reaction ([`push_pressure`]: g · V_submerged over the footprint, 0 in the air, g · draft
//! afloat at rest, more while a plunge carries them under): a crate held in the air pushes
//! nothing, and its entry launches a ring. (The settings' `strength`, 12 m/s², is the
//! animated bodies' artistic push, six times a 300 kg crate's at rest: with it, and with its
//! weight following the submerged fraction, the crate and its own field fed each other and
//! it bobbed ±0.3 m for ever.) The field's step at time τ takes the body's state of step
//! ⌊τ / h⌋ − 1, whose depth its step has already measured, so stepping stays causal (the
//! field, then the bodies, one step at a time) and one field still serves every run (a free
//! body has one run).
//!
//! So the field a body feels at T is a function of T and of the scene alone. Where both grids
//! cover the water and both fields started together it is the drawn field within 3 % of its
//! RMS near the boat (the grids' borders lie elsewhere); the renderer's 12 s warm-up draws a
//! younger field on the first frame of `render --time T` (the same test measures both).
//!
//! **Cost.** One field step is 0.28 ms in release at 128² ([`Field::step`]); a cold jump to a
//! time steps up to 90 s of fields (1 800 steps: 1.0 s for the island, against 0.2 s without
//! the field; docs/PERFORMANCE.md), a played frame at most two (one per epoch alive).

use crate::scene::Scene;
use crate::water::interaction::kernel::{self, Tap};
use crate::water::interaction::twin::{Field, StepParams};
use crate::water::interaction::{
    InteractionSettings, Snapshot, Worlds as Pushes, fill_hollows, pushers,
};
use glam::Mat4;
use std::collections::VecDeque;

/// Kinematic world matrices of the scene's objects at a time (floating ones not yet placed
/// on the water), as the renderer's field is pushed with.
pub type Worlds<'a> = &'a dyn Fn(f32) -> Vec<Mat4>;

/// Where the water feels a free body: its world matrix and pressure at each of its steps
/// (see the module's notes).
#[derive(Default)]
pub struct PushTrack {
    /// (body step, world matrix, pressure), consecutive steps, oldest first.
    entries: VecDeque<(i64, Mat4, f32)>,
}

/// The pressure a body pushes the water with, m/s² (pressure over the water's density): the
/// buoyancy's reaction spread over its footprint, g · V_submerged / A, for a box of half
/// extents `he` with the fraction `submerged` of its volume under water (g · draft when it
/// floats upright: 2.0 m/s² for the 300 kg crate at rest, 5.9 fully under), `gravity` m/s².
pub fn push_pressure(submerged: f32, he: [f32; 3], gravity: f32) -> f32 {
    gravity * submerged.clamp(0.0, 1.0) * 2.0 * he[1]
}

impl PushTrack {
    /// The state of body step `j` (its world matrix, and the pressure its step measured); a
    /// gap or a step back starts the track again from it.
    pub fn record(&mut self, j: i64, world: Mat4, pressure: f32) {
        if self.entries.back().is_some_and(|e| e.0 + 1 != j) {
            self.entries.clear();
        }
        self.entries.push_back((j, world, pressure));
    }

    /// The push (world matrix, pressure) at scene time `tau` (body steps of `step_s`): the
    /// state of step ⌊τ / h⌋ − 1. None: not recorded (before the release, or forgotten).
    pub fn at(&self, tau: f64, step_s: f64) -> Option<(Mat4, f32)> {
        let j = (tau / step_s).floor() as i64 - 1;
        let first = self.entries.front()?.0;
        let e = self.entries.get(usize::try_from(j - first).ok()?)?;
        Some((e.1, e.2))
    }

    /// Forget the steps before `j`.
    pub fn forget_before(&mut self, j: i64) {
        while self.entries.front().is_some_and(|e| e.0 < j) {
            self.entries.pop_front();
        }
    }
}

/// What the bodies' fields are run with: the renderer's settings and their kernel.
pub struct WakeConfig {
    pub settings: InteractionSettings,
    pub taps: Vec<Tap>,
}

impl WakeConfig {
    pub fn new(settings: &InteractionSettings) -> WakeConfig {
        WakeConfig {
            settings: *settings,
            taps: kernel::taps(settings.taps),
        }
    }

    /// The field step whose state a body step at time `t` feels.
    pub fn step_of(&self, t: f64) -> i64 {
        (t / f64::from(self.settings.step)).floor() as i64
    }
}

/// One epoch's field.
pub struct EpochField {
    field: Field,
    /// World cell index of cell (0, 0).
    origin: [i64; 2],
    /// The field step it is at.
    k: i64,
    /// The field at `k` for the physics (None: flat).
    snap: Option<Snapshot>,
}

impl EpochField {
    /// Still water at field step `k`.
    pub fn new(cfg: &WakeConfig, k: i64) -> EpochField {
        EpochField {
            field: Field::new(cfg.settings.grid_cells()),
            origin: [0, 0],
            k,
            snap: None,
        }
    }

    /// The field for the physics now (None: flat).
    pub fn snapshot(&self) -> Option<&Snapshot> {
        self.snap.as_ref()
    }

    /// The field step it is at.
    pub fn step_index(&self) -> i64 {
        self.k
    }

    /// The grid origin (world cells) centred on the box around `bodies`' places in `worlds`.
    fn target_origin(s: &InteractionSettings, worlds: &[Mat4], bodies: &[usize]) -> [i64; 2] {
        let (mut lo, mut hi) = (glam::Vec2::splat(f32::MAX), glam::Vec2::splat(f32::MIN));
        for &b in bodies {
            if let Some(m) = worlds.get(b) {
                let p = glam::Vec2::new(m.w_axis.x, m.w_axis.z);
                (lo, hi) = (lo.min(p), hi.max(p));
            }
        }
        if lo.x > hi.x {
            return [0, 0];
        }
        let c = 0.5 * (lo + hi);
        let n = s.grid_cells() as f32;
        let o = |v: f32| (v / s.cell_size - 0.5 * n).round() as i64;
        [o(c.x), o(c.y)]
    }

    /// Step the field to field step `k` (nothing if it is there or past it): at each step's
    /// time the scene's floating objects push where `worlds` puts them (their kinematic poses,
    /// free bodies' simulated ones), the grid centred on the dynamic objects `bodies`.
    /// Returns the steps taken.
    pub fn advance_to(
        &mut self,
        cfg: &WakeConfig,
        scene: &Scene,
        worlds: Pushes,
        bodies: &[usize],
        k: i64,
    ) -> u64 {
        let s = &cfg.settings;
        let n = s.grid_cells();
        let dt = f64::from(s.step);
        let mut steps = 0;
        while self.k < k {
            let kk = self.k + 1;
            let w = worlds((kk as f64 * dt) as f32);
            let origin = Self::target_origin(s, &w.worlds, bodies);
            let at = [
                origin[0] as f32 * s.cell_size,
                origin[1] as f32 * s.cell_size,
            ];
            let list = pushers::pushers(scene, &w, s, at, n as f32);
            let flat = self.snap.is_none();
            if !(flat && list.is_empty()) {
                let shift = [
                    (origin[0] - self.origin[0]) as i32,
                    (origin[1] - self.origin[1]) as i32,
                ];
                let p = StepParams::new(s, cfg.taps.len(), shift, &list);
                self.field.step(&cfg.taps, &p);
                steps += 1;
                self.snap = if self.field.max_abs() < 1e-6 && list.is_empty() {
                    self.field.clear();
                    None
                } else {
                    let mut h = self.field.heights();
                    fill_hollows(&mut h, n, &list);
                    Some(Snapshot {
                        h,
                        n,
                        dx: s.cell_size,
                        origin: at,
                    })
                };
            }
            self.origin = origin;
            self.k = kk;
        }
        steps
    }
}
