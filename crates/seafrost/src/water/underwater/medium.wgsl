// The water as a participating medium: extinction, in-scattering and the light's falloff with
// depth, per RGB channel (the CPU twin and the derivation: water/underwater/medium.rs). The
// coefficients are the frame uniform's `water_*` rows, so the surface seen from above and
// `water.underwater` from below use the same water.
#define_import_path seafrost::medium

#import seafrost::scene_common::frame

// The scene has water.
fn has_water() -> bool {
    return frame.water_extinction.w > 0.5;
}

// Where the camera is: 0 clear above the water, 1 below it, 2 at the surface (the waterline
// crosses the screen: decide per pixel).
fn camera_side() -> i32 {
    return i32(frame.water_kd.w + 0.5);
}

// Light entering the water: sky ambient plus a quarter of the sun × its elevation (as the
// surface's deep colour).
fn surface_light() -> vec3f {
    let sun_on = select(0.0, 1.0, frame.sun_dir.w > 0.0);
    return frame.ambient_up.rgb * frame.sun_color.w
        + frame.sun_color.rgb * max(frame.sun_dir.y, 0.0) * 0.25 * sun_on;
}

fn medium_transmittance(s: f32) -> vec3f {
    return exp(-frame.water_extinction.rgb * s);
}

// In-scatter along s metres from d0 below the surface, going down dy per metre, lit by e0.
fn medium_inscatter(e0: vec3f, d0: f32, dy: f32, s: f32) -> vec3f {
    let c = frame.water_extinction.rgb;
    let kd = frame.water_kd.rgb;
    let k = c + kd * dy;
    let small = abs(k) < vec3f(1e-4);
    let ks = select(k, vec3f(1.0), small);
    let integral = select((vec3f(1.0) - exp(-ks * s)) / ks, vec3f(s), small);
    return c * exp(-kd * max(d0, 0.0)) * integral * frame.water_inscatter.rgb * e0;
}

// What a ray sees through s metres of water: l0 attenuated, plus the in-scatter.
fn medium_apply(l0: vec3f, e0: vec3f, d0: f32, dy: f32, s: f32) -> vec3f {
    return l0 * medium_transmittance(s) + medium_inscatter(e0, d0, dy, s);
}
