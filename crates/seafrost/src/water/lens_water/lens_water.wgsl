// post.lens_water: water on the camera's lens. After the eye leaves the water, drops and
// streaks run down the lens and refract the HDR image; while it is below, a small animated
// wobble. One full-screen pass from the current HDR colour into the other of the pair. The
// drops' states (positions, radii, fades) come computed in the uniform (`cpu::drop_state`).
// Keep in sync with `water/lens_water/cpu.rs` (the CPU twin, operation for operation) and
// `LensUniform` (water/lens_water/mod.rs).

#import seafrost::common::{FullscreenOut, fullscreen_vertex, bilinear_load}

// Keep in sync with `LensUniform` (water/lens_water/mod.rs).
struct Lens {
    // x, y = image size (pixels), z = aspect (width / height), w = 1 / height
    size: vec4f,
    // x = seconds since the eye left the water (< 0: no drops), y = the drops' fade time
    // (droplet_seconds), z = refraction strength (droplet_amount), w = the draining sheet's
    // duration (s)
    drops: vec4f,
    // x = wobble amplitude (uv; 0 unless the eye is below), y = animation time (s, wrapped),
    // z = number of live drops in `drop_state`, w unused
    wobble: vec4f,
    // Two per live drop: (centre x, y in aspect units, radius, fade), (path x0, path phase,
    // trail length or 0, unused).
    drop_state: array<vec4f, 96>,
    // Per vertical band of the screen (`BANDS` of them, left to right), which drops reach
    // it: bits 0..31 of x and 0..15 of y, by index into `drop_state`.
    bands: array<vec4u, 16>,
};

const BANDS: u32 = 16u;

@group(0) @binding(0) var<uniform> u: Lens;
@group(0) @binding(1) var hdr: texture_2d<f32>;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut {
    return fullscreen_vertex(i);
}

// x of a sliding drop's path at height y: it meanders a little.
fn path_x(x0: f32, y: f32, phase: f32) -> f32 {
    return x0 + 0.006 * sin(y * 31.0 + phase);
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
// the darkening towards the rim and the glint. The drops' states this frame are the
// uniform's (`cpu::drop_state`, computed once per frame on the CPU).
fn drop_field(p: vec2f, amount: f32, aspect: f32, px: f32) -> vec4f {
    var best_h = 0.0;
    var best = vec4f(0.0);
    // the drops that reach this vertical band of the screen: bits of their indices
    let band = u32(clamp(floor(p.x / aspect * f32(BANDS)), 0.0, f32(BANDS - 1u)));
    for (var word = 0u; word < 2u; word = word + 1u) {
        var m = u.bands[band][word];
        while (m != 0u) {
            let i = word * 32u + firstTrailingBit(m);
            m = m & (m - 1u);
            // centre (aspect units), radius, fade
            let a = u.drop_state[2u * i];
            // the path's x0 and phase, the trail's length (0: none)
            let b = u.drop_state[2u * i + 1u];
            let radius = a.z;
            let fade = a.w;
            // outside the box of the head and the trail (whose path strays at most 0.012
            // from the head's x): nothing to do
            let d = p - a.xy;
            let above = max(b.z, 1.25 * radius);
            if (abs(d.x) > radius + 0.012 || d.y > 1.25 * radius || d.y < -above) {
                continue;
            }
            // the head, a little taller than wide
            let q = vec2f(p.x - a.x, (p.y - a.y) * 0.8) / radius;
            let l2 = dot(q, q);
            if (l2 < 1.0) {
                let h = sqrt(1.0 - l2) * fade;
                if (h > best_h) {
                    best_h = h;
                    let l = sqrt(l2);
                    let edge = clamp((1.0 - l) * radius / px, 0.0, 1.0);
                    let o = -q * radius * amount * (0.6 + 1.2 * l2);
                    let rim = 1.0 - 0.5 * smoothstep(0.4, 1.0, l);
                    let gain = rim * (1.0 + 1.5 * glint(q, 1.0 - l2));
                    best = vec4f(edge * fade, o.x / aspect, o.y, gain);
                }
            }
            // a streak's trail, thinning and drying from the top
            let len = b.z;
            if (len > 0.0 && p.y < a.y && p.y > a.y - len) {
                let s = (a.y - p.y) / len;
                let w = radius * 0.4 * (1.0 - 0.7 * s);
                let qx = (p.x - path_x(b.x, p.y, b.y)) / w;
                if (abs(qx) < 1.0) {
                    let f = fade * fade * (1.0 - s);
                    let h = 0.5 * sqrt(1.0 - qx * qx) * f;
                    if (h > best_h) {
                        best_h = h;
                        let edge = clamp((1.0 - abs(qx)) * w / px, 0.0, 1.0);
                        let o = -qx * w * amount * (0.6 + 1.2 * qx * qx);
                        let rim = 1.0 - 0.4 * smoothstep(0.4, 1.0, abs(qx));
                        let gain = rim * (1.0 + 1.5 * glint(vec2f(qx, 0.0), 1.0 - qx * qx));
                        best = vec4f(edge * f, o / aspect, 0.0, gain);
                    }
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
        field = drop_field(p, u.drops.z, aspect, u.size.w);
    }
    let w = wobble(p, time) * amp;
    var color = bilinear_load(hdr, uv + vec2f(w.x / aspect, w.y), size);
    // one exit (lavapipe has crashed on early returns in non-uniform control flow)
    if (field.x > 0.0) {
        let seen = bilinear_load(hdr, uv + field.yz, size) * field.w;
        color = mix(color, seen, field.x);
    }
    return color;
}
