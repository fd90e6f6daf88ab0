//! Range checks and conversions of the description's parts (transforms, animations, frost,
//! floating, looks), with errors that carry the dotted path of the bad value.

use super::*;
use crate::scene::procedural;
use crate::scene::{Animation, Transform};
use glam::{Quat, Vec3};
use std::collections::HashMap;
use std::path::Path;

pub(super) fn grade(
    g: &Option<GradeDesc>,
    assets: &Assets,
) -> Result<Option<crate::post::grade::LookSchedule>, DescError> {
    use crate::post::grade::{Look, LookSchedule};
    let Some(g) = g else { return Ok(None) };
    let msg = |e: crate::post::grade::GradeError| e.to_string();
    let embedded = |p: &Path| -> Result<&'static str, String> {
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        embedded_look(name).ok_or_else(|| {
            format!(
                "'{}' is not one of the built-in looks (day-cycle, day, night, sunset, crysis)",
                p.display()
            )
        })
    };
    match (&g.looks, &g.look) {
        (Some(p), None) => match assets {
            Assets::Dir(d) => LookSchedule::load_in(
                &d.resolve(&p.to_string_lossy())
                    .map_err(|m| derr("grade.looks", m))?,
                d,
            )
            .map(Some)
            .map_err(|e| derr("grade.looks", msg(e))),
            Assets::Embedded => {
                let src = embedded(p).map_err(|m| derr("grade.looks", m))?;
                let load = |f: &Path| -> Result<Look, crate::post::grade::GradeError> {
                    let s = embedded(f).map_err(|m| crate::post::grade::GradeError::Look {
                        file: None,
                        line: None,
                        column: None,
                        message: m,
                    })?;
                    Look::from_toml_str(s, Path::new("."))
                };
                let here = crate::limits::AssetDir::new(Path::new("."), Default::default());
                LookSchedule::from_toml_str_with(src, &here, &load)
                    .map(Some)
                    .map_err(|e| derr("grade.looks", msg(e)))
            }
        },
        (None, Some(p)) => {
            let look = match assets {
                Assets::Dir(d) => Look::load_in(
                    &d.resolve(&p.to_string_lossy())
                        .map_err(|m| derr("grade.look", m))?,
                    d,
                ),
                Assets::Embedded => Look::from_toml_str(
                    embedded(p).map_err(|m| derr("grade.look", m))?,
                    Path::new("."),
                ),
            };
            look.map(|l| Some(LookSchedule::constant(l)))
                .map_err(|e| derr("grade.look", msg(e)))
        }
        _ => Err(derr(
            "grade",
            "give exactly one of `looks` (a schedule by hour) or `look` (one look)",
        )),
    }
}

pub(super) fn floating(
    p: &str,
    f: &Option<FloatingDesc>,
) -> Result<Option<crate::scene::Floating>, DescError> {
    let Some(fd) = f else { return Ok(None) };
    let fp = format!("{p}.floating");
    if fd.mode == FloatMode::Dynamic {
        return super::buoyant::dynamic(&fp, fd).map(Some);
    }
    super::buoyant::kinematic_only(&fp, fd)?;
    let [hx, hz] = match fd.half_extents[..] {
        [x, z] => [x, z],
        _ => {
            return Err(derr(
                format!("{fp}.half_extents"),
                format!(
                    "half_extents of a kinematic float are [x, z], not {} values",
                    fd.half_extents.len()
                ),
            ));
        }
    };
    for v in [hx, hz] {
        if !(v.is_finite() && v > 0.0 && v <= 1e4) {
            return Err(derr(
                format!("{fp}.half_extents"),
                format!("half_extents must be in (0, 10000], not {v}"),
            ));
        }
    }
    let (draft, tilt) = (fd.draft.unwrap_or(0.0), fd.tilt.unwrap_or(1.0));
    in_range(&fp, "draft", draft, -100.0, 100.0)?;
    in_range(&fp, "tilt", tilt, 0.0, 1.0)?;
    Ok(Some(crate::scene::Floating {
        half_extents: [hx, hz],
        draft,
        tilt,
        dynamic: None,
    }))
}

pub(super) fn frost(p: &str, f: &Option<FrostDesc>) -> Result<crate::frozen::Frost, DescError> {
    let Some(fd) = f else {
        return Ok(crate::frozen::Frost::default());
    };
    let fp = format!("{p}.frost");
    let frost = crate::frozen::Frost {
        amount: fd.amount,
        snow_space: fd.snow_space,
        schedule: fd
            .schedule
            .as_ref()
            .map(|sd| crate::frozen::FreezeSchedule {
                mode: sd.mode,
                start: sd.start,
                duration: sd.duration,
                hold: sd.hold,
            }),
    };
    by_schema(&fp, &frost)?;
    if let Some(s) = &frost.schedule {
        by_schema(&format!("{fp}.schedule"), s)?;
    }
    Ok(frost)
}

/// Range-check `s` by its schema ([`crate::schema`]) at the dotted path `path` of the scene
/// file (`sun`, `objects.3.frost`); the error's path is the offending key's, so it is located.
pub(super) fn by_schema<S: crate::schema::Settings>(path: &str, s: &S) -> Result<(), DescError> {
    crate::schema::check_at(s, path).map_err(|msg| {
        let key = msg.split_whitespace().next().unwrap_or(path).to_string();
        derr(key, msg)
    })
}

/// A position: finite, and within [`crate::limits::MAX_COORDINATE`] of the origin.
pub(super) fn coordinate(path: &str, name: &str, v: &[f32]) -> Result<(), DescError> {
    finite(path, name, v)?;
    let max = crate::limits::MAX_COORDINATE;
    if v.iter().all(|x| x.abs() <= max) {
        Ok(())
    } else {
        Err(derr(
            format!("{path}.{name}"),
            format!("{name} {v:?} must be within ±{max} m of the origin"),
        ))
    }
}

pub(super) fn finite(path: &str, name: &str, v: &[f32]) -> Result<(), DescError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(derr(
            format!("{path}.{name}"),
            format!("{name} must be finite"),
        ))
    }
}

pub(super) fn in_range(path: &str, name: &str, v: f32, lo: f32, hi: f32) -> Result<(), DescError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(derr(
            format!("{path}.{name}"),
            format!("{name} = {v} is out of range [{lo}, {hi}]"),
        ))
    }
}

pub(super) fn positive(path: &str, name: &str, v: f32) -> Result<(), DescError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(derr(
            format!("{path}.{name}"),
            format!("{name} = {v} must be > 0"),
        ))
    }
}

pub(super) fn count_range(
    path: &str,
    name: &str,
    v: u32,
    lo: u32,
    hi: u32,
) -> Result<(), DescError> {
    if (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(derr(
            format!("{path}.{name}"),
            format!("{name} = {v} must be in {lo}..={hi}"),
        ))
    }
}

/// Levenshtein distance, for "did you mean" hints.
pub(super) fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + (ca != *cb) as usize)
                .min(prev[j + 1] + 1)
                .min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// Names of one kind of entry, for resolving [`Ref`]s.
pub(super) struct Names {
    pub(super) kind: &'static str,
    pub(super) map: HashMap<String, usize>,
    pub(super) count: usize,
}

impl Names {
    pub(super) fn new(kind: &'static str) -> Names {
        Names {
            kind,
            map: HashMap::new(),
            count: 0,
        }
    }
    pub(super) fn add(&mut self, name: &str, index: usize, path: &str) -> Result<(), DescError> {
        if !name.is_empty() && self.map.insert(name.to_string(), index).is_some() {
            return Err(derr(
                format!("{path}.name"),
                format!("there is already a {} named '{name}'", self.kind),
            ));
        }
        self.count = self.count.max(index + 1);
        Ok(())
    }
    pub(super) fn resolve(&self, r: &Ref, path: &str) -> Result<usize, DescError> {
        match r {
            Ref::Index(i) if *i < self.count => Ok(*i),
            Ref::Index(i) => Err(derr(
                path,
                format!(
                    "{} index {i} is out of range (there are {})",
                    self.kind, self.count
                ),
            )),
            Ref::Name(n) => self.map.get(n).copied().ok_or_else(|| {
                let hint = self
                    .map
                    .keys()
                    .map(|k| (edit_distance(k, n), k))
                    .filter(|(d, _)| *d <= 3.max(n.len() / 3))
                    .min()
                    .map(|(_, k)| format!("; did you mean '{k}'?"))
                    .unwrap_or_default();
                derr(path, format!("no {} named '{n}'{hint}", self.kind))
            }),
        }
    }
}

pub(super) fn rotation(
    path: &str,
    euler: &Option<[f32; 3]>,
    quat: &Option<[f32; 4]>,
) -> Result<Quat, DescError> {
    match (euler, quat) {
        (Some(_), Some(_)) => Err(derr(
            format!("{path}.rotation"),
            "give rotation_deg or rotation, not both",
        )),
        (Some(e), None) => {
            finite(path, "rotation_deg", e)?;
            Ok(procedural::euler_quat(Vec3::from(*e)))
        }
        (None, Some(q)) => {
            finite(path, "rotation", q)?;
            let q = Quat::from_array(*q);
            if q.length() < 1e-6 {
                return Err(derr(
                    format!("{path}.rotation"),
                    "rotation quaternion must not be zero",
                ));
            }
            Ok(q.normalize())
        }
        (None, None) => Ok(Quat::IDENTITY),
    }
}

pub(super) fn transform(
    path: &str,
    t: &[f32; 3],
    e: &Option<[f32; 3]>,
    q: &Option<[f32; 4]>,
    s: &Scale,
) -> Result<Transform, DescError> {
    coordinate(path, "translation", t)?;
    let scale = s.vec();
    let max = crate::limits::MAX_SCALE;
    if !scale.is_finite()
        || scale.cmplt(Vec3::splat(1.0 / max)).any()
        || scale.cmpgt(Vec3::splat(max)).any()
    {
        return Err(derr(
            format!("{path}.scale"),
            format!("scale {scale} must be in [{}, {max}]", 1.0 / max),
        ));
    }
    Ok(Transform {
        translation: Vec3::from(*t),
        rotation: rotation(path, e, q)?,
        scale,
    })
}

pub(super) fn animation(path: &str, a: &Option<AnimDesc>) -> Result<Animation, DescError> {
    let p = format!("{path}.animation");
    let axis = |v: &[f32; 3]| -> Result<Vec3, DescError> {
        finite(&p, "axis", v)?;
        let a = Vec3::from(*v);
        if a.length() < 1e-6 {
            return Err(derr(format!("{p}.axis"), "axis must not be zero"));
        }
        Ok(a.normalize())
    };
    Ok(match a {
        None => Animation::None,
        Some(AnimDesc::Spin {
            axis: ax,
            speed_deg,
        }) => {
            in_range(&p, "speed_deg", *speed_deg, -1e5, 1e5)?;
            Animation::Spin {
                axis: axis(ax)?,
                speed: speed_deg.to_radians(),
            }
        }
        Some(AnimDesc::Swing {
            axis: ax,
            amplitude_deg,
            period,
            phase_deg,
        }) => {
            in_range(&p, "amplitude_deg", *amplitude_deg, -360.0, 360.0)?;
            positive(&p, "period", *period)?;
            in_range(&p, "phase_deg", *phase_deg, -1e5, 1e5)?;
            Animation::Swing {
                axis: axis(ax)?,
                amplitude: amplitude_deg.to_radians(),
                period: *period,
                phase: phase_deg.to_radians(),
            }
        }
        Some(AnimDesc::Bob {
            amplitude,
            period,
            phase_deg,
        }) => {
            in_range(&p, "amplitude", *amplitude, -1e4, 1e4)?;
            positive(&p, "period", *period)?;
            in_range(&p, "phase_deg", *phase_deg, -1e5, 1e5)?;
            Animation::Bob {
                amplitude: *amplitude,
                period: *period,
                phase: phase_deg.to_radians(),
            }
        }
        Some(AnimDesc::Path {
            points,
            duration,
            face,
        }) => {
            if points.len() < 2 {
                return Err(derr(
                    format!("{p}.points"),
                    "a path needs at least 2 points",
                ));
            }
            for (i, q) in points.iter().enumerate() {
                coordinate(&format!("{p}.points"), &i.to_string(), q)?;
            }
            positive(&p, "duration", *duration)?;
            Animation::Path {
                points: points.iter().map(|q| Vec3::from(*q)).collect(),
                duration: *duration,
                face: *face,
            }
        }
    })
}

pub(super) fn color(path: &str, name: &str, c: &[f32], max: f32) -> Result<(), DescError> {
    for (i, v) in c.iter().enumerate() {
        if !(v.is_finite() && *v >= 0.0 && *v <= max) {
            return Err(derr(
                format!("{path}.{name}"),
                format!("{name}[{i}] = {v} must be in [0, {max}]"),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edit_distance_works() {
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "ab"), 2);
    }
}
