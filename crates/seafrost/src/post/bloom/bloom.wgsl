// Bloom as in Jimenez 2014, "Next Generation Post Processing in Call of Duty: Advanced
// Warfare": a 13-tap downsample chain (Karis-averaged on the first step so single bright
// pixels do not flicker) and a 3×3 tent upsample added back up the chain.

#import seafrost::common::{FullscreenOut, fullscreen_vertex, luma}

struct BloomParams {
    // xy = source texel size, z = 1 on the first downsample (Karis average), w = tent radius
    params: vec4f,
};
@group(0) @binding(0) var src: texture_2d<f32>;
@group(0) @binding(1) var samp: sampler;
@group(0) @binding(2) var<uniform> bp: BloomParams;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut {
    return fullscreen_vertex(i);
}

fn karis_weight(c: vec3f) -> f32 {
    return 1.0 / (1.0 + luma(c));
}

fn tap(uv: vec2f, o: vec2f) -> vec3f {
    return textureSampleLevel(src, samp, uv + o * bp.params.xy, 0.0).rgb;
}

@fragment
fn fs_down(in: FullscreenOut) -> @location(0) vec4f {
    let uv = in.uv;
    let a = tap(uv, vec2f(-2.0, -2.0)); let b = tap(uv, vec2f(0.0, -2.0)); let c = tap(uv, vec2f(2.0, -2.0));
    let d = tap(uv, vec2f(-2.0, 0.0));  let e = tap(uv, vec2f(0.0, 0.0));  let f = tap(uv, vec2f(2.0, 0.0));
    let g = tap(uv, vec2f(-2.0, 2.0));  let h = tap(uv, vec2f(0.0, 2.0));  let i = tap(uv, vec2f(2.0, 2.0));
    let j = tap(uv, vec2f(-1.0, -1.0)); let k = tap(uv, vec2f(1.0, -1.0));
    let l = tap(uv, vec2f(-1.0, 1.0));  let m = tap(uv, vec2f(1.0, 1.0));
    var out: vec3f;
    if (bp.params.z > 0.5) {
        // Five 2×2 groups, each Karis-weighted.
        let g0 = (j + k + l + m) * 0.25;
        let g1 = (a + b + d + e) * 0.25;
        let g2 = (b + c + e + f) * 0.25;
        let g3 = (d + e + g + h) * 0.25;
        let g4 = (e + f + h + i) * 0.25;
        let w0 = karis_weight(g0) * 0.5;
        let w1 = karis_weight(g1) * 0.125;
        let w2 = karis_weight(g2) * 0.125;
        let w3 = karis_weight(g3) * 0.125;
        let w4 = karis_weight(g4) * 0.125;
        out = (g0 * w0 + g1 * w1 + g2 * w2 + g3 * w3 + g4 * w4) / (w0 + w1 + w2 + w3 + w4);
    } else {
        out = e * 0.125 + (a + c + g + i) * 0.03125 + (b + d + f + h) * 0.0625 + (j + k + l + m) * 0.125;
    }
    // Guard against NaN/Inf from the scene.
    out = clamp(out, vec3f(0.0), vec3f(60000.0));
    return vec4f(out, 1.0);
}

@fragment
fn fs_up(in: FullscreenOut) -> @location(0) vec4f {
    let r = bp.params.w;
    let uv = in.uv;
    var s = tap(uv, vec2f(0.0, 0.0) * r) * 4.0;
    s = s + (tap(uv, vec2f(-1.0, 0.0) * r) + tap(uv, vec2f(1.0, 0.0) * r) + tap(uv, vec2f(0.0, -1.0) * r) + tap(uv, vec2f(0.0, 1.0) * r)) * 2.0;
    s = s + tap(uv, vec2f(-1.0, -1.0) * r) + tap(uv, vec2f(1.0, -1.0) * r) + tap(uv, vec2f(-1.0, 1.0) * r) + tap(uv, vec2f(1.0, 1.0) * r);
    return vec4f(s / 16.0, 1.0);
}
