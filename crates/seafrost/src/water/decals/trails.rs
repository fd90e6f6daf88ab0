//! Foam trails: the wake's foam behind every floating object that moves, laid each frame as
//! water decals along the path it came by (issue 14 part 4, "the wake's foam").
//!
//! A hull stirs the water into a band of foam as wide as its beam that trails behind it,
//! spreads and fades (the turbulent wake, inside the Kelvin wedge that `water.interaction`
//! raises). Each frame the object's kinematic pose (the same one that pushes the wave field,
//! `water::interaction::pushers`) is looked up at [`STEP`]-second intervals back over
//! `trail_seconds`; each stretch between two of those points that the object covered faster
//! than `trail_min_speed` becomes one foam decal: a soft rounded rectangle along the stretch,
//! `1.2 × beam` wide at the hull and widening by [`SPREAD`] m/s as it ages, its strength
//! falling as `(1 − age / trail_seconds)²`. Consecutive stretches meet where each is at half
//! its strength, so the summed trail is even along its length. The trail is a function of
//! the scene's time (no state): it is the same in every frame that shows the same time, and
//! a jump back in time (a looping clip, the viewer's scrubbing) needs no reset.

use super::DecalSettings;
use super::cpu::Placed;
use crate::scene::Scene;
use glam::{Mat4, Vec3};

/// Seconds between the points of a trail's path.
pub const STEP: f32 = 0.4;
/// How fast a trail widens as it ages, metres per second.
pub const SPREAD: f32 = 0.35;
/// Softness of a trail's decals (the fraction of the half size over which they fade).
pub const SOFTNESS: f32 = 0.6;

/// The foam trails at scene time `t` of the floating objects of `scene` posed by `worlds`
/// (their kinematic poses at a time), at most `max`; none when `s.trails` is off.
pub fn trails(
    scene: &Scene,
    worlds: &dyn Fn(f32) -> Vec<Mat4>,
    t: f32,
    s: &DecalSettings,
    max: usize,
) -> Vec<Placed> {
    let mut out = Vec::new();
    let floating: Vec<usize> = (scene.objects.iter().enumerate())
        .filter(|(_, o)| o.floating.is_some())
        .map(|(i, _)| i)
        .collect();
    if !s.trails || floating.is_empty() || s.trail_seconds <= 0.0 || max == 0 {
        return out;
    }
    let steps = (s.trail_seconds / STEP).ceil() as usize;
    let mut prev: Option<Vec<Mat4>> = None;
    for k in 0..=steps {
        let tau = t - k as f32 * STEP;
        if tau < 0.0 {
            break;
        }
        let now = worlds(tau);
        if let Some(newer) = &prev {
            let age = (k as f32 - 0.5) * STEP;
            for &i in &floating {
                let (Some(a), Some(b)) = (newer.get(i), now.get(i)) else {
                    continue;
                };
                let beam = beam(scene, i, a);
                if let Some(p) = stretch(b.w_axis.truncate(), a.w_axis.truncate(), beam, age, s)
                    && out.len() < max
                {
                    out.push(p);
                }
            }
        }
        prev = Some(now);
    }
    out
}

/// The width across the object's footprint (its shorter side), metres.
fn beam(scene: &Scene, i: usize, world: &Mat4) -> f32 {
    let f = scene.objects[i].floating.as_ref().expect("floating");
    let (scale, _, _) = world.to_scale_rotation_translation();
    let (a, b) = (f.half_extents[0] * scale.x, f.half_extents[1] * scale.z);
    2.0 * a.min(b).max(0.05)
}

/// The decal of the stretch the object covered from `from` to `to` (world positions
/// [`STEP`] s apart), `age` s ago; None when it moved slower than `s.trail_min_speed` or the
/// foam has faded.
fn stretch(from: Vec3, to: Vec3, beam: f32, age: f32, s: &DecalSettings) -> Option<Placed> {
    let d = glam::Vec2::new(to.x - from.x, to.z - from.z);
    let len = d.length();
    let speed = len / STEP;
    let min = s.trail_min_speed;
    let by_speed = super::cpu::ease((speed - min) / min.max(0.05));
    let left = (1.0 - age / s.trail_seconds).max(0.0);
    let amount = s.trail_strength * by_speed * left * left;
    if amount <= 1e-3 || len < 1e-4 {
        return None;
    }
    let dir = d / len;
    // The decal's x runs across the path, its z along it; at e = 1 − softness/2 its value is
    // half, where the next stretch's is too.
    let half_len = 0.5 * len / (1.0 - 0.5 * SOFTNESS);
    let half_width = 0.5 * (1.2 * beam + SPREAD * age);
    // (cos, sin) of the turn that takes the decal's z onto `dir`: z' = (−sin, cos)
    let (c, sn) = (dir.y, -dir.x);
    Some(Placed {
        centre_half: [
            0.5 * (from.x + to.x),
            0.5 * (from.z + to.z),
            half_width,
            half_len,
        ],
        turn_amount: [c, sn, amount, SOFTNESS],
        shape: [0.0, 4.0, half_width.hypot(half_len), 0.0],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Floating, Object};
    use crate::water::decals::cpu::value;

    /// One floating object (beam 2 m) at x = 4 m/s · τ along z = 0; a still one at (0, 30).
    fn scene() -> Scene {
        let mut s = Scene::default();
        for _ in 0..2 {
            s.objects.push(Object {
                floating: Some(Floating {
                    half_extents: [3.0, 1.0],
                    draft: 0.0,
                    tilt: 0.0,
                    dynamic: None,
                }),
                ..Default::default()
            });
        }
        s
    }

    fn worlds(tau: f32) -> Vec<Mat4> {
        vec![
            Mat4::from_translation(Vec3::new(4.0 * tau, 0.0, 0.0)),
            Mat4::from_translation(Vec3::new(0.0, 0.0, 30.0)),
        ]
    }

    fn sum(ps: &[Placed], x: f32, z: f32) -> f32 {
        ps.iter().map(|p| value(p, x, z)).sum()
    }

    /// The trail lies behind the moving object only, along its path, even along it (within
    /// 15 % of the age fade between stretches), fading with age, widening behind; the still
    /// object leaves none; switched off there is none.
    #[test]
    fn a_trail_follows_the_moving_object() {
        let s = DecalSettings::default();
        let t = 20.0;
        let ps = trails(&scene(), &worlds, t, &s, 256);
        let steps = (s.trail_seconds / STEP).ceil() as usize;
        // one decal per stretch (the oldest one may have faded below 1e-3), none for the
        // still object
        assert!(
            (steps - 1..=steps).contains(&ps.len()),
            "{} of {steps}",
            ps.len()
        );
        let head = 4.0 * t;
        assert!(sum(&ps, head + 1.5, 0.0) < 1e-3, "nothing ahead");
        assert!(sum(&ps, 0.0, 30.0) == 0.0, "nothing at the still object");
        // along the centreline, against the age fade
        let mut worst = 0.0f32;
        for i in 4..80 {
            let back = i as f32 * 0.25;
            let age = back / 4.0;
            if age > s.trail_seconds - 2.0 * STEP {
                break;
            }
            let left = 1.0 - age / s.trail_seconds;
            let want = s.trail_strength * left * left;
            let got = sum(&ps, head - back, 0.0);
            worst = worst.max((got / want - 1.0).abs());
        }
        eprintln!("trail along its centreline: within {worst:.3} of the age fade");
        assert!(worst < 0.15, "uneven by {worst}");
        // fainter and wider farther back
        let near = sum(&ps, head - 4.0, 0.0);
        let far = sum(&ps, head - 24.0, 0.0);
        assert!(far < near, "{far} {near}");
        let width_at = |x: f32| {
            (0..200)
                .filter(|&j| sum(&ps, x, j as f32 * 0.05 - 5.0) > 0.05 * sum(&ps, x, 0.0))
                .count()
        };
        assert!(width_at(head - 24.0) > width_at(head - 3.0));
        let off = DecalSettings { trails: false, ..s };
        assert!(trails(&scene(), &worlds, t, &off, 256).is_empty());
        // at the start of the clip the trail is as long as the path so far
        assert_eq!(trails(&scene(), &worlds, 1.0, &s, 256).len(), 2);
    }
}
