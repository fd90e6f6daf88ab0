// Shared WGSL: constants, colour helpers, the full-screen triangle, screen-space helpers.
// A shader imports what it uses: `#import seafrost::common::{PI, luma}`.
#define_import_path seafrost::common

const PI: f32 = 3.14159265358979;
const TAU: f32 = 6.28318530717959;

// Rec. 709 luma.
fn luma(c: vec3f) -> f32 {
    return dot(c, vec3f(0.2126, 0.7152, 0.0722));
}

// IEC 61966-2-1 sRGB transfer function, linear -> encoded.
fn srgb_encode(c: vec3f) -> vec3f {
    let lo = c * 12.92;
    let hi = 1.055 * pow(max(c, vec3f(0.0)), vec3f(1.0 / 2.4)) - 0.055;
    return select(hi, lo, c <= vec3f(0.0031308));
}

// sRGB encoded -> linear.
fn srgb_decode(c: vec3f) -> vec3f {
    let lo = c / 12.92;
    let hi = pow((max(c, vec3f(0.0)) + 0.055) / 1.055, vec3f(2.4));
    return select(hi, lo, c <= vec3f(0.04045));
}

struct FullscreenOut {
    @builtin(position) position: vec4f,
    @location(0) uv: vec2f,
};

// One triangle that covers the screen, at device depth 0 (the far plane with reversed z);
// uv (0,0) is the top-left corner. Entry points live in the shader that a pipeline draws, so
// each full-screen pass declares
//     @vertex fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut {
//         return fullscreen_vertex(i);
//     }
fn fullscreen_vertex(i: u32) -> FullscreenOut {
    let uv = vec2f(f32((i << 1u) & 2u), f32(i & 2u));
    var o: FullscreenOut;
    o.position = vec4f(uv * vec2f(2.0, -2.0) + vec2f(-1.0, 1.0), 0.0, 1.0);
    o.uv = uv;
    return o;
}

// Interleaved gradient noise (Jimenez 2014). CPU twin: `post::motion_blur::ign`.
fn ign(p: vec2f) -> f32 {
    return fract(52.9829189 * fract(dot(p, vec2f(0.06711056, 0.00583715))));
}

// The sky table's coordinates of a unit direction: u = azimuth, v = polar angle from the
// zenith (the inverse of the sky pass's `lut_dir`).
fn sky_uv(dir: vec3f) -> vec2f {
    let u = atan2(dir.x, -dir.z) / TAU + 0.5;
    let v = acos(clamp(dir.y, -1.0, 1.0)) / PI;
    return vec2f(u, v);
}

// Bilinear filtering of `t` (`size` texels) at `uv` from four texel loads, clamped to the
// edge: exactly what a linear sampler does, but several times cheaper than
// `textureSampleLevel` in a loop on the software rasterizers (llvmpipe/lavapipe), and
// identical to the CPU twins.
fn bilinear_load(t: texture_2d<f32>, uv: vec2f, size: vec2i) -> vec4f {
    let x = uv * vec2f(size) - 0.5;
    let x0 = floor(x);
    let f = x - x0;
    let i0 = vec2i(x0);
    let hi = size - 1;
    let a = textureLoad(t, clamp(i0, vec2i(0), hi), 0);
    let b = textureLoad(t, clamp(i0 + vec2i(1, 0), vec2i(0), hi), 0);
    let c = textureLoad(t, clamp(i0 + vec2i(0, 1), vec2i(0), hi), 0);
    let d = textureLoad(t, clamp(i0 + vec2i(1, 1), vec2i(0), hi), 0);
    return mix(mix(a, b, f.x), mix(c, d, f.x), f.y);
}
