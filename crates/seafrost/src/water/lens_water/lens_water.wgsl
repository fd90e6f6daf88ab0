// post.lens_water: water on the camera's lens. After the eye leaves the water, drops and
// streaks run down the lens and refract the HDR image; while it is below, a small animated
// wobble. One full-screen pass from the current HDR colour into the other of the pair.
// Keep in sync with `water/lens_water/cpu.rs` (the CPU twin, operation for operation) and
// `LensUniform` (water/lens_water/mod.rs).

#import seafrost::common::{FullscreenOut, fullscreen_vertex, bilinear_load, TAU}

// Keep in sync with `LensUniform` (water/lens_water/mod.rs).
struct Lens {
    // x, y = image size (pixels), z = aspect (width / height), w = 1 / height
    size: vec4f,
    // x = seconds since the eye left the water (< 0: no drops), y = the drops' fade time
    // (droplet_seconds), z = refraction strength (droplet_amount), w = the draining sheet's
    // duration (s)
    drops: vec4f,
    // x = wobble amplitude (uv; 0 unless the eye is below), y = animation time (s, wrapped),
    // z = number of drops, w unused
    wobble: vec4f,
};

@group(0) @binding(0) var<uniform> u: Lens;
@group(0) @binding(1) var hdr: texture_2d<f32>;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut {
    return fullscreen_vertex(i);
}

// lowbias32 (Wellons): a stable integer hash, the same bits on the CPU.
fn hash(v: u32) -> u32 {
    var x = v;
    x = x ^ (x >> 16u);
    x = x * 0x7feb352du;
    x = x ^ (x >> 15u);
    x = x * 0x846ca68bu;
    x = x ^ (x >> 16u);
    return x;
}

// Random number k of drop i in [0, 1), 24 bits.
fn rnd(i: u32, k: u32) -> f32 {
    return f32(hash(i * 8u + k + 0x5eafu) >> 8u) * (1.0 / 16777216.0);
}

// x of drop `i` (seed `r5`) on its path at height y: a drop sliding down meanders a little.
fn path_x(x0: f32, y: f32, r5: f32) -> f32 {
    return x0 + 0.006 * sin(y * 31.0 + r5 * TAU);
}

// The highlight of a light above and to the left on a cap whose normal leans by q
// (z² = 1 − |q|²), in [0, 1].
fn glint(q: vec2f, z2: f32) -> f32 {
    let n = vec3f(q, sqrt(max(z2, 0.0)));
    let l = vec3f(-0.45, -0.6, 0.66);
    let d = max(dot(n, l), 0.0);
    let d2 = d * d;
    let d4 = d2 * d2;
    let d8 = d4 * d4;
    return d8 * d8 * d8;
}

// The drops at one point: (coverage, offset x, offset y, gain), the offset in uv, the gain
// the darkening towards the rim and the glint.
fn drop_field(p: vec2f, t: f32, seconds: f32, amount: f32, aspect: f32, px: f32, count: u32) -> vec4f {
    var best_h = 0.0;
    var best = vec4f(0.0);
    for (var i = 0u; i < count; i = i + 1u) {
        let r0 = rnd(i, 0u);
        let r1 = rnd(i, 1u);
        let r2 = rnd(i, 2u);
        let r3 = rnd(i, 3u);
        let r4 = rnd(i, 4u);
        let r5 = rnd(i, 5u);
        let r6 = rnd(i, 6u);
        let r7 = rnd(i, 7u);
        let life = seconds * (0.55 + 0.45 * r7);
        let fade = 1.0 - smoothstep(0.6 * life, life, t);
        if (fade <= 0.0) {
            continue;
        }
        let streak = r3 < 0.35;
        let x0 = r0 * aspect;
        let y0 = r1 * 1.1 - 0.1;
        var speed = 0.015 * r4;
        var delay = 0.0;
        if (streak) {
            speed = 0.2 + 0.35 * r4;
            delay = r6 * 0.3 * seconds;
        }
        let slid = speed * max(t - delay, 0.0);
        let yh = y0 + slid;
        let radius = (0.014 + 0.04 * r2 * r2) * (0.55 + 0.45 * fade);
        // the head, a little taller than wide
        let c = vec2f(path_x(x0, yh, r5), yh);
        let q = vec2f(p.x - c.x, (p.y - c.y) * 0.8) / radius;
        let l2 = dot(q, q);
        if (l2 < 1.0) {
            let h = sqrt(1.0 - l2) * fade;
            if (h > best_h) {
                best_h = h;
                let l = sqrt(l2);
                let edge = clamp((1.0 - l) * radius / px, 0.0, 1.0);
                let o = -q * radius * amount * (0.6 + 1.2 * l2);
                let gain = (1.0 - 0.5 * smoothstep(0.4, 1.0, l)) * (1.0 + 1.5 * glint(q, 1.0 - l2));
                best = vec4f(edge * fade, o.x / aspect, o.y, gain);
            }
        }
        // the streak's trail, thinning and drying from the top
        let len = min(slid, 0.3);
        if (streak && len > 0.0 && p.y < yh && p.y > yh - len) {
            let s = (yh - p.y) / len;
            let w = radius * 0.4 * (1.0 - 0.7 * s);
            let qx = (p.x - path_x(x0, p.y, r5)) / w;
            if (abs(qx) < 1.0) {
                let f = fade * fade * (1.0 - s);
                let h = 0.5 * sqrt(1.0 - qx * qx) * f;
                if (h > best_h) {
                    best_h = h;
                    let edge = clamp((1.0 - abs(qx)) * w / px, 0.0, 1.0);
                    let o = -qx * w * amount * (0.6 + 1.2 * qx * qx);
                    let gain = (1.0 - 0.4 * smoothstep(0.4, 1.0, abs(qx))) * (1.0 + 1.5 * glint(vec2f(qx, 0.0), 1.0 - qx * qx));
                    best = vec4f(edge * f, o / aspect, 0.0, gain);
                }
            }
        }
    }
    return best;
}

// The wobble's direction field at p (aspect units) and time, each component in [-1, 1].
fn wobble(p: vec2f, time: f32) -> vec2f {
    let a = sin(p.y * 21.0 + time * 1.9) + 0.6 * sin(p.x * 13.0 + p.y * 9.0 - time * 2.7);
    let b = sin(p.x * 17.0 - time * 1.6) + 0.6 * sin(p.y * 27.0 - p.x * 7.0 + time * 2.3);
    return vec2f(a, b) * (1.0 / 1.6);
}

// How much of the water sheet that drains off the lens right after surfacing is still at p:
// its top edge runs down the screen over `film` seconds.
fn sheet(p: vec2f, t: f32, film: f32) -> f32 {
    if (t >= film) {
        return 0.0;
    }
    let k = t / film;
    let top = -0.1 + k * 1.3 + 0.04 * sin(p.x * 9.0 + 1.3) + 0.02 * sin(p.x * 23.0);
    return smoothstep(top - 0.02, top + 0.02, p.y) * (1.0 - k);
}

@fragment
fn fs_lens(in: FullscreenOut) -> @location(0) vec4f {
    let size = vec2i(u.size.xy);
    let uv = in.position.xy / u.size.xy;
    let aspect = u.size.z;
    let p = vec2f(uv.x * aspect, uv.y);
    let time = u.wobble.y;
    let t = u.drops.x;
    var amp = u.wobble.x;
    var field = vec4f(0.0);
    if (t >= 0.0) {
        amp = amp + 0.02 * sheet(p, t, u.drops.w);
        field = drop_field(p, t, u.drops.y, u.drops.z, aspect, u.size.w, u32(u.wobble.z));
    }
    let w = wobble(p, time) * amp;
    let base = bilinear_load(hdr, uv + vec2f(w.x / aspect, w.y), size);
    if (field.x <= 0.0) {
        return base;
    }
    let seen = bilinear_load(hdr, uv + field.yz, size) * field.w;
    return mix(base, seen, field.x);
}
