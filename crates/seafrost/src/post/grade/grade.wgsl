// Colour grading (Crysis Next-Gen Effects, GDC 2008, "Color Grading" to "Photo Filter").
// One full-screen pass: sharpen, levels, brightness, contrast, saturation, selective colour
// in CMYK, photo filter, an optional .cube LUT, grain. The formulas and their order are in
// post/grade/mod.rs; cpu.rs is the reference this shader must match (max error 1/255).
// Every step clamps its output to [0, 1]; a step at its identity is skipped (flags).

#import seafrost::common::{FullscreenOut, fullscreen_vertex, luma, srgb_decode}

// Keep in sync with `GradeUniforms` in pass.rs.
struct Grade {
    selective_color: vec4<f32>,
    selective_cmyk: vec4<f32>,
    photo_color: vec4<f32>,
    lut_min: vec4<f32>,
    lut_max: vec4<f32>,
    shaper_min: vec4<f32>,
    shaper_max: vec4<f32>,
    flags: u32,
    frame: u32,
    seed: u32,
    lut_size: u32,
    shaper_size: u32,
    shaper_width: u32,
    pad0: u32,
    pad1: u32,
    sharpen: f32,
    in_black: f32,
    in_white: f32,
    inv_gamma: f32,
    out_black: f32,
    out_white: f32,
    brightness: f32,
    contrast: f32,
    saturation: f32,
    photo_density: f32,
    grain_amount: f32,
    grain_luma: f32,
    lut_mix: f32,
    pad2: f32,
    pad3: f32,
    pad4: f32,
}

const F_SHARPEN: u32 = 1u;
const F_LEVELS: u32 = 2u;
const F_GAMMA: u32 = 4u;
const F_BRIGHTNESS: u32 = 8u;
const F_CONTRAST: u32 = 16u;
const F_SATURATION: u32 = 32u;
const F_SELECTIVE: u32 = 64u;
const F_PHOTO: u32 = 128u;
const F_LUT: u32 = 256u;
const F_LUT3D: u32 = 512u;
const F_SHAPER: u32 = 1024u;
const F_GRAIN: u32 = 2048u;
const F_SRGB_OUT: u32 = 4096u;

// Read-only storage, not uniform: every stage of the grade is a branch on `g.flags`, and Mesa's
// lavapipe 22.x recompiles (and leaks) a shader per draw that branches on uniform-buffer
// values (docs/RELIABILITY.md, "Memory and soak").
@group(0) @binding(0) var<storage, read> g: Grade;
@group(0) @binding(1) var lut3d: texture_3d<f32>;
@group(0) @binding(2) var shaper: texture_2d<f32>;
@group(1) @binding(0) var src: texture_2d<f32>;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut {
    return fullscreen_vertex(i);
}

fn lerp3(a: vec3<f32>, b: vec3<f32>, t: f32) -> vec3<f32> {
    return a + (b - a) * t;
}

fn load(p: vec2<i32>) -> vec3<f32> {
    let q = clamp(p, vec2<i32>(0), vec2<i32>(textureDimensions(src)) - 1);
    return saturate(textureLoad(src, q, 0).rgb);
}

fn rgb_to_cmyk(c: vec3<f32>) -> vec4<f32> {
    let k = 1.0 - max(c.r, max(c.g, c.b));
    if k >= 1.0 {
        return vec4<f32>(0.0, 0.0, 0.0, 1.0);
    }
    return vec4<f32>((vec3<f32>(1.0) - c - vec3<f32>(k)) / (1.0 - k), k);
}

fn cmyk_to_rgb(k: vec4<f32>) -> vec3<f32> {
    return (vec3<f32>(1.0) - k.xyz) * (1.0 - k.w);
}

// PCG hash (Jarzynski & Olano 2020); u32 arithmetic wraps, as in cpu.rs.
fn pcg(v: u32) -> u32 {
    let state = v * 747796405u + 2891336453u;
    let word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

// Triangular noise in (-1, 1), exact in f32.
fn grain_noise(x: u32, y: u32, frame: u32, seed: u32) -> f32 {
    let h1 = pcg(x + pcg(y + pcg(frame + pcg(seed))));
    let h2 = pcg(h1);
    let u1 = f32(h1 >> 8u) * (1.0 / 16777216.0);
    let u2 = f32(h2 >> 8u) * (1.0 / 16777216.0);
    return u1 + u2 - 1.0;
}

fn lut3(c: vec3<f32>) -> vec3<f32> {
    let n = g.lut_size;
    let x = clamp((c - g.lut_min.xyz) / (g.lut_max.xyz - g.lut_min.xyz), vec3<f32>(0.0), vec3<f32>(1.0)) * f32(n - 1u);
    let i = vec3<i32>(min(vec3<u32>(floor(x)), vec3<u32>(n - 2u)));
    let f = x - vec3<f32>(i);
    let c000 = textureLoad(lut3d, i, 0).rgb;
    let c100 = textureLoad(lut3d, i + vec3<i32>(1, 0, 0), 0).rgb;
    let c010 = textureLoad(lut3d, i + vec3<i32>(0, 1, 0), 0).rgb;
    let c110 = textureLoad(lut3d, i + vec3<i32>(1, 1, 0), 0).rgb;
    let c001 = textureLoad(lut3d, i + vec3<i32>(0, 0, 1), 0).rgb;
    let c101 = textureLoad(lut3d, i + vec3<i32>(1, 0, 1), 0).rgb;
    let c011 = textureLoad(lut3d, i + vec3<i32>(0, 1, 1), 0).rgb;
    let c111 = textureLoad(lut3d, i + vec3<i32>(1, 1, 1), 0).rgb;
    let c00 = lerp3(c000, c100, f.x);
    let c10 = lerp3(c010, c110, f.x);
    let c01 = lerp3(c001, c101, f.x);
    let c11 = lerp3(c011, c111, f.x);
    return lerp3(lerp3(c00, c10, f.y), lerp3(c01, c11, f.y), f.z);
}

fn shaper_at(j: u32) -> vec3<f32> {
    let w = g.shaper_width;
    return textureLoad(shaper, vec2<i32>(i32(j % w), i32(j / w)), 0).rgb;
}

fn shape(c: vec3<f32>) -> vec3<f32> {
    let n = g.shaper_size;
    let x = clamp((c - g.shaper_min.xyz) / (g.shaper_max.xyz - g.shaper_min.xyz), vec3<f32>(0.0), vec3<f32>(1.0)) * f32(n - 1u);
    let i = min(vec3<u32>(floor(x)), vec3<u32>(n - 2u));
    let f = x - vec3<f32>(i);
    let r = shaper_at(i.x).r + (shaper_at(i.x + 1u).r - shaper_at(i.x).r) * f.x;
    let gg = shaper_at(i.y).g + (shaper_at(i.y + 1u).g - shaper_at(i.y).g) * f.y;
    let b = shaper_at(i.z).b + (shaper_at(i.z + 1u).b - shaper_at(i.z).b) * f.z;
    return vec3<f32>(r, gg, b);
}

@fragment
fn fs_main(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let p = vec2<i32>(floor(pos.xy));
    let dims = vec2<i32>(textureDimensions(src));
    let texel = textureLoad(src, clamp(p, vec2<i32>(0), dims - 1), 0);
    let flags = g.flags;
    var c = saturate(texel.rgb);

    // 1. Sharpen: lerp(blur, c, 1 + amount), blur = [1 2 1]^T [1 2 1] / 16, clamp-to-edge.
    if (flags & F_SHARPEN) != 0u {
        let r0 = load(p + vec2<i32>(-1, -1)) + load(p + vec2<i32>(0, -1)) * 2.0 + load(p + vec2<i32>(1, -1));
        let r1 = load(p + vec2<i32>(-1, 0)) + c * 2.0 + load(p + vec2<i32>(1, 0));
        let r2 = load(p + vec2<i32>(-1, 1)) + load(p + vec2<i32>(0, 1)) * 2.0 + load(p + vec2<i32>(1, 1));
        let blur = (r0 + r1 * 2.0 + r2) * (1.0 / 16.0);
        c = saturate(lerp3(blur, c, 1.0 + g.sharpen));
    }
    // 2. Levels.
    if (flags & F_LEVELS) != 0u {
        var x = saturate((c - vec3<f32>(g.in_black)) / (g.in_white - g.in_black));
        if (flags & F_GAMMA) != 0u {
            // pow(0, y) is undefined in some specs; 0^y = 0 for y > 0.
            x = select(pow(max(x, vec3<f32>(1e-30)), vec3<f32>(g.inv_gamma)), vec3<f32>(0.0), x <= vec3<f32>(0.0));
        }
        c = saturate(vec3<f32>(g.out_black) + x * (g.out_white - g.out_black));
    }
    // 3.-5. Brightness, contrast, saturation.
    if (flags & F_BRIGHTNESS) != 0u {
        c = saturate(c * g.brightness);
    }
    if (flags & F_CONTRAST) != 0u {
        c = saturate((c - vec3<f32>(0.5)) * g.contrast + vec3<f32>(0.5));
    }
    if (flags & F_SATURATION) != 0u {
        c = saturate(lerp3(vec3<f32>(luma(c)), c, g.saturation));
    }
    // 6. Selective colour in CMYK (the seed's formula).
    if (flags & F_SELECTIVE) != 0u {
        let range = saturate(1.0 - length(c - g.selective_color.xyz));
        let k = rgb_to_cmyk(c);
        let target_k = clamp(k + g.selective_cmyk, vec4<f32>(-1.0), vec4<f32>(1.0));
        let k2 = k + (target_k - k) * range;
        c = saturate(lerp3(c, cmyk_to_rgb(k2), range));
    }
    // 7. Photo filter (the seed's formula).
    if (flags & F_PHOTO) != 0u {
        let lum = luma(c);
        var m = g.photo_color.xyz * saturate(2.0 * lum);
        m = lerp3(m, vec3<f32>(1.0), saturate(lum - 0.5) * 2.0);
        c = saturate(lerp3(c, m, saturate(lum * g.photo_density)));
    }
    // 8. The look's LUT: shaper, then 3D table, blended by mix.
    if (flags & F_LUT) != 0u {
        var l = c;
        if (flags & F_SHAPER) != 0u {
            l = shape(l);
        }
        if (flags & F_LUT3D) != 0u {
            l = lut3(l);
        }
        c = saturate(lerp3(c, l, g.lut_mix));
    }
    // 9. Grain: zero-mean, per pixel and frame, weighted down in highlights.
    if (flags & F_GRAIN) != 0u {
        let q = vec2<u32>(p);
        let n = grain_noise(q.x, q.y, g.frame, g.seed);
        let w = 1.0 - g.grain_luma * luma(c);
        c = saturate(c + vec3<f32>(g.grain_amount * n * w));
    }
    if (flags & F_SRGB_OUT) != 0u {
        // The target encodes to sRGB on write; hand it linear values so it stores ours.
        c = srgb_decode(c);
    }
    return vec4<f32>(c, texel.a);
}
