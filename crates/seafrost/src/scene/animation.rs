//! Animated transforms: object motions, the camera path, and skeletal animation.
//!
//! All of it is a pure function of scene time, so that any frame can be rendered on its own
//! (offline sequences, motion-blur reference sub-frames) and the previous frame's transforms
//! are simply the same functions evaluated at `t − dt`.

use super::{CameraPose, ChannelValues, Skin, Transform};
use glam::{Mat4, Quat, Vec3};

/// How an object (or light) moves over time, applied on top of its rest transform.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Animation {
    #[default]
    None,
    /// Spin about `axis` (object space, through the object's origin) at `speed` rad/s.
    Spin { axis: Vec3, speed: f32 },
    /// Swing about `axis` as angle = amplitude·sin(2πt/period + phase).
    Swing {
        axis: Vec3,
        amplitude: f32,
        period: f32,
        phase: f32,
    },
    /// Bob up and down: y += amplitude·sin(2πt/period + phase).
    Bob {
        amplitude: f32,
        period: f32,
        phase: f32,
    },
    /// Move through world-space offsets (added to the rest translation) along a closed
    /// Catmull-Rom loop of `duration` seconds, facing the direction of travel if `face`.
    Path {
        points: Vec<Vec3>,
        duration: f32,
        face: bool,
    },
}

impl Animation {
    /// The animated matrix: `rest` with this motion applied at time `t`.
    pub fn apply(&self, rest: Mat4, t: f32) -> Mat4 {
        match self {
            Animation::None => rest,
            Animation::Spin { axis, speed } => {
                rest * Mat4::from_quat(Quat::from_axis_angle(axis.normalize_or(Vec3::Y), speed * t))
            }
            Animation::Swing {
                axis,
                amplitude,
                period,
                phase,
            } => {
                let a = amplitude * (std::f32::consts::TAU * t / period.max(1e-3) + phase).sin();
                rest * Mat4::from_quat(Quat::from_axis_angle(axis.normalize_or(Vec3::Y), a))
            }
            Animation::Bob {
                amplitude,
                period,
                phase,
            } => {
                let y = amplitude * (std::f32::consts::TAU * t / period.max(1e-3) + phase).sin();
                Mat4::from_translation(Vec3::Y * y) * rest
            }
            Animation::Path {
                points,
                duration,
                face,
            } => {
                if points.is_empty() {
                    return rest;
                }
                let u = (t / duration.max(1e-3)).rem_euclid(1.0);
                let p = catmull_rom_loop(points, u);
                let mut m = Mat4::from_translation(p) * rest;
                if *face && points.len() > 1 {
                    let d = catmull_rom_loop(points, u + 1e-3) - p;
                    let d = Vec3::new(d.x, 0.0, d.z);
                    if d.length_squared() > 1e-12 {
                        let yaw = d.x.atan2(d.z);
                        let (s, r, tr) = rest.to_scale_rotation_translation();
                        m = Mat4::from_translation(tr + p)
                            * Mat4::from_quat(Quat::from_rotation_y(yaw) * r)
                            * Mat4::from_scale(s);
                    }
                }
                m
            }
        }
    }
}

/// A point on the closed uniform Catmull-Rom loop through `pts`, `u` in [0, 1).
pub fn catmull_rom_loop(pts: &[Vec3], u: f32) -> Vec3 {
    let n = pts.len();
    if n == 1 {
        return pts[0];
    }
    let f = u.rem_euclid(1.0) * n as f32;
    let i = (f.floor() as usize) % n;
    let s = f - f.floor();
    let p0 = pts[(i + n - 1) % n];
    let p1 = pts[i];
    let p2 = pts[(i + 1) % n];
    let p3 = pts[(i + 2) % n];
    let s2 = s * s;
    let s3 = s2 * s;
    0.5 * ((2.0 * p1)
        + (-p0 + p2) * s
        + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * s2
        + (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * s3)
}

/// One key of a camera path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraKey {
    pub position: Vec3,
    pub target: Vec3,
}

/// A looping camera flight: a closed Catmull-Rom spline through the keys' positions and
/// another through their targets, traversed in `duration` seconds.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraPath {
    pub keys: Vec<CameraKey>,
    pub duration: f32,
}

impl CameraPath {
    /// A camera that does not move.
    pub fn fixed(position: Vec3, target: Vec3) -> Self {
        CameraPath {
            keys: vec![CameraKey { position, target }],
            duration: 1.0,
        }
    }

    pub fn eval(&self, t: f32) -> CameraPose {
        if self.keys.is_empty() {
            return CameraPose {
                position: Vec3::new(0.0, 2.0, 10.0),
                target: Vec3::ZERO,
                roll: 0.0,
            };
        }
        let u = (t / self.duration.max(1e-3)).rem_euclid(1.0);
        let pos: Vec<Vec3> = self.keys.iter().map(|k| k.position).collect();
        let tgt: Vec<Vec3> = self.keys.iter().map(|k| k.target).collect();
        CameraPose {
            position: catmull_rom_loop(&pos, u),
            target: catmull_rom_loop(&tgt, u),
            roll: 0.0,
        }
    }
}

fn sample<T: Copy>(
    times: &[f32],
    values: &[T],
    t: f32,
    lerp: impl Fn(T, T, f32) -> T,
) -> Option<T> {
    if times.is_empty() || values.len() < times.len() {
        return None;
    }
    if t <= times[0] {
        return Some(values[0]);
    }
    let last = times.len() - 1;
    if t >= times[last] {
        return Some(values[last]);
    }
    let i = times
        .partition_point(|&k| k <= t)
        .saturating_sub(1)
        .min(last - 1);
    let span = (times[i + 1] - times[i]).max(1e-9);
    Some(lerp(values[i], values[i + 1], (t - times[i]) / span))
}

/// Joint matrices `global(joint) · inverse_bind(joint)` of `skin` at time `t` (looping).
/// These map bind-pose object-space positions to animated object-space positions.
pub fn skin_matrices(skin: &Skin, t: f32) -> Vec<Mat4> {
    let mut local: Vec<Transform> = skin.joints.iter().map(|j| j.rest).collect();
    if let Some(anim) = &skin.animation {
        let tt = if anim.duration > 0.0 {
            t.rem_euclid(anim.duration)
        } else {
            0.0
        };
        for ch in &anim.channels {
            let Some(l) = local.get_mut(ch.joint) else {
                continue;
            };
            match &ch.values {
                ChannelValues::Translation(v) => {
                    if let Some(x) = sample(&ch.times, v, tt, |a, b, s| a.lerp(b, s)) {
                        l.translation = x;
                    }
                }
                ChannelValues::Rotation(v) => {
                    if let Some(x) = sample(&ch.times, v, tt, |a, b, s| a.slerp(b, s)) {
                        l.rotation = x.normalize();
                    }
                }
                ChannelValues::Scale(v) => {
                    if let Some(x) = sample(&ch.times, v, tt, |a, b, s| a.lerp(b, s)) {
                        l.scale = x;
                    }
                }
            }
        }
    }
    let mut global = vec![Mat4::IDENTITY; skin.joints.len()];
    for (i, j) in skin.joints.iter().enumerate() {
        let m = local[i].matrix();
        // Parents come before children (validated at import); fall back to root otherwise.
        global[i] = match j.parent {
            Some(p) if p < i => global[p] * m,
            _ => m,
        };
    }
    global
        .iter()
        .zip(&skin.joints)
        .map(|(g, j)| *g * j.inverse_bind)
        .collect()
}

/// Approximate STEP interpolation with linear keys: hold each value until 1 ms before the
/// next key.
pub(crate) fn step_keys(
    times: Vec<f32>,
    values: super::ChannelValues,
) -> (Vec<f32>, super::ChannelValues) {
    fn dup<T: Copy>(times: &[f32], v: &[T]) -> (Vec<f32>, Vec<T>) {
        let mut t2 = vec![];
        let mut v2 = vec![];
        for i in 0..times.len() {
            t2.push(times[i]);
            v2.push(v[i]);
            if i + 1 < times.len() {
                let hold = (times[i + 1] - 1e-3).max(times[i]);
                t2.push(hold);
                v2.push(v[i]);
            }
        }
        (t2, v2)
    }
    match values {
        super::ChannelValues::Translation(v) => {
            let (t, v) = dup(&times, &v);
            (t, super::ChannelValues::Translation(v))
        }
        super::ChannelValues::Rotation(v) => {
            let (t, v) = dup(&times, &v);
            (t, super::ChannelValues::Rotation(v))
        }
        super::ChannelValues::Scale(v) => {
            let (t, v) = dup(&times, &v);
            (t, super::ChannelValues::Scale(v))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn catmull_rom_passes_through_points() {
        let pts = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 0.0, 1.0), Vec3::Z];
        for (i, p) in pts.iter().enumerate() {
            let q = catmull_rom_loop(&pts, i as f32 / 4.0);
            assert!((q - *p).length() < 1e-5, "{q} vs {p}");
        }
    }

    #[test]
    fn spin_is_periodic() {
        let a = Animation::Spin {
            axis: Vec3::Y,
            speed: std::f32::consts::TAU,
        };
        let m0 = a.apply(Mat4::IDENTITY, 0.25);
        let m1 = a.apply(Mat4::IDENTITY, 1.25);
        assert!(m0.abs_diff_eq(m1, 1e-4));
    }
}
