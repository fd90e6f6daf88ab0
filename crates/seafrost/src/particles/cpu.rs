//! The CPU twin of the particle system: the same spawning, fixed-step integrator, water
//! collision and soft fade as `simulate.wgsl` and `draw.wgsl`, in plain Rust. The tests run
//! both and compare (`tests/particles/`); nothing here runs in a frame.
//!
//! * **Spawning** is a pure function of (emitter seed, spawn index k): the k-th particle of an
//!   emitter is born in the first step n with [`Emitter::spawned_before`]`(n + 1) > k`, in
//!   slot `k mod capacity`, with its start point and velocity from [`rnd`]`(seed, k, c)` — an
//!   integer hash, never a random stream, so any slot can be born on any thread in any order
//!   and the result is the same.
//! * **The clock** ([`Clock`]) counts whole steps of [`STEP`] s from scene time 0: a frame at
//!   time t brings the state to step `floor(t · SIMULATION_HZ)`, whatever the frame rate. A
//!   particle depends only on its own birth and the steps since, so a jump in time (the first
//!   frame of `seafrost render --time 40`, the viewer's scrubbing) restarts from a cleared
//!   state one longest lifetime before the target, which gives the very state the frames in
//!   between would have reached.
//! * **The step** ([`step_particle`]): semi-implicit Euler of gravity and linear drag towards
//!   the wind, `v += (g + drag·(wind − v))·h; x += v·h`; the age in whole steps; then the
//!   water: below the surface a particle dies (raising foam), bounces (`y` onto the surface,
//!   `v.y ← −restitution · v.y`) or is ignored.

use crate::scene::emitter::{Blend, Emitter, EmitterShape, OnWater, SIMULATION_HZ};

/// The simulation's fixed step (s).
pub const STEP: f32 = 1.0 / SIMULATION_HZ as f32;
/// `age` of a slot without a live particle.
pub const DEAD: u32 = u32::MAX;

/// One particle slot, as the GPU stores it (`Particle` in simulate.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Particle {
    pub pos: [f32; 3],
    /// Steps lived, or [`DEAD`].
    pub age: u32,
    pub vel: [f32; 3],
    /// Its spawn index k (low 32 bits): the per-particle random numbers of the draw.
    pub id: u32,
}

impl Particle {
    pub const EMPTY: Particle = Particle {
        pos: [0.0; 3],
        age: DEAD,
        vel: [0.0; 3],
        id: 0,
    };
    pub fn alive(&self) -> bool {
        self.age != DEAD
    }
}

/// PCG hash (Jarzynski and Olano, "Hash Functions for GPU Rendering", JCGT 2020).
pub fn pcg(v: u32) -> u32 {
    let s = v.wrapping_mul(747796405).wrapping_add(2891336453);
    let w = ((s >> ((s >> 28) + 4)) ^ s).wrapping_mul(277803737);
    (w >> 22) ^ w
}

/// Random number `c` of particle `k` of the emitter with `seed`, in [0, 1) (24 bits: exact
/// in f32 on both sides).
pub fn rnd(seed: u32, k: u32, c: u32) -> f32 {
    let h = pcg(pcg(seed ^ pcg(k)).wrapping_add(c));
    (h >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// A direction, uniform on the sphere, from two uniforms.
pub fn sphere_dir(u: f32, v: f32) -> [f32; 3] {
    let z = 2.0 * u - 1.0;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = std::f32::consts::TAU * v;
    [r * phi.cos(), z, r * phi.sin()]
}

/// Particle `k` of `e` at its birth.
pub fn spawn(e: &Emitter, k: u32) -> Particle {
    let r = |c| rnd(e.seed, k, c);
    let x = e.extent;
    let offset = match e.shape {
        EmitterShape::Point => [0.0; 3],
        EmitterShape::Sphere => {
            let d = sphere_dir(r(1), r(2));
            let rad = x[0] * r(0).cbrt();
            d.map(|c| c * rad)
        }
        EmitterShape::Box => [
            (2.0 * r(0) - 1.0) * x[0],
            (2.0 * r(1) - 1.0) * x[1],
            (2.0 * r(2) - 1.0) * x[2],
        ],
        EmitterShape::Disc => {
            let rad = x[0] * r(0).sqrt();
            let phi = std::f32::consts::TAU * r(1);
            [rad * phi.cos(), 0.0, rad * phi.sin()]
        }
    };
    let d = sphere_dir(r(4), r(5));
    let sp = e.velocity_spread * r(3).cbrt();
    Particle {
        pos: [0, 1, 2].map(|i| e.position[i] + offset[i]),
        age: 0,
        vel: [0, 1, 2].map(|i| e.velocity[i] + d[i] * sp),
        id: k,
    }
}

/// What one step did to a particle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Event {
    None,
    /// It died of age.
    Expired,
    /// It died in the water at (x, z).
    Drowned([f32; 2]),
}

/// One step of `h` s for a live particle; `surface(x, z)` is the water's height (world y)
/// there, or None without water.
pub fn step_particle(
    e: &Emitter,
    p: &mut Particle,
    h: f32,
    surface: &dyn Fn(f32, f32) -> Option<f32>,
) -> Event {
    if !p.alive() {
        return Event::None;
    }
    for i in 0..3 {
        let a = e.gravity[i] + e.drag * (e.wind[i] - p.vel[i]);
        p.vel[i] += a * h;
    }
    for i in 0..3 {
        p.pos[i] += p.vel[i] * h;
    }
    p.age += 1;
    if e.on_water != OnWater::Ignore
        && let Some(y) = surface(p.pos[0], p.pos[2])
        && p.pos[1] < y
    {
        if e.on_water == OnWater::Die {
            p.age = DEAD;
            return Event::Drowned([p.pos[0], p.pos[2]]);
        }
        p.pos[1] = y;
        if p.vel[1] < 0.0 {
            p.vel[1] = -p.vel[1] * e.restitution;
        }
    }
    if p.age >= e.lifetime_steps() {
        p.age = DEAD;
        return Event::Expired;
    }
    Event::None
}

/// The spawn index born into slot `slot` (of `capacity`) during step `n`, if any.
pub fn born_in_step(e: &Emitter, capacity: u32, slot: u32, n: u64) -> Option<u64> {
    let (s0, s1) = (e.spawned_before(n), e.spawned_before(n + 1));
    let c = capacity as u64;
    let slot = slot as u64;
    if s1 <= slot {
        return None;
    }
    let k = slot + c * ((s1 - 1 - slot) / c);
    (k >= s0).then_some(k)
}

/// Steps a frame brings the simulation to at scene time `time`: `floor(time · HZ)`, with a
/// thousandth of a step of slack so that `i / fps` summed in f32 lands on the step it means.
pub fn target_step(time: f32) -> u64 {
    ((time.max(0.0) as f64) * SIMULATION_HZ as f64 + 1e-3).floor() as u64
}

/// Which steps a frame runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Advance {
    /// The first step's index.
    pub start: u64,
    pub steps: u32,
    /// Clear every slot first (the first frame, or time went back or jumped).
    pub reset: bool,
}

/// The fixed-step clock: the steps done, and what a frame at a given time must run.
#[derive(Clone, Copy, Debug, Default)]
pub struct Clock {
    done: Option<u64>,
}

impl Clock {
    /// Steps to run for a frame at `time`, when no particle lives more than `warm` steps.
    pub fn advance(&mut self, time: f32, warm: u32) -> Advance {
        let target = target_step(time);
        let a = match self.done {
            Some(d) if d <= target && target - d <= warm as u64 => Advance {
                start: d,
                steps: (target - d) as u32,
                reset: false,
            },
            _ => {
                let start = target.saturating_sub(warm as u64);
                Advance {
                    start,
                    steps: (target - start) as u32,
                    reset: true,
                }
            }
        };
        self.done = Some(target);
        a
    }

    /// Forget the state (the next frame restarts).
    pub fn reset(&mut self) {
        self.done = None;
    }
}

/// Steps that cover the longest life of `emitters` (a restart from a cleared state that far
/// back reaches the exact state).
pub fn warm_steps(emitters: &[Emitter]) -> u32 {
    emitters
        .iter()
        .map(|e| e.lifetime_steps() + 1)
        .max()
        .unwrap_or(1)
}

/// The whole system on the CPU: every emitter's slots, one after the other.
#[derive(Clone, Debug)]
pub struct CpuSystem {
    pub emitters: Vec<Emitter>,
    /// Each emitter's first slot in `particles`, and its capacity.
    pub ranges: Vec<(u32, u32)>,
    pub particles: Vec<Particle>,
    pub clock: Clock,
    /// Where particles drowned so far (x, z, the emitter's foam).
    pub drowned: Vec<[f32; 3]>,
}

impl CpuSystem {
    pub fn new(emitters: &[Emitter]) -> CpuSystem {
        let mut ranges = Vec::new();
        let mut base = 0;
        for e in emitters {
            ranges.push((base, e.capacity()));
            base += e.capacity();
        }
        CpuSystem {
            emitters: emitters.to_vec(),
            ranges,
            particles: vec![Particle::EMPTY; base as usize],
            clock: Clock::default(),
            drowned: Vec::new(),
        }
    }

    /// Bring the state to the frame at `time` (see [`Clock`]).
    pub fn frame(&mut self, time: f32, surface: &dyn Fn(f32, f32) -> Option<f32>) -> Advance {
        let a = self.clock.advance(time, warm_steps(&self.emitters));
        if a.reset {
            self.particles.fill(Particle::EMPTY);
        }
        self.run(a.start, a.steps, surface);
        a
    }

    /// Run `steps` steps from step `start`.
    pub fn run(&mut self, start: u64, steps: u32, surface: &dyn Fn(f32, f32) -> Option<f32>) {
        for (e, &(base, cap)) in self.emitters.iter().zip(&self.ranges) {
            for slot in 0..cap {
                let p = &mut self.particles[(base + slot) as usize];
                for j in 0..steps as u64 {
                    let n = start + j;
                    if let Some(k) = born_in_step(e, cap, slot, n) {
                        *p = spawn(e, k as u32);
                    }
                    if let Event::Drowned([x, z]) = step_particle(e, p, STEP, surface) {
                        self.drowned.push([x, z, e.foam]);
                    }
                }
            }
        }
    }

    /// Live particles.
    pub fn live(&self) -> usize {
        self.particles.iter().filter(|p| p.alive()).count()
    }
}

/// Lorach's contrast curve (NVIDIA "Soft Particles", 2007): `0.5·(2x)^p` below ½, mirrored
/// above, so the fade starts and ends gently.
pub fn contrast(x: f32, p: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    if x < 0.5 {
        0.5 * (2.0 * x).powf(p)
    } else {
        1.0 - 0.5 * (2.0 * (1.0 - x)).powf(p)
    }
}

/// The exponent of the soft fade's contrast curve (`SOFT_POWER` in draw.wgsl).
pub const SOFT_POWER: f32 = 2.0;

/// The soft-particle fade: how much of a sprite fragment at view distance `particle` (m)
/// shows in front of the opaque scene or water at `scene` (m), fading over `distance` m.
/// 0 behind the scene; a hard cut for `distance` 0.
pub fn soft_fade(scene: f32, particle: f32, distance: f32) -> f32 {
    let d = scene - particle;
    if distance <= 0.0 {
        return if d > 0.0 { 1.0 } else { 0.0 };
    }
    contrast(d / distance, SOFT_POWER)
}

/// The view distance of reversed-z, infinite-far device depth `d` (`linear_depth` in
/// frame.wgsl).
pub fn linear_depth(d: f32, near: f32) -> f32 {
    near / d.max(1e-7)
}

/// The procedural sprite's coverage at `q` (sprite coordinates in [−1, 1]², the particle's
/// random `r`): the soft blob `(1 − |q|²)²`, or the smoke's lumpy puff.
pub fn sprite_alpha(sprite: crate::scene::emitter::Sprite, q: [f32; 2], r: f32) -> f32 {
    let r2 = q[0] * q[0] + q[1] * q[1];
    let blob = (1.0 - r2).max(0.0);
    match sprite {
        crate::scene::emitter::Sprite::Soft => blob * blob,
        crate::scene::emitter::Sprite::Smoke => {
            let n = smoke_noise(q, r);
            (blob * (0.55 + 0.9 * n)).clamp(0.0, 1.0) * blob.sqrt()
        }
    }
}

/// Two octaves of value noise of the sprite coordinates, offset per particle (`smoke_noise`
/// in draw.wgsl).
pub fn smoke_noise(q: [f32; 2], r: f32) -> f32 {
    let mut sum = 0.0;
    let mut amp = 0.5;
    let mut f = 2.5;
    for o in 0..2u32 {
        let x = q[0] * f + r * 17.0 + o as f32 * 5.3;
        let y = q[1] * f + r * 31.0;
        sum += amp * value_noise(x, y);
        amp *= 0.5;
        f *= 2.0;
    }
    sum / 0.75
}

fn value_noise(x: f32, y: f32) -> f32 {
    let (xi, yi) = (x.floor(), y.floor());
    let (fx, fy) = (x - xi, y - yi);
    let h = |i: f32, j: f32| {
        let v = pcg(
            (i as i32 as u32).wrapping_mul(73856093) ^ (j as i32 as u32).wrapping_mul(19349663)
        );
        (v >> 8) as f32 / 16_777_216.0
    };
    let sx = fx * fx * (3.0 - 2.0 * fx);
    let sy = fy * fy * (3.0 - 2.0 * fy);
    let a = h(xi, yi) + (h(xi + 1.0, yi) - h(xi, yi)) * sx;
    let b = h(xi, yi + 1.0) + (h(xi + 1.0, yi + 1.0) - h(xi, yi + 1.0)) * sx;
    a + (b - a) * sy
}

/// Whether emitter `e` is drawn in the alpha-blended (sorted) list.
pub fn sorted(e: &Emitter) -> bool {
    e.blend == Blend::Alpha
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fountain() -> Emitter {
        Emitter {
            position: [0.0, 2.0, 0.0],
            shape: EmitterShape::Disc,
            extent: [0.5, 0.0, 0.0],
            rate: 333.0,
            lifetime: 1.7,
            velocity: [1.0, 6.0, 0.0],
            velocity_spread: 1.5,
            drag: 0.8,
            wind: [2.0, 0.0, -1.0],
            on_water: OnWater::Bounce,
            restitution: 0.5,
            seed: 42,
            ..Default::default()
        }
    }

    fn flat(_: f32, _: f32) -> Option<f32> {
        Some(0.0)
    }

    /// The same seed gives the same particles; another seed others.
    #[test]
    fn spawning_is_deterministic_for_a_seed() {
        let e = fountain();
        for k in [0u32, 1, 77, 123_456] {
            assert_eq!(spawn(&e, k), spawn(&e, k));
        }
        let other = Emitter {
            seed: 43,
            ..e.clone()
        };
        assert_ne!(spawn(&e, 5).vel, spawn(&other, 5).vel);
        assert_ne!(spawn(&e, 5).vel, spawn(&e, 6).vel);
        // two systems run the same frames to the same state
        let mut a = CpuSystem::new(std::slice::from_ref(&e));
        let mut b = CpuSystem::new(&[e]);
        for i in 0..30 {
            a.frame(i as f32 / 30.0, &flat);
            b.frame(i as f32 / 30.0, &flat);
        }
        assert_eq!(a.particles, b.particles);
        assert!(a.live() > 100, "{}", a.live());
    }

    /// Starting points lie in the shape; the spread stays within its ball.
    #[test]
    fn spawn_points_lie_in_their_shape() {
        for shape in [
            EmitterShape::Point,
            EmitterShape::Sphere,
            EmitterShape::Box,
            EmitterShape::Disc,
        ] {
            let e = Emitter {
                shape,
                extent: [2.0, 1.0, 0.5],
                position: [10.0, 5.0, -3.0],
                ..fountain()
            };
            for k in 0..2000 {
                let p = spawn(&e, k);
                let d = [0, 1, 2].map(|i| p.pos[i] - e.position[i]);
                let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                match shape {
                    EmitterShape::Point => assert_eq!(r, 0.0),
                    EmitterShape::Sphere => assert!(r <= 2.0 + 1e-5),
                    EmitterShape::Box => {
                        assert!(d[0].abs() <= 2.0 && d[1].abs() <= 1.0 && d[2].abs() <= 0.5)
                    }
                    EmitterShape::Disc => assert!(d[1] == 0.0 && r <= 2.0 + 1e-5),
                }
                let dv = [0, 1, 2].map(|i| p.vel[i] - e.velocity[i]);
                let s = (dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]).sqrt();
                assert!(s <= e.velocity_spread + 1e-5);
            }
        }
    }

    /// Every particle is born exactly once, into a slot whose previous particle is dead.
    #[test]
    fn slots_never_overwrite_live_particles() {
        for (rate, life) in [(333.0, 1.7), (7.0, 0.05), (1000.0, 3.0), (0.5, 2.0)] {
            let e = Emitter {
                rate,
                lifetime: life,
                gravity: [0.0; 3],
                on_water: OnWater::Ignore,
                ..fountain()
            };
            let mut s = CpuSystem::new(std::slice::from_ref(&e));
            let cap = e.capacity();
            let mut born = 0u64;
            for n in 0..600u64 {
                for slot in 0..cap {
                    if born_in_step(&e, cap, slot, n).is_some() {
                        born += 1;
                        assert!(!s.particles[slot as usize].alive(), "rate {rate}: step {n}");
                    }
                }
                s.run(n, 1, &flat);
            }
            assert_eq!(born, e.spawned_before(600), "rate {rate}");
        }
    }

    /// The state at t = 2 s is the same at 24, 30, 60 and 144 fps (exactly: the same steps
    /// run; only how many per frame differs), and the same after a jump straight to 2 s.
    #[test]
    fn frame_rate_independent() {
        let e = fountain();
        let run = |fps: u32| {
            let mut s = CpuSystem::new(std::slice::from_ref(&e));
            for i in 0..=2 * fps {
                s.frame(i as f32 / fps as f32, &flat);
            }
            s.particles
        };
        let at24 = run(24);
        assert!(at24.iter().filter(|p| p.alive()).count() > 100);
        for fps in [30, 60, 144] {
            assert_eq!(run(fps), at24, "{fps} fps");
        }
        let mut jump = CpuSystem::new(std::slice::from_ref(&e));
        let a = jump.frame(2.0, &flat);
        assert!(a.reset && a.start > 0);
        assert_eq!(jump.particles, at24);
    }

    #[test]
    fn bounce_and_die_in_water() {
        let e = Emitter {
            velocity: [0.0, -3.0, 0.0],
            velocity_spread: 0.0,
            shape: EmitterShape::Point,
            ..fountain()
        };
        let mut p = spawn(&e, 0);
        let mut bounced = false;
        for _ in 0..120 {
            step_particle(&e, &mut p, STEP, &flat);
            assert!(p.pos[1] >= 0.0);
            bounced |= p.vel[1] > 0.0;
        }
        assert!(bounced);
        let die = Emitter {
            on_water: OnWater::Die,
            ..e
        };
        let mut p = spawn(&die, 0);
        let mut ev = Event::None;
        for _ in 0..120 {
            if let Event::Drowned(_) = step_particle(&die, &mut p, STEP, &flat) {
                ev = Event::Drowned([0.0; 2]);
            }
        }
        assert_eq!(ev, Event::Drowned([0.0; 2]));
        assert!(!p.alive());
    }

    #[test]
    fn soft_fade_curve() {
        assert_eq!(soft_fade(10.0, 10.5, 1.0), 0.0);
        assert_eq!(soft_fade(10.0, 9.0, 1.0), 1.0);
        assert!((soft_fade(10.0, 9.5, 1.0) - 0.5).abs() < 1e-6);
        assert!((soft_fade(10.0, 9.75, 1.0) - 0.125).abs() < 1e-6);
        assert_eq!(soft_fade(10.0, 9.99, 0.0), 1.0);
        let mut last = 0.0;
        for i in 0..=100 {
            let f = soft_fade(10.0, 10.0 - i as f32 * 0.01, 1.0);
            assert!(f >= last);
            last = f;
        }
    }
}
