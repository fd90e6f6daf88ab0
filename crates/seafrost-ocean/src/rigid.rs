//! Buoyant rigid bodies on the shared ocean (issue 14, part 2): a box that floats, heaves,
//! pitches and rolls under buoyancy, gravity and drag from the same surface the renderer
//! draws.
//!
//! Forces, each step: [`WaterSurface::buoyancy`] (the box's exact submerged volume under the
//! water plane fitted beneath it, so its buoyancy ρgV at the centroid of that volume, plus its
//! weight), then drag on the velocity relative to the water's own (where the surface gives
//! one), `−f·m·(c₁ v + c₂ |v| v)`, and rotational drag `−f·c_r·I ω`, both scaled by the
//! submerged fraction f, so a body in the air falls freely. The inertia is the solid box's,
//! `I = m/3 · (b² + c², a² + c², a² + b²)` for half sizes (a, b, c), rotated into the world.
//!
//! Centre of mass: [`FloatingBody::centre_of_mass`] may sit off the box's centre (ballast, a
//! keel, a heavy engine), and then decides which way up the body floats: the buoyancy acts at
//! the centroid of the submerged volume and the weight at the centre of mass, so the torque
//! about the centre of mass is `(c_B − c_G) × (0, ρgV, 0)` and a box whose centre of mass is
//! low enough (below its metacentre, Biran & López-Pulido, *Ship Hydrostatics and Stability*,
//! ch. 2) rights itself from upside down. The inertia stays the solid box's, taken about the
//! centre of mass (an approximation: it sets how fast the body turns, not where it comes to
//! rest).
//!
//! Integration: semi-implicit (symplectic) Euler at a fixed step [`FloatingBody::step_s`],
//! velocities first, then positions with the new velocities, the orientation by
//! `q ← normalize(q + ½ h ω q)`. [`FloatingBody::advance_to`] runs whole steps up to a time
//! and carries the rest, so the state at a time does not depend on how the caller's frames cut
//! it. All arithmetic of the state is f64 with IEEE basic operations only (no transcendental
//! functions, no fused multiply-add), so the result for a given step and ocean is the same on
//! every machine, to the bit.
//!
//! Not modelled: added mass (the water the body must push as it heaves; it lengthens the real
//! heave period by some 10–30 % for a box), wave radiation damping (stood in for by the drag),
//! slamming, and collisions between bodies.

use crate::error::{OceanError, check as check_field};
use crate::physics::{Body, BuoyancyParams, Shape, WaterSurface};

/// Drag coefficients of a [`FloatingBody`] (applied in proportion to the submerged fraction).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drag {
    /// Linear drag, 1/s.
    pub linear: f32,
    /// Quadratic drag, 1/m.
    pub quadratic: f32,
    /// Rotational drag, 1/s.
    pub angular: f32,
}

impl Default for Drag {
    fn default() -> Self {
        // About 8 % of critical damping in heave for a box floating a third under (real
        // floating boxes lose energy to the waves they radiate at 5–20 %).
        Drag {
            linear: 3.0,
            quadratic: 0.4,
            angular: 1.5,
        }
    }
}

/// The moving state of a body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyState {
    /// Centre of mass (the box's centre plus [`FloatingBody::centre_of_mass`] turned into the
    /// world), world metres.
    pub position: [f64; 3],
    /// Orientation quaternion [x, y, z, w], unit.
    pub rotation: [f64; 4],
    /// m/s.
    pub velocity: [f64; 3],
    /// rad/s, world axes.
    pub angular_velocity: [f64; 3],
}

/// A solid box floating on a [`WaterSurface`].
#[derive(Debug, Clone, PartialEq)]
pub struct FloatingBody {
    /// Half sizes along the box's local axes, metres, > 0.
    pub half_extents: [f32; 3],
    /// kg, > 0.
    pub mass: f32,
    pub drag: Drag,
    /// Where the centre of mass sits relative to the box's centre, along the box's axes,
    /// metres (default 0: a uniform box). It must lie inside the box.
    pub centre_of_mass: [f32; 3],
    pub state: BodyState,
    /// The simulated time of `state`, seconds.
    pub time: f64,
    /// The fixed step, seconds.
    pub step_s: f64,
}

/// What one step found (for splashes and tests).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInfo {
    /// Submerged fraction of the volume, [0, 1].
    pub submerged: f32,
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Rotate v by unit quaternion q ([x, y, z, w]).
fn rotate(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
    let u = [q[0], q[1], q[2]];
    let t = cross(u, v);
    let t = [2.0 * t[0], 2.0 * t[1], 2.0 * t[2]];
    let c = cross(u, t);
    [
        v[0] + q[3] * t[0] + c[0],
        v[1] + q[3] * t[1] + c[1],
        v[2] + q[3] * t[2] + c[2],
    ]
}

fn conj(q: [f64; 4]) -> [f64; 4] {
    [-q[0], -q[1], -q[2], q[3]]
}

impl FloatingBody {
    /// A box of `half_extents` and `mass` at rest at `position`, turned by `rotation`, stepped
    /// at `step_s` (1/120 s is a good default). Errors name the field that is out of range.
    pub fn new(
        half_extents: [f32; 3],
        mass: f32,
        position: [f64; 3],
        rotation: [f64; 4],
        step_s: f64,
    ) -> Result<FloatingBody, OceanError> {
        for h in half_extents {
            check_field(
                "body.half_extents",
                h as f64,
                h > 0.0 && h.is_finite(),
                "must be finite and > 0 m",
            )?;
        }
        check_field(
            "body.mass",
            mass as f64,
            mass > 0.0 && mass.is_finite(),
            "must be finite and > 0 kg",
        )?;
        check_field(
            "step",
            step_s,
            step_s > 0.0 && step_s <= 0.1,
            "must be in (0, 0.1] s",
        )?;
        for p in position {
            check_field("body.position", p, p.is_finite(), "must be finite")?;
        }
        let n = rotation.iter().map(|c| c * c).sum::<f64>().sqrt();
        check_field(
            "body.rotation",
            n,
            n > 1e-9 && n.is_finite(),
            "must be a non-zero quaternion",
        )?;
        Ok(FloatingBody {
            half_extents,
            mass,
            drag: Drag::default(),
            centre_of_mass: [0.0; 3],
            state: BodyState {
                position,
                rotation: rotation.map(|c| c / n),
                velocity: [0.0; 3],
                angular_velocity: [0.0; 3],
            },
            time: 0.0,
            step_s,
        })
    }

    /// World position of the box's centre (the centre of mass less its offset).
    pub fn box_centre(&self) -> [f64; 3] {
        let o = rotate(self.state.rotation, self.centre_of_mass.map(|c| c as f64));
        let p = self.state.position;
        [p[0] - o[0], p[1] - o[1], p[2] - o[2]]
    }

    /// Set [`FloatingBody::centre_of_mass`], keeping the box where it is (the state's
    /// position moves to the new centre of mass). Errors if it is not inside the box.
    pub fn set_centre_of_mass(&mut self, offset: [f32; 3]) -> Result<(), OceanError> {
        for (o, h) in offset.iter().zip(self.half_extents) {
            check_field(
                "body.centre_of_mass",
                *o as f64,
                o.is_finite() && o.abs() < h,
                "must lie inside the box",
            )?;
        }
        let centre = self.box_centre();
        self.centre_of_mass = offset;
        let o = rotate(self.state.rotation, offset.map(|c| c as f64));
        self.state.position = [centre[0] + o[0], centre[1] + o[1], centre[2] + o[2]];
        Ok(())
    }

    /// Principal moments of inertia (kg·m²) about the local axes.
    pub fn inertia(&self) -> [f64; 3] {
        let [a, b, c] = self.half_extents.map(|h| h as f64);
        let k = self.mass as f64 / 3.0;
        [
            k * (b * b + c * c),
            k * (a * a + c * c),
            k * (a * a + b * b),
        ]
    }

    /// One fixed step on `water`.
    pub fn step(
        &mut self,
        water: &dyn WaterSurface,
        params: &BuoyancyParams,
    ) -> Result<StepInfo, OceanError> {
        let h = self.step_s;
        let s = self.state;
        let q = s.rotation;
        let centre = self.box_centre();
        let body = Body {
            shape: Shape::Box {
                half_extents: self.half_extents,
                rotation: q.map(|c| c as f32),
            },
            center: centre.map(|c| c as f32),
            mass: self.mass,
        };
        let b = water.buoyancy(&body, params)?;
        // The torque of the buoyancy about the centre of mass: (c_B − c_G) × (0, ρgV, 0).
        let fb = params.water_density as f64 * params.gravity as f64 * b.submerged_volume as f64;
        let arm = [
            b.center_of_buoyancy[0] as f64 - s.position[0],
            b.center_of_buoyancy[1] as f64 - s.position[1],
            b.center_of_buoyancy[2] as f64 - s.position[2],
        ];
        let torque = if b.submerged_volume > 0.0 {
            [-arm[2] * fb, 0.0, arm[0] * fb]
        } else {
            [0.0; 3]
        };
        let [hx, hy, hz] = self.half_extents.map(|v| v as f64);
        let volume = 8.0 * hx * hy * hz;
        let frac = (b.submerged_volume as f64 / volume).clamp(0.0, 1.0);
        let m = self.mass as f64;
        // Drag on the velocity relative to the water's.
        let vw = water
            .velocity_at(s.position[0] as f32, s.position[2] as f32)
            .map(|v| v.map(|c| c as f64))
            .unwrap_or([0.0; 3]);
        let vr = [
            s.velocity[0] - vw[0],
            s.velocity[1] - vw[1],
            s.velocity[2] - vw[2],
        ];
        let speed = (vr[0] * vr[0] + vr[1] * vr[1] + vr[2] * vr[2]).sqrt();
        let d = &self.drag;
        let k = frac * m * (d.linear as f64 + d.quadratic as f64 * speed);
        let force = [
            b.force[0] as f64 - k * vr[0],
            b.force[1] as f64 - k * vr[1],
            b.force[2] as f64 - k * vr[2],
        ];
        // Torque, into the body frame, divided by the principal moments, back to the world;
        // rotational drag −f c_r I ω in the body frame too.
        let inertia = self.inertia();
        let tau_body = rotate(conj(q), torque);
        let w_body = rotate(conj(q), s.angular_velocity);
        let cr = frac * d.angular as f64;
        let alpha_body = [
            tau_body[0] / inertia[0] - cr * w_body[0],
            tau_body[1] / inertia[1] - cr * w_body[1],
            tau_body[2] / inertia[2] - cr * w_body[2],
        ];
        let alpha = rotate(q, alpha_body);
        let mut n = s;
        for i in 0..3 {
            n.velocity[i] = s.velocity[i] + h * force[i] / m;
            n.angular_velocity[i] = s.angular_velocity[i] + h * alpha[i];
            n.position[i] = s.position[i] + h * n.velocity[i];
        }
        // q ← normalize(q + ½ h (ω, 0) ⊗ q).
        let w = n.angular_velocity;
        let dq = [
            w[0] * q[3] + w[1] * q[2] - w[2] * q[1],
            w[1] * q[3] + w[2] * q[0] - w[0] * q[2],
            w[2] * q[3] + w[0] * q[1] - w[1] * q[0],
            -(w[0] * q[0] + w[1] * q[1] + w[2] * q[2]),
        ];
        let mut r = [0.0; 4];
        for i in 0..4 {
            r[i] = q[i] + 0.5 * h * dq[i];
        }
        let len = r.iter().map(|c| c * c).sum::<f64>().sqrt();
        n.rotation = r.map(|c| c / len);
        self.state = n;
        self.time += h;
        Ok(StepInfo {
            submerged: frac as f32,
        })
    }

    /// Run whole steps until the next one would pass `t` (the rest is carried to the next
    /// call), all on `water`. Returns the number of steps.
    pub fn advance_to(
        &mut self,
        t: f64,
        water: &dyn WaterSurface,
        params: &BuoyancyParams,
    ) -> Result<u32, OceanError> {
        let mut n = 0;
        while self.time + self.step_s <= t + 1e-9 {
            self.step(water, params)?;
            n += 1;
        }
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::SurfaceSample;

    /// A calm sea at height `h`.
    struct Calm {
        h: f32,
    }
    impl WaterSurface for Calm {
        fn sample(&self, x: f32, z: f32) -> SurfaceSample {
            SurfaceSample {
                position: [x, self.h, z],
                normal: [0.0, 1.0, 0.0],
                jacobian: 1.0,
                grid_point: [x, z],
                velocity: None,
                residual: 0.0,
                iterations: 0,
            }
        }
    }

    const RHO: f64 = 1025.0;
    const G: f64 = 9.81;

    /// A crate 2 m × 0.5 m × 1.5 m of 600 kg: it floats 600 / (1025 · 3) = 0.195 m deep, and
    /// upright (its metacentre is 0.8 m above its centre of mass). A uniform cube would not
    /// be a fair test: between about 0.21 and 0.79 of the water's density it floats tilted.
    fn cube(y: f64) -> FloatingBody {
        FloatingBody::new(
            HALF,
            MASS as f32,
            [2.0, y, -1.0],
            [0.0, 0.0, 0.0, 1.0],
            1.0 / 120.0,
        )
        .unwrap()
    }
    const HALF: [f32; 3] = [1.0, 0.25, 0.75];
    const MASS: f64 = 600.0;
    const AREA: f64 = 3.0;
    /// Where the centre sits at rest on a calm sea at 0.
    fn rest() -> f64 {
        0.25 - MASS / (RHO * AREA)
    }

    #[test]
    fn floats_at_its_equilibrium_draft() {
        let sea = Calm { h: 0.0 };
        let p = BuoyancyParams::default();
        let mut b = cube(0.2);
        b.advance_to(40.0, &sea, &p).unwrap();
        let draft = 0.25 - b.state.position[1];
        let want = MASS / (RHO * AREA);
        eprintln!("draft {draft:.5} m, expected {want:.5}");
        assert!(
            (draft - want).abs() / want < 0.02,
            "draft {draft:.4} m, expected {want:.4}"
        );
        assert!(b.state.velocity[1].abs() < 1e-3);
    }

    #[test]
    fn heave_period_matches_the_analytic_one() {
        // No drag: m y'' = −ρ g A y, T = 2π √(m / (ρ g A)).
        let sea = Calm { h: 0.0 };
        let p = BuoyancyParams::default();
        let mut b = cube(0.0);
        b.drag = Drag {
            linear: 0.0,
            quadratic: 0.0,
            angular: 0.0,
        };
        let eq = rest();
        b.state.position[1] = eq + 0.05;
        let mut crossings = vec![];
        let mut prev = b.state.position[1] - eq;
        for _ in 0..(120 * 8) {
            b.step(&sea, &p).unwrap();
            let y = b.state.position[1] - eq;
            if prev > 0.0 && y <= 0.0 {
                // Linear interpolation of the downward crossing.
                crossings.push(b.time - b.step_s * y / (y - prev));
            }
            prev = y;
        }
        assert!(crossings.len() >= 5, "{crossings:?}");
        let measured =
            (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
        let want = 2.0 * std::f64::consts::PI * (MASS / (RHO * G * AREA)).sqrt();
        eprintln!("heave period {measured:.5} s, analytic {want:.5} s");
        assert!(
            (measured - want).abs() / want < 0.05,
            "period {measured:.4} s, analytic {want:.4} s"
        );
    }

    #[test]
    fn a_box_dropped_from_2_m_plunges_bobs_and_settles() {
        let sea = Calm { h: 0.0 };
        let p = BuoyancyParams::default();
        let mut b = cube(2.25); // its bottom 2 m above the water
        let mut deepest = f64::MAX;
        let mut entered_at = None;
        let mut rises = 0;
        let mut prev_v = 0.0;
        for _ in 0..(120 * 30) {
            let info = b.step(&sea, &p).unwrap();
            if entered_at.is_none() && info.submerged > 0.0 {
                entered_at = Some(b.time);
            }
            deepest = deepest.min(b.state.position[1]);
            if prev_v < 0.0 && b.state.velocity[1] >= 0.0 {
                rises += 1;
            }
            prev_v = b.state.velocity[1];
        }
        let t_fall = (2.0 * 2.0 / G).sqrt();
        let entered = entered_at.unwrap();
        assert!(
            (entered - t_fall).abs() < 0.02,
            "entered at {entered:.3} s, free fall {t_fall:.3}"
        );
        let eq = rest();
        assert!(
            deepest < eq - 0.1,
            "it plunges past its waterline: {deepest:.3}"
        );
        assert!(rises >= 2, "it bobs ({rises} turns)");
        assert!(
            (b.state.position[1] - eq).abs() < 0.005,
            "settled at {:.4}",
            b.state.position[1]
        );
    }

    #[test]
    fn a_tilted_box_rights_itself() {
        let sea = Calm { h: 0.0 };
        let p = BuoyancyParams::default();
        // Wide and flat: stable. Released 25° about z.
        let a = 25f64.to_radians() * 0.5;
        let mut b = FloatingBody::new(
            [1.0, 0.25, 1.0],
            600.0,
            [0.0, -0.1, 0.0],
            [0.0, 0.0, a.sin(), a.cos()],
            1.0 / 120.0,
        )
        .unwrap();
        b.advance_to(30.0, &sea, &p).unwrap();
        let up = rotate(b.state.rotation, [0.0, 1.0, 0.0]);
        assert!(up[1] > 0.9995, "still tilted: up = {up:?}");
    }

    /// A narrow box, 2 m × 1 m × 0.6 m, 300 kg (it floats 0.244 m deep): its metacentre in
    /// roll is `KB + B²/(12 d) = 0.122 + 0.123 = 0.245 m` above its bottom, so it floats
    /// upright only if its centre of mass is lower than that, 0.255 m below its centre or
    /// more. `com_y` is the offset of the centre of mass; released `tilt_deg` about its long
    /// axis, it runs for 60 s and returns its up axis.
    fn roll_release(com_y: f32, tilt_deg: f64) -> [f64; 3] {
        let sea = Calm { h: 0.0 };
        let p = BuoyancyParams::default();
        let a = tilt_deg.to_radians() * 0.5;
        let mut b = FloatingBody::new(
            [1.0, 0.5, 0.3],
            300.0,
            [0.0, 0.0, 0.0],
            [a.sin(), 0.0, 0.0, a.cos()],
            1.0 / 120.0,
        )
        .unwrap();
        b.set_centre_of_mass([0.0, com_y, 0.0]).unwrap();
        let mut lowest = f64::MAX;
        for _ in 0..(120 * 60) {
            b.step(&sea, &p).unwrap();
            lowest = lowest.min(b.state.position[1]);
            assert!(b.state.position[1].is_finite());
        }
        assert!(lowest > -1.0, "it sank: {lowest}");
        rotate(b.state.rotation, [0.0, 1.0, 0.0])
    }

    #[test]
    fn released_upside_down_it_rights_itself_if_its_centre_of_mass_is_low() {
        // Centre of mass 0.35 m below the centre, released 170° over: it rolls upright.
        let up = roll_release(-0.35, 170.0);
        eprintln!("centre of mass low, released at 170°: up = {up:?}");
        assert!(up[1] > 0.999, "did not right itself: up = {up:?}");
        // The same box with its centre of mass 0.35 m above the centre: released 10° from
        // upright it capsizes, and floats upside down (its centre of mass low again).
        let up = roll_release(0.35, 10.0);
        eprintln!("centre of mass high, released at 10°: up = {up:?}");
        assert!(up[1] < -0.999, "did not capsize: up = {up:?}");
        // Released upside down with the centre of mass high, it stays upside down.
        let up = roll_release(0.35, 170.0);
        assert!(up[1] < -0.999, "up = {up:?}");
    }

    #[test]
    fn the_centre_of_mass_must_lie_inside_the_box() {
        let mut b = cube(0.0);
        assert!(b.set_centre_of_mass([0.0, 0.3, 0.0]).is_err());
        assert!(b.set_centre_of_mass([f32::NAN, 0.0, 0.0]).is_err());
        let before = b.box_centre();
        b.set_centre_of_mass([0.1, -0.2, 0.05]).unwrap();
        let after = b.box_centre();
        for k in 0..3 {
            assert!((before[k] - after[k]).abs() < 1e-12, "the box moved");
        }
        assert!((b.state.position[1] - (before[1] - 0.2)).abs() < 1e-7);
    }

    #[test]
    fn deterministic_and_independent_of_the_frames() {
        let sea = Calm { h: 0.1 };
        let p = BuoyancyParams::default();
        let run = |fps: u32| {
            let mut b = cube(1.5);
            b.state.angular_velocity = [0.3, 0.1, -0.2];
            for f in 1..=(2 * fps) {
                b.advance_to(f as f64 / fps as f64, &sea, &p).unwrap();
            }
            b.state
        };
        let (a, b, c) = (run(30), run(30), run(60));
        assert_eq!(a, b, "the same run twice");
        assert_eq!(a, c, "30 and 60 fps frames reach the same state at t = 2 s");
    }

    #[test]
    fn bad_bodies_are_errors() {
        assert!(
            FloatingBody::new([0.0, 1.0, 1.0], 1.0, [0.0; 3], [0.0, 0.0, 0.0, 1.0], 0.01).is_err()
        );
        assert!(FloatingBody::new([1.0; 3], -1.0, [0.0; 3], [0.0, 0.0, 0.0, 1.0], 0.01).is_err());
        assert!(FloatingBody::new([1.0; 3], 1.0, [0.0; 3], [0.0; 4], 0.01).is_err());
        assert!(
            FloatingBody::new(
                [1.0; 3],
                1.0,
                [f64::NAN, 0.0, 0.0],
                [0.0, 0.0, 0.0, 1.0],
                0.01
            )
            .is_err()
        );
        assert!(FloatingBody::new([1.0; 3], 1.0, [0.0; 3], [0.0, 0.0, 0.0, 1.0], 0.0).is_err());
    }

    #[test]
    fn on_the_fft_sea_it_heaves_pitches_and_rolls_and_stays_afloat() {
        let mut ocean = crate::Ocean::new(crate::OceanParams {
            size: 64,
            wind_speed: 12.0,
            ..crate::OceanParams::default()
        })
        .unwrap();
        let p = BuoyancyParams::default();
        let mut b = cube(rest());
        let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
        let mut ys = (f64::MAX, f64::MIN);
        for f in 1..=(30 * 20) {
            let t = f as f64 / 30.0;
            let frame = ocean.step(t);
            b.advance_to(t, frame, &p).unwrap();
            if t < 5.0 {
                continue;
            }
            let up = rotate(b.state.rotation, [0.0, 1.0, 0.0]);
            for (k, c) in [up[0], up[2]].into_iter().enumerate() {
                lo[k] = lo[k].min(c);
                hi[k] = hi[k].max(c);
            }
            let y = b.state.position[1];
            ys = (ys.0.min(y), ys.1.max(y));
            let h = frame.height_at(b.state.position[0] as f32, b.state.position[2] as f32) as f64;
            assert!(
                y.is_finite() && (y - h).abs() < 1.0,
                "t = {t}: centre {y}, water {h}"
            );
        }
        // Pitch and roll both swing by more than 2 degrees; it heaves.
        for k in 0..2 {
            assert!(
                hi[k] - lo[k] > 0.07,
                "axis {k}: tilt only in [{}, {}]",
                lo[k],
                hi[k]
            );
        }
        assert!(ys.1 - ys.0 > 0.2, "heave {:?}", ys);
    }
}
