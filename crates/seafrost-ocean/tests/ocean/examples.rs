//! `examples/buoy_and_boat.rs`: the ocean and its physics queries from a plain program. Every
//! value is finite; the buoy heaves with the water and stays afloat; the boat's height, pitch
//! and roll change with the waves under it.

#[path = "../../examples/buoy_and_boat.rs"]
#[allow(dead_code)]
mod example;

fn range(v: impl Iterator<Item = f32>) -> f32 {
    let (lo, hi) = v.fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), x| {
        (lo.min(x), hi.max(x))
    });
    hi - lo
}

#[test]
fn the_buoy_rides_the_waves_and_the_boat_follows_them() {
    let rows = example::simulate(6.0, 30.0).expect("simulate");
    assert_eq!(rows.len(), 181);
    for r in &rows {
        let v = [
            r.water,
            r.buoy_y,
            r.buoy_vy,
            r.submerged,
            r.boat_y,
            r.pitch_deg,
            r.roll_deg,
        ];
        assert!(v.iter().all(|x| x.is_finite()), "{r:?}");
    }
    let full = 4.0 / 3.0 * std::f32::consts::PI * 0.5f32.powi(3);
    // After a second of settling the buoy is afloat: partly under, never sunk or flying.
    for r in rows.iter().filter(|r| r.t >= 1.0) {
        assert!(
            r.submerged > 0.05 * full && r.submerged < 0.95 * full,
            "{r:?}"
        );
        assert!((r.buoy_y - r.water).abs() < 0.5, "{r:?}");
    }
    let heave = range(rows.iter().map(|r| r.buoy_y));
    let water = range(rows.iter().map(|r| r.water));
    assert!(water > 0.1, "the water under the buoy moves {water} m");
    assert!(
        heave > 0.5 * water,
        "the buoy heaves {heave} m on {water} m of waves"
    );
    assert!(range(rows.iter().map(|r| r.boat_y)) > 0.05);
    assert!(range(rows.iter().map(|r| r.pitch_deg)) > 0.2);
    assert!(range(rows.iter().map(|r| r.roll_deg)) > 0.2);
    let table = example::table(&rows, 15);
    assert_eq!(table.lines().count(), 1 + 13, "{table}");
}

/// A hull on a flat plane is level; tilted along its keel it pitches, across it rolls.
#[test]
fn pitch_and_roll_follow_the_plane() {
    let (p, r) = example::pitch_roll([0.0, 1.0, 0.0], 0.7);
    assert!(p.abs() < 1e-6 && r.abs() < 1e-6);
    // Water rising toward +x (normal leaning to −x): a bow along +x points up.
    let a = 0.1f32;
    let (p, r) = example::pitch_roll([-a.sin(), a.cos(), 0.0], 0.0);
    assert!((p - a).abs() < 1e-5 && r.abs() < 1e-6, "{p} {r}");
    let (p, r) = example::pitch_roll([0.0, a.cos(), a.sin()], 0.0);
    assert!(p.abs() < 1e-6 && (r - a).abs() < 1e-5, "{p} {r}");
}
