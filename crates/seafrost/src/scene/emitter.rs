//! A particle emitter (`[[emitters]]` in a scene file): plain CPU data, what is emitted and
//! how it moves, looks and ends. The GPU particle system that simulates and draws it is
//! `crate::particles`; every range here is what that system is built and tested for.

/// Where new particles start, around [`Emitter::position`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum EmitterShape {
    /// At the position.
    #[default]
    Point,
    /// Uniformly inside a sphere of radius `extent[0]`.
    Sphere,
    /// Uniformly inside a box of half sizes `extent`.
    Box,
    /// Uniformly on a horizontal disc of radius `extent[0]`.
    Disc,
}

crate::settings_choice!(EmitterShape { Point = "point", Sphere = "sphere", Box = "box", Disc = "disc" });

/// The sprite each particle is drawn with (procedural: no texture is read). Image sprites are
/// planned: `sprite = "texture"` is refused as not built yet.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Sprite {
    /// A round blob, `(1 − r²)²`: spray, sparks, embers.
    #[default]
    Soft,
    /// A lumpy puff (a few value-noise octaves under a round mask, different per particle):
    /// smoke, steam, dust.
    Smoke,
}

crate::settings_choice!(Sprite { Soft = "soft", Smoke = "smoke" } planned ["texture"]);

/// How a particle's colour is combined with the image.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Blend {
    /// Added (order does not matter: never sorted): fire, sparks, glints.
    #[default]
    Additive,
    /// Over the image by its alpha, drawn back to front (sorted on the GPU): smoke, spray.
    Alpha,
}

crate::settings_choice!(Blend { Additive = "additive", Alpha = "alpha" });

/// What a particle does where it reaches the water surface.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum OnWater {
    /// It dies there (and raises foam when `foam` > 0).
    #[default]
    Die,
    /// It bounces off the surface with `restitution`.
    Bounce,
    /// The water does not touch it.
    Ignore,
}

crate::settings_choice!(OnWater { Die = "die", Bounce = "bounce", Ignore = "ignore" });

crate::settings_struct! {
    /// One emitter. Particles are born at `rate` per second of scene time (the n-th at
    /// n / rate s), live `lifetime` s, and between those move under gravity, drag towards the
    /// wind's velocity and the water's surface; size and colour go from their `_start` to their
    /// `_end` values over the lifetime.
    #[derive(Clone, Debug, PartialEq)]
    pub struct Emitter in "emitters" {
        /// Where particles start (world metres).
        pub position: [f32; 3] = [0.0, 1.0, 0.0] => "position (m)", range(-1e5, 1e5);
        /// The shape particles start in, around the position.
        pub shape: EmitterShape = EmitterShape::Point => "shape";
        /// The shape's size: the radius (sphere, disc: `extent[0]`) or half sizes (box), m.
        pub extent: [f32; 3] = [0.5, 0.5, 0.5] => "extent (m)", range(0.0, 1000.0);
        /// Particles born per second.
        pub rate: f32 = 50.0 => "rate (1/s)", range(0.0, 1e6), log(0.1);
        /// Seconds each particle lives.
        pub lifetime: f32 = 3.0 => "lifetime (s)", range(0.05, 15.0);
        /// Mean starting velocity (m/s).
        pub velocity: [f32; 3] = [0.0, 2.0, 0.0] => "velocity (m/s)", range(-200.0, 200.0);
        /// Random part of the starting velocity: uniform in a ball of this radius (m/s).
        pub velocity_spread: f32 = 0.5 => "velocity spread (m/s)", range(0.0, 200.0);
        /// Acceleration (m/s²): gravity, or buoyancy for smoke (y > 0).
        pub gravity: [f32; 3] = [0.0, -9.81, 0.0] => "gravity (m/s²)", range(-100.0, 100.0);
        /// Drag (1/s): how fast the particle's velocity relaxes to the wind's.
        pub drag: f32 = 0.5 => "drag (1/s)", range(0.0, 50.0);
        /// The air's velocity (m/s) that drag pulls towards.
        pub wind: [f32; 3] = [0.0, 0.0, 0.0] => "wind (m/s)", range(-100.0, 100.0);
        /// Sprite size (diameter, m) at birth and at death.
        pub size: [f32; 2] = [0.3, 0.6] => "size (m)", range(0.001, 100.0);
        /// Linear RGB (emitted or albedo, see `lit`) and opacity at birth.
        pub color_start: [f32; 4] = [1.0, 1.0, 1.0, 1.0] => "colour at birth", range(0.0, 1000.0);
        /// Linear RGB and opacity at death.
        pub color_end: [f32; 4] = [1.0, 1.0, 1.0, 0.0] => "colour at death", range(0.0, 1000.0);
        /// How much the colour is lit by the sun (with its shadow) and the sky's ambient
        /// (1: an albedo, 0: emitted as is).
        pub lit: f32 = 1.0 => "lit", range(0.0, 1.0);
        /// The sprite.
        pub sprite: Sprite = Sprite::Soft => "sprite";
        /// How it blends.
        pub blend: Blend = Blend::Alpha => "blend";
        /// Soft-particle fade distance (m): the sprite fades out over this depth in front of
        /// the opaque scene or the water (0: a hard cut).
        pub soft_distance: f32 = 0.5 => "soft distance (m)", range(0.0, 100.0);
        /// What the water surface does to the particles.
        pub on_water: OnWater = OnWater::Die => "on water";
        /// Kept fraction of the vertical speed when bouncing (`on_water = "bounce"`).
        pub restitution: f32 = 0.3 => "restitution", range(0.0, 1.0);
        /// Foam each particle that dies in the water adds there (0: none).
        pub foam: f32 = 0.0 => "foam", range(0.0, 10.0);
        /// The seed of the emitter's random numbers (starting point, velocity, size, sprite).
        pub seed: u32 = 1 => "seed";
    }
}

/// Steps per second of the particle simulation (a fixed step, whatever the frame rate).
pub const SIMULATION_HZ: u32 = 120;
/// Most emitters in a scene.
pub const MAX_EMITTERS: usize = 16;
/// Most particles of all emitters together (the sum of their [`Emitter::capacity`]).
pub const MAX_PARTICLES: u32 = 1 << 20;

impl Emitter {
    /// Simulation steps a particle lives: `ceil(lifetime · SIMULATION_HZ)`.
    pub fn lifetime_steps(&self) -> u32 {
        (self.lifetime as f64 * SIMULATION_HZ as f64)
            .ceil()
            .max(1.0) as u32
    }

    /// Particles born in the first `step` steps: `floor(step · rate / SIMULATION_HZ)` (exact
    /// in f64 for any step count a session reaches).
    pub fn spawned_before(&self, step: u64) -> u64 {
        (step as f64 * self.rate as f64 / SIMULATION_HZ as f64).floor() as u64
    }

    /// Most particles alive at once, the emitter's slots: particle k lives in slot
    /// `k mod capacity`, and the particle it replaces is always dead by then (at most
    /// `rate · lifetime_steps / SIMULATION_HZ + 1` are born within one lifetime).
    pub fn capacity(&self) -> u32 {
        let c = (self.rate as f64 * self.lifetime_steps() as f64 / SIMULATION_HZ as f64).ceil();
        (c.min(MAX_PARTICLES as f64) as u32).saturating_add(2)
    }
}

/// Check a scene's emitters: each within its ranges, at most [`MAX_EMITTERS`] of them and
/// [`MAX_PARTICLES`] slots in all (the scene file reports the same at the line).
pub fn validate(emitters: &[Emitter]) -> Result<(), String> {
    if emitters.len() > MAX_EMITTERS {
        return Err(format!(
            "{} emitters; a scene has at most {MAX_EMITTERS}",
            emitters.len()
        ));
    }
    let mut total = 0u64;
    for (i, e) in emitters.iter().enumerate() {
        crate::schema::check_at(e, &format!("emitters.{i}"))?;
        total += e.capacity() as u64;
    }
    if total > MAX_PARTICLES as u64 {
        return Err(format!(
            "the emitters need {total} particles; a scene may have at most {MAX_PARTICLES}"
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validate_catches_what_the_gpu_cannot_hold() {
        assert!(validate(&vec![Emitter::default(); 3]).is_ok());
        let many = vec![Emitter::default(); MAX_EMITTERS + 1];
        assert!(validate(&many).unwrap_err().contains("at most 16"));
        let big = Emitter {
            rate: 1e6,
            lifetime: 15.0,
            ..Default::default()
        };
        assert!(validate(&[big]).unwrap_err().contains("at most"));
        let bad = Emitter {
            drag: -1.0,
            ..Default::default()
        };
        assert!(validate(&[bad]).unwrap_err().starts_with("emitters.0.drag"));
    }
}
