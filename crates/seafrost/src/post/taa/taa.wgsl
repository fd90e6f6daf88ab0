// Temporal anti-aliasing: the resolve (history reprojected with the dilated velocity, clipped
// to the current 3×3 neighbourhood's variance box in YCoCg, blended) and the sharpening pass.
// Both work on Karis' reversible tonemap of the exposed HDR colour, x / (1 + luma(x)), so a
// glint of luminance 50 weighs like a white pixel. Keep in sync with `post/taa/cpu.rs` (the
// CPU twin) and `TaaUniform` (post/taa/mod.rs).

#import seafrost::common::{FullscreenOut, fullscreen_vertex, luma}

// Keep in sync with `TaaUniform` (post/taa/mod.rs).
struct Taa {
    // x, y = image size (pixels), z = the current frame's weight, w = sharpening
    params: vec4f,
    // x = 1: reset (no history), y = disocclusion threshold (pixels), z = fixed exposure,
    // w = 1: auto exposure (read `exposure_state[0]`, the last adapted multiplier)
    params2: vec4f,
    // x = variance clip width (σ), y, z = this frame's jitter (pixels, x right, y down),
    // w = the reconstruction filter's falloff k (weight exp(−k d²), d in pixels)
    params3: vec4f,
    // Clip space now -> clip space one frame before (the camera's motion, same jitter).
    reproject: mat4x4f,
    // x = the reactive mask's strength (the particles' coverage raises the current frame's
    // weight toward 1), y = the same for the water's coverage, z = the weight added per pixel
    // of motion a frame, w unused
    params4: vec4f,
};

@group(0) @binding(0) var<uniform> u: Taa;
@group(0) @binding(1) var current: texture_2d<f32>;
@group(0) @binding(2) var history: texture_2d<f32>;
@group(0) @binding(3) var depth: texture_2d<f32>; // Depth32Float read as unfilterable float (GL has no textureLoad on depth)
@group(0) @binding(4) var velocity: texture_2d<f32>;
@group(0) @binding(5) var ids: texture_2d<u32>;
@group(0) @binding(6) var prev_velocity: texture_2d<f32>;
@group(0) @binding(7) var<storage, read> exposure_state: array<f32, 4>;
// The water's own screen motion (xy, uv now − before) and coverage (z = 1 where the water is
// seen); zero without water (water.surface's second target).
@group(0) @binding(8) var water_motion: texture_2d<f32>;
// The particles' coverage of each pixel, 1 − Π(1 − α) (particles.draw's second target, r);
// zero without particles: the reactive mask.
@group(0) @binding(9) var coverage: texture_2d<f32>;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut {
    return fullscreen_vertex(i);
}

fn exposure_now() -> f32 {
    var e = u.params2.z;
    if (u.params2.w > 0.5) {
        let a = exposure_state[0];
        // NaN fails both comparisons (the state before the first exposure pass is 0)
        if (a > 0.0 && a < 1e30) {
            e = a;
        }
    }
    return e;
}

fn to_weighted(c: vec3f, e: f32) -> vec3f {
    let x = max(c, vec3f(0.0)) * e;
    return x / (1.0 + luma(x));
}

fn from_weighted(t: vec3f, e: f32) -> vec3f {
    return t / max(1.0 - luma(t), 1e-4) / e;
}

fn rgb_to_ycocg(c: vec3f) -> vec3f {
    return vec3f(
        dot(c, vec3f(0.25, 0.5, 0.25)),
        dot(c, vec3f(0.5, 0.0, -0.5)),
        dot(c, vec3f(-0.25, 0.5, -0.25)),
    );
}

fn ycocg_to_rgb(y: vec3f) -> vec3f {
    let t = y.x - y.z;
    return vec3f(t + y.y, y.x + y.z, t - y.y);
}

// Move `h` toward the box's centre until it is inside (Playdead's clip, not a clamp: the
// colour's hue survives).
fn clip_to_box(h: vec3f, lo: vec3f, hi: vec3f) -> vec3f {
    let c = 0.5 * (hi + lo);
    let ext = 0.5 * (hi - lo) + vec3f(1e-6);
    let v = h - c;
    let a = abs(v / ext);
    let m = max(a.x, max(a.y, a.z));
    if (m > 1.0) {
        return c + v / m;
    }
    return h;
}

// The current frame at the pixel's centre: the 3×3 samples, each taken at its pixel's centre
// moved by the jitter (a sample at pixel q shows the scene at q − jitter), weighted by
// exp(−k d²) of its distance d to this pixel's centre (Karis' fit of Blackman-Harris).
fn reconstruct(n: array<vec3f, 9>, jitter: vec2f, k: f32) -> vec3f {
    var sum = vec3f(0.0);
    var wsum = 0.0;
    for (var i = 0; i < 9; i++) {
        let d = vec2f(f32(i % 3 - 1), f32(i / 3 - 1)) - jitter;
        let w = exp(-k * dot(d, d));
        sum += n[i] * w;
        wsum += w;
    }
    return sum / wsum;
}

// The resolve of one pixel: `n` the 3×3 neighbourhood (weighted YCoCg, n[4] the pixel), `h`
// the reprojected history, `alpha` the current frame's weight, `gamma` the clip width, `c`
// the current frame at the pixel's centre (`reconstruct`).
fn resolve(n: array<vec3f, 9>, h: vec3f, alpha: f32, gamma: f32, c: vec3f) -> vec3f {
    var m1 = vec3f(0.0);
    var m2 = vec3f(0.0);
    var lo = n[0];
    var hi = n[0];
    for (var i = 0; i < 9; i++) {
        let c = n[i];
        m1 += c;
        m2 += c * c;
        lo = min(lo, c);
        hi = max(hi, c);
    }
    let mean = m1 / 9.0;
    let sigma = sqrt(max(m2 / 9.0 - mean * mean, vec3f(0.0)));
    let blo = max(lo, mean - gamma * sigma);
    let bhi = min(hi, mean + gamma * sigma);
    let hc = clip_to_box(h, blo, bhi);
    return mix(hc, c, alpha);
}

// The pixel's screen motion (uv, now − before): the prepass velocity on objects (also under
// the water: what shows there is mostly the object, refracted), the camera's reprojection of
// the depth elsewhere: the sky, and the water over no object, which also moves by the waves'
// own motion (`water_motion`, zero off the water).
fn motion(q: vec2i, d: f32) -> vec2f {
    if (textureLoad(ids, q, 0).x != 0u) {
        return textureLoad(velocity, q, 0).xy;
    }
    let wm = textureLoad(water_motion, q, 0);
    let uv = (vec2f(q) + 0.5) / u.params.xy;
    let ndc = vec4f(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, d, 1.0);
    let pc = u.reproject * ndc;
    if (pc.w <= 1e-6) {
        return vec2f(4.0); // behind the previous camera: no history
    }
    return (ndc.xy - pc.xy / pc.w) * vec2f(0.5, -0.5) + wm.xy;
}

// The history at `uv`, Catmull-Rom over the 4×4 texels around it (a bilinear tap would blur
// the history a little more at every frame of motion); clamped to the edge, negative lobes
// cut at 0. At a texel centre it is that texel exactly.
fn history_catmull_rom(uv: vec2f, size: vec2i) -> vec3f {
    let x = uv * vec2f(size) - 0.5;
    let x1 = floor(x);
    let f = x - x1;
    let f2 = f * f;
    let f3 = f2 * f;
    let w0 = -0.5 * f3 + f2 - 0.5 * f;
    let w1 = 1.5 * f3 - 2.5 * f2 + 1.0;
    let w2 = -1.5 * f3 + 2.0 * f2 + 0.5 * f;
    let w3 = 0.5 * f3 - 0.5 * f2;
    let wx = vec4f(w0.x, w1.x, w2.x, w3.x);
    let wy = vec4f(w0.y, w1.y, w2.y, w3.y);
    let i1 = vec2i(x1);
    let hi = size - 1;
    var sum = vec3f(0.0);
    for (var j = 0; j < 4; j++) {
        var row = vec3f(0.0);
        for (var i = 0; i < 4; i++) {
            let q = clamp(i1 + vec2i(i - 1, j - 1), vec2i(0), hi);
            row += textureLoad(history, q, 0).rgb * wx[i];
        }
        sum += row * wy[j];
    }
    return max(sum, vec3f(0.0));
}

struct ResolveOut {
    @location(0) history: vec4f,
    @location(1) velocity: vec2f,
};

@fragment
fn fs_resolve(in: FullscreenOut) -> ResolveOut {
    let sizef = u.params.xy;
    let size = vec2i(sizef);
    let hi = size - 1;
    let p = vec2i(in.position.xy);
    let e = exposure_now();
    var n: array<vec3f, 9>;
    var nearest = -1.0;
    var np = p;
    for (var j = 0; j < 9; j++) {
        let q = clamp(p + vec2i(j % 3 - 1, j / 3 - 1), vec2i(0), hi);
        n[j] = rgb_to_ycocg(to_weighted(textureLoad(current, q, 0).rgb, e));
        let d = textureLoad(depth, q, 0).x;
        // reversed z: the largest depth is the nearest surface (velocity dilation)
        if (d > nearest) {
            nearest = d;
            np = q;
        }
    }
    let v = motion(np, nearest);
    let uv = (vec2f(p) + 0.5) / sizef;
    let huv = uv - v;
    var alpha = u.params.z;
    let c = reconstruct(n, u.params3.yz, u.params3.w);
    var h = c;
    let inside = all(huv >= vec2f(0.0)) && all(huv <= vec2f(1.0));
    if (u.params2.x > 0.5 || !inside) {
        alpha = 1.0;
    } else {
        h = rgb_to_ycocg(to_weighted(history_catmull_rom(huv, size), e));
        // Disocclusion: the surface here now moved unlike the one that was there before.
        let pv = textureLoad(prev_velocity, clamp(vec2i(huv * sizef), vec2i(0), hi), 0).xy;
        let dv = length((v - pv) * sizef);
        let thr = u.params2.y + 0.25 * length(v * sizef);
        alpha = mix(alpha, 1.0, clamp((dv - thr) / thr, 0.0, 1.0));
        // Reactive mask: particles have no velocity (their history lies where they were not),
        // so where they cover the pixel the current frame takes over.
        alpha = mix(alpha, 1.0, clamp(textureLoad(coverage, p, 0).r * u.params4.x, 0.0, 1.0));
        // The water's shading changes faster than its surface moves (each wavelength at its
        // own phase speed, the reflection re-rendered): where it is seen, the current frame
        // weighs more by `water_reactive`.
        alpha = mix(alpha, 1.0, clamp(textureLoad(water_motion, p, 0).z * u.params4.y, 0.0, 1.0));
        // In motion the history is resampled every frame and softens: the current frame's
        // weight grows with the speed (pixels a frame) by `motion_response`, up to 0.6
        // (`cpu::MOTION_WEIGHT_MAX`: keep in sync).
        alpha = max(alpha, min(u.params.z + u.params4.z * length(v * sizef), 0.6));
    }
    let r = resolve(n, h, alpha, u.params3.x, c);
    var o: ResolveOut;
    o.history = vec4f(from_weighted(ycocg_to_rgb(r), e), 1.0);
    o.velocity = v;
    return o;
}

// Sharpening of the resolved image (bound as `history`): an unsharp mask over the 4
// neighbours in the weighted space, clamped to their range (no halo), alpha from `current`.
@fragment
fn fs_sharpen(in: FullscreenOut) -> @location(0) vec4f {
    let size = vec2i(u.params.xy);
    let hi = size - 1;
    let p = vec2i(in.position.xy);
    let e = exposure_now();
    let c = to_weighted(textureLoad(history, p, 0).rgb, e);
    let a = to_weighted(textureLoad(history, clamp(p + vec2i(-1, 0), vec2i(0), hi), 0).rgb, e);
    let b = to_weighted(textureLoad(history, clamp(p + vec2i(1, 0), vec2i(0), hi), 0).rgb, e);
    let d = to_weighted(textureLoad(history, clamp(p + vec2i(0, -1), vec2i(0), hi), 0).rgb, e);
    let f = to_weighted(textureLoad(history, clamp(p + vec2i(0, 1), vec2i(0), hi), 0).rgb, e);
    let lo = min(c, min(min(a, b), min(d, f)));
    let up = max(c, max(max(a, b), max(d, f)));
    let blur = (a + b + d + f) * 0.25;
    let s = clamp(c + u.params.w * (c - blur), lo, up);
    return vec4f(from_weighted(s, e), textureLoad(current, p, 0).a);
}
