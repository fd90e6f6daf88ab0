//! The bodies that push the water: the scene's floating objects at their kinematic poses (the
//! animation, before they are placed on the water) or, for free dynamic bodies (the dropped
//! crate), their simulated poses, pushing as deep as they sit
//! ([`crate::water::float::wake::PushTrack`]), each a row of Gaussian pressure patches along
//! its footprint's long side.

use super::InteractionSettings;
use super::twin::MAX_PUSHERS;
use crate::scene::Scene;
use glam::{Mat4, Vec3};

/// Where the scene's objects push the water at one time: a world matrix per object and the
/// pressure each pushes with at a patch's centre (`pressure`, per object, m/s²; missing or
/// None: the settings' `strength`; 0 or less: none, a body out of the water).
#[derive(Clone, Debug, Default)]
pub struct Pushing {
    pub worlds: Vec<Mat4>,
    pub pressure: Vec<Option<f32>>,
}

impl Pushing {
    /// Every object at `worlds`, pushing with its full strength (kinematic poses).
    pub fn kinematic(worlds: Vec<Mat4>) -> Pushing {
        Pushing {
            worlds,
            pressure: vec![],
        }
    }
}

/// Patches per object at most.
const PER_OBJECT: usize = 4;

/// The pushers ([x, z, σ, strength], x and z in cells from world `origin` (cell (0, 0)'s
/// centre), σ in cells) of the floating objects in `at` (one matrix and pressure per scene
/// object) whose patches reach an `n`-cell grid; at most [`MAX_PUSHERS`], in scene order.
///
/// An object's footprint (`floating.half_extents`, scaled) of half length a and half width b
/// gives round(a / b) (1..=4) patches of σ = b (at least 1.5 cells), spaced evenly along its
/// long side: a 6 m × 2.2 m boat is three patches 2 m apart, σ = 1.2 m on 0.8 m cells.
pub fn pushers(
    scene: &Scene,
    at: &Pushing,
    s: &InteractionSettings,
    origin: [f32; 2],
    n: f32,
) -> Vec<[f32; 4]> {
    let mut out = vec![];
    for (i, (o, m)) in scene.objects.iter().zip(&at.worlds).enumerate() {
        let Some(f) = &o.floating else { continue };
        let strength = at.pressure.get(i).copied().flatten().unwrap_or(s.strength);
        if strength.is_nan() || strength <= 0.0 {
            continue;
        }
        let (scale, rot, pos) = m.to_scale_rotation_translation();
        let (mut a, mut b) = (
            f.half_extents[0].max(0.01) * scale.x,
            f.half_extents[1].max(0.01) * scale.z,
        );
        let mut axis = rot * Vec3::X;
        if b > a {
            (a, b) = (b, a);
            axis = rot * Vec3::Z;
        }
        let count = ((a / b).round() as usize).clamp(1, PER_OBJECT);
        // σ of half the beam, and at least 1.5 cells: a narrower patch is not resolved (it
        // jitters as it moves) and raises waves shorter than the kernel carries well.
        let sigma = (b / s.cell_size).max(1.5);
        for k in 0..count {
            let along = -a + a / count as f32 * (2 * k + 1) as f32;
            let c = pos + axis * along;
            let x = (c.x - origin[0]) / s.cell_size;
            let z = (c.z - origin[1]) / s.cell_size;
            let reach = 6.0 * sigma;
            if x + reach < 0.0 || z + reach < 0.0 || x - reach > n || z - reach > n {
                continue;
            }
            if out.len() < MAX_PUSHERS {
                out.push([x, z, sigma, strength]);
            }
        }
    }
    out
}
