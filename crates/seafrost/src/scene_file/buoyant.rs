//! Checks of a dynamic floating object's keys (`floating = { mode = "dynamic", ... }`), each
//! error carrying the dotted path of the bad value (located to its line and column by
//! [`super::locate`]).

use super::{DescError, FloatingDesc, derr};
use crate::scene::{Buoyant, Floating, Follow};

/// The keys only a dynamic float takes, when they are given to a kinematic one.
pub(super) fn kinematic_only(fp: &str, fd: &FloatingDesc) -> Result<(), DescError> {
    let given = [
        ("mass", fd.mass.is_some()),
        ("centre", fd.centre.is_some()),
        ("centre_of_mass", fd.centre_of_mass.is_some()),
        ("drag", fd.drag.is_some()),
        ("follow", fd.follow.is_some()),
        ("release", fd.release.is_some()),
    ];
    match given.iter().find(|(_, g)| *g) {
        Some((k, _)) => Err(derr(
            format!("{fp}.{k}"),
            format!("`{k}` needs `mode = \"dynamic\"` (this float is kinematic)"),
        )),
        None => Ok(()),
    }
}

fn finite_in(fp: &str, key: &str, v: f32, lo: f32, hi: f32, what: &str) -> Result<(), DescError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(derr(format!("{fp}.{key}"), format!("{key} = {v}: {what}")))
    }
}

/// A dynamic float: a buoyant box that can float (its mass below its displacement), with its
/// centre of mass inside it.
pub(super) fn dynamic(fp: &str, fd: &FloatingDesc) -> Result<Floating, DescError> {
    for k in ["draft", "tilt"] {
        let given = if k == "draft" {
            fd.draft.is_some()
        } else {
            fd.tilt.is_some()
        };
        if given {
            return Err(derr(
                format!("{fp}.{k}"),
                format!("`{k}` is for kinematic floats: a dynamic one finds its own"),
            ));
        }
    }
    let he = match fd.half_extents[..] {
        [x, y, z] => [x, y, z],
        _ => {
            return Err(derr(
                format!("{fp}.half_extents"),
                format!(
                    "half_extents of a dynamic float are the box's [x, y, z], not {} values",
                    fd.half_extents.len()
                ),
            ));
        }
    };
    for v in he {
        finite_in(
            fp,
            "half_extents",
            v,
            1e-3,
            1e3,
            "must be in [0.001, 1000] m",
        )?;
    }
    let Some(mass) = fd.mass else {
        return Err(derr(
            format!("{fp}.mode"),
            "a dynamic float needs `mass` (kg)",
        ));
    };
    let displacement = crate::scene::buoyant::WATER_DENSITY * 8.0 * he[0] * he[1] * he[2];
    if !(mass.is_finite() && mass > 0.0) {
        return Err(derr(
            format!("{fp}.mass"),
            format!("mass = {mass} must be finite and > 0 kg"),
        ));
    }
    if mass >= displacement {
        return Err(derr(
            format!("{fp}.mass"),
            format!(
                "mass = {mass} kg would sink: the box displaces at most {displacement:.1} kg of water"
            ),
        ));
    }
    let centre = fd.centre.unwrap_or([0.0; 3]);
    for v in centre {
        finite_in(fp, "centre", v, -1e4, 1e4, "must be finite, within 10 km")?;
    }
    let com = fd.centre_of_mass.unwrap_or([0.0; 3]);
    for (v, h) in com.iter().zip(he) {
        if !(v.is_finite() && v.abs() < h) {
            return Err(derr(
                format!("{fp}.centre_of_mass"),
                format!("centre_of_mass {com:?} must lie inside the box (|c| < {he:?})"),
            ));
        }
    }
    let d = fd.drag.unwrap_or(super::DragDesc {
        linear: seafrost_ocean::Drag::default().linear,
        quadratic: seafrost_ocean::Drag::default().quadratic,
        angular: seafrost_ocean::Drag::default().angular,
    });
    for (k, v) in [
        ("linear", d.linear),
        ("quadratic", d.quadratic),
        ("angular", d.angular),
    ] {
        finite_in(
            &format!("{fp}.drag"),
            k,
            v,
            0.0,
            100.0,
            "must be in [0, 100]",
        )?;
    }
    let follow = fd.follow.unwrap_or_default();
    if fd.release.is_some() && follow != Follow::Free {
        return Err(derr(
            format!("{fp}.release"),
            "`release` is for `follow = \"free\"` bodies",
        ));
    }
    let release = fd.release.unwrap_or(0.0);
    finite_in(fp, "release", release, 0.0, 1e6, "must be in [0, 1e6] s")?;
    let b = Buoyant {
        half_extents: he,
        centre,
        centre_of_mass: com,
        mass,
        drag: seafrost_ocean::Drag {
            linear: d.linear,
            quadratic: d.quadratic,
            angular: d.angular,
        },
        follow,
        release,
    };
    Ok(Floating {
        half_extents: [he[0], he[2]],
        draft: b.waterline(),
        tilt: 1.0,
        dynamic: Some(b),
    })
}
