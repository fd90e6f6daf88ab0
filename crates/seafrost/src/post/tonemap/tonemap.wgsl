// Filmic tonemapping: HDR scene colour (times exposure, plus bloom) to display-encoded sRGB.
// Keep the curves in sync with `post/tonemap/mod.rs` (the CPU twin).

#import seafrost::common::{FullscreenOut, fullscreen_vertex, luma, srgb_encode}

struct TonemapUniform {
    // x = operator (0 ACES fitted, 1 Hable, 2 Reinhard), y = bloom intensity,
    // z = 1 when exposure comes from the auto-exposure buffer, w = fixed exposure multiplier.
    params: vec4f,
    // x = scale applied to the bloom texture (1 / number of summed levels)
    params2: vec4f,
};

@group(0) @binding(0) var<uniform> tm: TonemapUniform;
@group(0) @binding(1) var hdr_tex: texture_2d<f32>;
@group(0) @binding(2) var bloom_tex: texture_2d<f32>;
@group(0) @binding(3) var lin_sampler: sampler;
@group(0) @binding(4) var<storage, read> exposure_buf: array<f32, 4>;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut {
    return fullscreen_vertex(i);
}

// Narkowicz 2015, "ACES Filmic Tone Mapping Curve".
fn aces_fitted(x: vec3f) -> vec3f {
    return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), vec3f(0.0), vec3f(1.0));
}

fn hable_partial(x: vec3f) -> vec3f {
    let a = 0.15; let b = 0.50; let c = 0.10; let d = 0.20; let e = 0.02; let f = 0.30;
    return ((x * (a * x + c * b) + d * e) / (x * (a * x + b) + d * f)) - e / f;
}

// Hable 2010, "Filmic Tonemapping Operators" (Uncharted 2), exposure bias 2, white 11.2.
fn hable(x: vec3f) -> vec3f {
    let w = hable_partial(vec3f(11.2));
    return clamp(hable_partial(x * 2.0) / w, vec3f(0.0), vec3f(1.0));
}

// Reinhard et al. 2002 extended operator on luminance, white point 4.
fn reinhard(x: vec3f) -> vec3f {
    let l = luma(x);
    if (l <= 0.0) { return vec3f(0.0); }
    let w2 = 16.0;
    let ld = l * (1.0 + l / w2) / (1.0 + l);
    return clamp(x * (ld / l), vec3f(0.0), vec3f(1.0));
}

fn tonemap_linear(x: vec3f, op: u32) -> vec3f {
    let c = max(x, vec3f(0.0));
    if (op == 1u) { return hable(c); }
    if (op == 2u) { return reinhard(c); }
    return aces_fitted(c);
}

@fragment
fn fs_tonemap(in: FullscreenOut) -> @location(0) vec4f {
    let p = vec2i(in.position.xy);
    var c = textureLoad(hdr_tex, p, 0).rgb;
    let bloom = textureSampleLevel(bloom_tex, lin_sampler, in.uv, 0.0).rgb;
    c = mix(c, bloom * tm.params2.x, tm.params.y);
    var exposure = tm.params.w;
    if (tm.params.z > 0.5) { exposure = exposure_buf[0]; }
    let mapped = tonemap_linear(c * exposure, u32(tm.params.x));
    return vec4f(srgb_encode(mapped), 1.0);
}
