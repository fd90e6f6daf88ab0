//! Emitters fed by bursts (issue 13 part 3): the spray and splashes `crate::water::spray`
//! decides on the CPU each frame, spawned by the same `particles.simulate` dispatch as the
//! scene's emitters.
//!
//! **The spawn mode.** A fed emitter's births are not a function of time (`rate` only sizes
//! its slots, [`capacity_rate`]): each frame the sum of its bursts' counts `N` (at most the
//! capacity) is born over the frame's steps, `floor(N·j/steps)` before step j, and birth `r`
//! of the frame (spawn index `k = born + r`) takes the burst whose running sum holds `r`
//! (a fixed-length binary search in simulate.wgsl, `burst_of` here); the hash of
//! (seed, k) places it in a ball of `extent[2]` around the burst's position and spreads its
//! velocity in a ball of the burst's spread around the burst's velocity. The CPU twin is
//! [`spawn_burst`] and [`FedCpu`].
//!
//! **State.** The birth counter `born` is cumulative (one per fed emitter, kept by
//! `Particles`): it cannot be recomputed from the time, as a scene emitter's can. A time jump
//! (the particle [`super::cpu::Clock`] resets) restarts it at 0 with every slot cleared, and
//! that frame's bursts are born in its last step: the spray of the skipped frames is not
//! reconstructed (it depended on the frames' bursts, which were never computed). A frame that
//! runs no step (above 120 fps) births nothing: its bursts are dropped.
//!
//! **Slots.** Birth k lives in slot `k mod capacity`: when more than `capacity` particles are
//! born within one lifetime, a birth takes the slot of the particle born `capacity` before
//! it, still alive: the oldest live spray is overwritten (it is the one nearest its end, so
//! the image loses the faintest drops first). A frame never births more than the capacity.

use crate::scene::emitter::{Blend, Emitter, EmitterShape, OnWater, SIMULATION_HZ, Sprite};
use crate::water::spray::{Burst, BurstKind};

use super::cpu::{self, Particle, STEP};

/// Most bursts of all fed emitters in one frame (the rest are dropped).
pub const MAX_BURSTS: usize = 4096;
/// Slots of each spray emitter.
pub const SPRAY_CAPACITY: u32 = 8192;
/// Binary-search steps over a fed emitter's bursts (`ceil(log2(MAX_BURSTS)) + 1`).
pub const SEARCH_STEPS: u32 = 13;
/// `position.w` of a fed emitter on the GPU (the shapes are 0 to 3).
pub const SHAPE_BURSTS: f32 = 4.0;

/// One burst as the GPU reads it (`Burst` in simulate.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct BurstGpu {
    /// xyz, velocity spread (m/s).
    pub position: [f32; 4],
    /// xyz (m/s), unused.
    pub velocity: [f32; 4],
    /// The first birth of the frame (relative) that is this burst's, its count, unused ×2.
    pub range: [u32; 4],
}

/// The `rate` that gives an emitter of `lifetime` s about `capacity` slots
/// ([`Emitter::capacity`]).
pub fn capacity_rate(capacity: u32, lifetime: f32) -> f32 {
    let steps = (lifetime as f64 * SIMULATION_HZ as f64).ceil().max(1.0);
    ((capacity.saturating_sub(2)) as f64 * SIMULATION_HZ as f64 / steps) as f32
}

/// The splash emitter: white drops thrown by hulls, entries and surf, under gravity, lit,
/// soft, dying in the water where they raise foam.
pub fn splash_emitter() -> Emitter {
    let lifetime = 2.5;
    Emitter {
        position: [0.0; 3],
        shape: EmitterShape::Point,
        extent: [0.0, 0.0, 0.25],
        rate: capacity_rate(SPRAY_CAPACITY, lifetime),
        lifetime,
        velocity: [0.0; 3],
        velocity_spread: 0.0,
        gravity: [0.0, -9.81, 0.0],
        drag: 0.4,
        wind: [0.0; 3],
        size: [0.12, 0.3],
        color_start: [0.85, 0.9, 0.95, 0.9],
        color_end: [0.85, 0.9, 0.95, 0.2],
        lit: 1.0,
        sprite: Sprite::Soft,
        blend: Blend::Alpha,
        soft_distance: 0.2,
        on_water: OnWater::Die,
        restitution: 0.0,
        foam: 0.5,
        seed: 0x5b1a,
    }
}

/// The crest mist: fine spray torn off breaking crests, carried by the wind (`wind`, m/s,
/// world xz), slowly falling.
pub fn mist_emitter(wind: [f32; 2]) -> Emitter {
    let lifetime = 3.0;
    Emitter {
        extent: [0.0, 0.0, 0.6],
        rate: capacity_rate(SPRAY_CAPACITY, lifetime),
        lifetime,
        gravity: [0.0, -1.5, 0.0],
        drag: 1.2,
        wind: [wind[0], 0.0, wind[1]],
        size: [0.5, 1.6],
        color_start: [0.85, 0.9, 0.95, 0.35],
        color_end: [0.85, 0.9, 0.95, 0.0],
        sprite: Sprite::Smoke,
        soft_distance: 0.6,
        foam: 0.0,
        seed: 0x3157,
        ..splash_emitter()
    }
}

/// Which spray emitter a burst feeds: 0 splash (hulls, entries), 1 mist (crests and surf:
/// the surf's spray reads as a white haze along the shore, which the splash's drops, a few
/// centimetres across, do not give at the tens of metres the shore is seen from).
pub fn feed_of(kind: BurstKind) -> usize {
    match kind {
        BurstKind::Crest | BurstKind::Surf => 1,
        BurstKind::Hull | BurstKind::Entry => 0,
    }
}

/// One fed emitter's bursts of a frame, packed: its part of the burst buffer and the
/// frame's births (at most `capacity`, bursts past it dropped).
pub fn pack(bursts: &[Burst], capacity: u32, room: usize) -> (Vec<BurstGpu>, u32) {
    let mut out = Vec::new();
    let mut total = 0u32;
    for b in bursts {
        if out.len() >= room || total >= capacity {
            break;
        }
        let count = b.count.min(capacity - total);
        if count == 0 {
            continue;
        }
        out.push(BurstGpu {
            position: [b.position.x, b.position.y, b.position.z, b.spread],
            velocity: [b.velocity.x, b.velocity.y, b.velocity.z, 0.0],
            range: [total, count, 0, 0],
        });
        total += count;
    }
    (out, total)
}

/// Births before each of a frame's `steps` steps (and after the last), relative to its
/// first: `total` spread evenly, or all in the last step after a reset.
pub fn births_table(total: u32, steps: u32, reset: bool) -> Vec<u32> {
    (0..=steps)
        .map(|j| {
            if steps == 0 {
                0
            } else if reset {
                if j == steps { total } else { 0 }
            } else {
                ((total as u64 * j as u64) / steps as u64) as u32
            }
        })
        .collect()
}

/// The burst (index into `bursts`) that birth `r` of the frame belongs to: the last whose
/// first birth is at most `r` (simulate.wgsl's fixed-length search).
pub fn burst_of(bursts: &[BurstGpu], r: u32) -> usize {
    let (mut lo, mut hi) = (0usize, bursts.len());
    for _ in 0..SEARCH_STEPS {
        if hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if bursts[mid].range[0] <= r {
                lo = mid;
            } else {
                hi = mid;
            }
        }
    }
    lo
}

/// Particle `k` (frame birth `r`) of the fed emitter `e` (simulate.wgsl's `spawn_burst`).
pub fn spawn_burst(e: &Emitter, bursts: &[BurstGpu], r: u32, k: u32) -> Particle {
    let b = bursts[burst_of(bursts, r)];
    let rn = |c| cpu::rnd(e.seed, k, c);
    let d = cpu::sphere_dir(rn(1), rn(2));
    let rad = e.extent[2] * rn(0).cbrt();
    let v = cpu::sphere_dir(rn(4), rn(5));
    let sp = b.position[3] * rn(3).cbrt();
    Particle {
        pos: [0, 1, 2].map(|i| b.position[i] + d[i] * rad),
        age: 0,
        vel: [0, 1, 2].map(|i| b.velocity[i] + v[i] * sp),
        id: k,
    }
}

/// The CPU twin of one fed emitter.
#[derive(Clone, Debug)]
pub struct FedCpu {
    pub emitter: Emitter,
    pub particles: Vec<Particle>,
    pub clock: cpu::Clock,
    /// Particles born so far (since the last reset).
    pub born: u64,
}

impl FedCpu {
    pub fn new(e: &Emitter) -> FedCpu {
        FedCpu {
            emitter: e.clone(),
            particles: vec![Particle::EMPTY; e.capacity() as usize],
            clock: cpu::Clock::default(),
            born: 0,
        }
    }

    /// The frame at `time` with these bursts.
    pub fn frame(
        &mut self,
        time: f32,
        bursts: &[Burst],
        surface: &dyn Fn(f32, f32) -> Option<f32>,
    ) {
        let e = &self.emitter;
        let cap = e.capacity();
        let a = self
            .clock
            .advance(time, cpu::warm_steps(std::slice::from_ref(e)));
        if a.reset {
            self.particles.fill(Particle::EMPTY);
            self.born = 0;
        }
        let (packed, total) = pack(bursts, cap, MAX_BURSTS);
        let total = if a.steps == 0 { 0 } else { total };
        let table = births_table(total, a.steps, a.reset);
        let c = cap as u64;
        for slot in 0..cap {
            let p = &mut self.particles[slot as usize];
            let q = ((slot as u64 + c - self.born % c) % c) as u32;
            for j in 0..a.steps as usize {
                let (r0, r1) = (table[j], table[j + 1]);
                if r1 > q {
                    let r = q + cap * ((r1 - 1 - q) / cap);
                    if r >= r0 {
                        *p = spawn_burst(e, &packed, r, (self.born + r as u64) as u32);
                    }
                }
                cpu::step_particle(e, p, STEP, surface);
            }
        }
        self.born += total as u64;
    }

    pub fn live(&self) -> usize {
        self.particles.iter().filter(|p| p.alive()).count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn burst(count: u32) -> Burst {
        Burst {
            kind: BurstKind::Hull,
            position: Vec3::new(0.0, 1.0, 0.0),
            velocity: Vec3::ZERO,
            spread: 0.1,
            count,
        }
    }

    /// Births spread evenly over a frame's steps, all in the last step after a restart, none
    /// without a step; a frame never births more than the capacity.
    #[test]
    fn births_table_and_the_capacity() {
        assert_eq!(births_table(10, 4, false), vec![0, 2, 5, 7, 10]);
        assert_eq!(births_table(10, 4, true), vec![0, 0, 0, 0, 10]);
        assert_eq!(births_table(10, 0, false), vec![0]);
        let (packed, total) = pack(&[burst(5000), burst(5000)], 8192, MAX_BURSTS);
        assert_eq!(total, 8192);
        assert_eq!(packed[1].range, [5000, 3192, 0, 0]);
        for r in [0, 4999, 5000, 8191] {
            assert_eq!(burst_of(&packed, r), (r >= 5000) as usize);
        }
    }

    /// More births within a lifetime than slots: the newest take the slots of the oldest, which
    /// were still alive (the stated behaviour), and no birth is lost.
    #[test]
    fn the_oldest_live_spray_is_overwritten() {
        let e = Emitter {
            gravity: [0.0; 3],
            on_water: OnWater::Ignore,
            ..splash_emitter()
        };
        let cap = e.capacity();
        assert_eq!(cap, SPRAY_CAPACITY);
        let mut s = FedCpu::new(&e);
        s.frame(1.0, &[burst(6000)], &|_, _| None);
        s.frame(1.0 + 1.0 / 30.0, &[burst(6000)], &|_, _| None);
        assert_eq!(s.born, 12000);
        assert_eq!(s.live(), cap as usize);
        // slots 0..3808 now hold births 8192..12000; the rest still the first frame's
        let ids: Vec<u32> = s.particles.iter().map(|p| p.id).collect();
        assert!(
            ids[..3808]
                .iter()
                .enumerate()
                .all(|(i, &k)| k == 8192 + i as u32)
        );
        assert!(
            ids[3808..6000]
                .iter()
                .enumerate()
                .all(|(i, &k)| k == 3808 + i as u32)
        );
    }
}
