//! The CPU ocean and its physics queries from a plain program, with no GPU: a buoy that rides
//! the waves under its buoyancy (Archimedes on the water plane fitted under it, plus a little
//! damping), and a boat posed on the plane that best fits its hull's footprint — the way
//! Crysis let physics "sample the best water plane fitting the object". Prints a table.
//!
//! ```sh
//! cargo run --release -p seafrost-ocean --example buoy_and_boat [-- SECONDS]
//! ```
//!
//! `tests/ocean/examples.rs` runs [`simulate`] and checks that everything is finite and moves.

use seafrost_ocean::{
    Body, BuoyancyParams, Footprint, Ocean, OceanError, OceanParams, Shape, WaterSurface,
};

/// The buoy: a sphere of 0.5 m radius that floats half under (its mass is half the water it
/// would displace fully).
const BUOY_RADIUS: f32 = 0.5;
const BUOY_AT: [f32; 2] = [10.0, 4.0];
/// The boat's hull footprint: 6 m × 2 m, its bow toward +x turned by `BOAT_YAW`, and how far
/// its deck stands above the water plane.
const BOAT_AT: [f32; 2] = [-8.0, -3.0];
const BOAT_HALF: [f32; 2] = [3.0, 1.0];
const BOAT_YAW: f32 = 0.4;
const BOAT_FREEBOARD: f32 = 0.6;

/// One line of the table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    /// Time, s.
    pub t: f64,
    /// The water height under the buoy's centre, m.
    pub water: f32,
    /// The buoy's centre height and vertical speed (m, m/s).
    pub buoy_y: f32,
    pub buoy_vy: f32,
    /// The buoy's submerged volume, m³.
    pub submerged: f32,
    /// The boat's deck height (m), pitch about its beam and roll about its keel (degrees,
    /// bow up and starboard down positive).
    pub boat_y: f32,
    pub pitch_deg: f32,
    pub roll_deg: f32,
}

/// Run `seconds` of simulation at `hz` physics steps per second (the ocean is stepped to each
/// time too), one [`Row`] per step.
pub fn simulate(seconds: f64, hz: f64) -> Result<Vec<Row>, OceanError> {
    let mut ocean = Ocean::new(OceanParams {
        seed: 7,
        wind_speed: 12.0,
        ..OceanParams::default()
    })?;
    let water = BuoyancyParams::default();
    let volume = 4.0 / 3.0 * std::f32::consts::PI * BUOY_RADIUS.powi(3);
    let mass = 0.5 * volume * water.water_density;
    // Linear damping of the heave (the water's drag and wave radiation, which the buoyancy
    // query leaves to the physics engine), kg/s.
    let damping = 0.6 * mass;
    let dt = 1.0 / hz;
    let mut y = ocean.step(0.0).height_at(BUOY_AT[0], BUOY_AT[1]);
    let mut vy = 0.0f32;
    let steps = (seconds * hz).round() as usize;
    let mut rows = Vec::with_capacity(steps + 1);
    for i in 0..=steps {
        let t = i as f64 * dt;
        let frame = ocean.step(t);
        let body = Body {
            shape: Shape::Sphere {
                radius: BUOY_RADIUS,
            },
            center: [BUOY_AT[0], y, BUOY_AT[1]],
            mass,
        };
        let b = frame.buoyancy(&body, &water)?;
        // Semi-implicit Euler: buoyancy and weight (b.force), then damping.
        let a = b.force[1] / mass - damping / mass * vy;
        let hull = Footprint::Rect {
            center: BOAT_AT,
            half_extents: BOAT_HALF,
            yaw: BOAT_YAW,
        };
        let plane = frame.best_fit_plane(&hull)?;
        let (pitch, roll) = pitch_roll(plane.normal, BOAT_YAW);
        rows.push(Row {
            t,
            water: frame.height_at(BUOY_AT[0], BUOY_AT[1]),
            buoy_y: y,
            buoy_vy: vy,
            submerged: b.submerged_volume,
            boat_y: plane.height_at(BOAT_AT[0], BOAT_AT[1]) + BOAT_FREEBOARD,
            pitch_deg: pitch.to_degrees(),
            roll_deg: roll.to_degrees(),
        });
        vy += a * dt as f32;
        y += vy * dt as f32;
    }
    Ok(rows)
}

/// Pitch and roll (radians) of a hull lying on a plane with unit normal `n`, for a hull whose
/// bow points along (cos yaw, sin yaw) in the (x, z) plane.
pub fn pitch_roll(n: [f32; 3], yaw: f32) -> (f32, f32) {
    let (s, c) = yaw.sin_cos();
    // The plane's slope along the keel and across it.
    let along = n[0] * c + n[2] * s;
    let across = -n[0] * s + n[2] * c;
    ((-along).atan2(n[1]), across.atan2(n[1]))
}

/// The table, one row every `every` steps.
pub fn table(rows: &[Row], every: usize) -> String {
    let mut s = String::from(
        "  t (s)  water (m)  buoy y (m)  buoy vy (m/s)  submerged (m³)  boat y (m)  pitch (°)  roll (°)\n",
    );
    for r in rows.iter().step_by(every.max(1)) {
        s.push_str(&format!(
            "{:7.2}  {:9.3}  {:10.3}  {:13.3}  {:14.4}  {:10.3}  {:9.2}  {:8.2}\n",
            r.t, r.water, r.buoy_y, r.buoy_vy, r.submerged, r.boat_y, r.pitch_deg, r.roll_deg
        ));
    }
    s
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let seconds: f64 = match std::env::args().nth(1) {
        Some(a) => a.parse()?,
        None => 6.0,
    };
    // 40 steps a second, a row every quarter of a second.
    let rows = simulate(seconds, 40.0)?;
    print!("{}", table(&rows, 10));
    Ok(())
}
