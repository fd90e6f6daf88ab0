// Screen-space sun shafts (the seed's "Sun Shafts", after Mitchell, GPU Gems 3 ch. 13):
// a depth mask at reduced resolution, an iterative radial blur toward the sun's screen
// position, and an additive + soft-blend compose. Keep `ShaftsUniform` in sync with `mod.rs`.

#import seafrost::common::{FullscreenOut, bilinear_load, fullscreen_vertex, luma}

struct ShaftsUniform {
    // Inverse view-projection of this frame (view directions for the scattering lobe).
    inv_view_proj: mat4x4f,
    sun: vec4f,      // xy sun position (uv), z fade, w unused
    sun_dir: vec4f,  // xyz toward the sun
    // x ln(1 − density), y ln(decay), z span of this pass, w taps
    blur: vec4f,
    // x mask distance (m), y lobe sharpness, z camera near plane, w source luminance clamp
    mask: vec4f,
    // x intensity · fade, y fog shadow · fade, z unused, w unused
    compose: vec4f,
    // full resolution: width, height, 1/width, 1/height
    viewport: vec4f,
};

@group(0) @binding(0) var<uniform> su: ShaftsUniform;
@group(0) @binding(1) var hdr_tex: texture_2d<f32>;
@group(0) @binding(2) var depth_tex: texture_2d<f32>; // Depth32Float read as unfilterable float (GL has no textureLoad on depth)
@group(0) @binding(3) var src_tex: texture_2d<f32>;
@group(0) @binding(4) var lin: sampler;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut {
    return fullscreen_vertex(i);
}

fn view_dir(uv: vec2f) -> vec3f {
    // A point at infinity (device depth 0 with the reversed infinite projection).
    let h = su.inv_view_proj * vec4f(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.0, 1.0);
    return normalize(h.xyz);
}

// Forward-scattering lobe: how much a pixel's light is scattered toward the camera from the
// sun's direction (a cosine power; Mitchell uses the light source image alone).
fn lobe(uv: vec2f) -> f32 {
    return pow(clamp(dot(view_dir(uv), su.sun_dir.xyz), 0.0, 1.0), su.mask.y);
}

// Pass 0, at reduced resolution. RGB = scene colour × depth mask × lobe (what may shine
// through), A = the depth mask: occluders dark, the sky 1 (the seed's "1 − normalised
// depth" for a depth that is 1 at the camera and 0 at `mask distance`, i.e. with our
// reversed z, view distance / mask distance, clamped).
@fragment
fn fs_mask(in: FullscreenOut) -> @location(0) vec4f {
    let uv = in.uv;
    let full = vec2i(su.viewport.xy);
    let p = clamp(vec2i(uv * su.viewport.xy), vec2i(0), full - 1);
    let d = textureLoad(depth_tex, p, 0).r;
    var mask = 1.0;
    if (d > 0.0) {
        let dist = su.mask.z / d;
        mask = clamp(dist / su.mask.x, 0.0, 1.0);
    }
    var c = textureSampleLevel(hdr_tex, lin, uv, 0.0).rgb;
    let l = luma(c);
    if (l > su.mask.w) {
        c = c * (su.mask.w / l);
    }
    return vec4f(c * mask * lobe(uv), mask);
}

// Passes 1..: `taps` taps from the pixel toward the sun, at the image scaled about the sun by
// (1 − density)^s for s in [0, span), weighted by decay^s and normalised. Scalings about one
// point multiply, so pass k (span 1/taps^k) composes exactly with the others: 3 passes of 8
// taps are 512 taps evenly spaced in s.
@fragment
fn fs_radial(in: FullscreenOut) -> @location(0) vec4f {
    let uv = in.uv;
    let n = u32(su.blur.w);
    let span = su.blur.z;
    let from_sun = uv - su.sun.xy;
    let size = vec2i(textureDimensions(src_tex));
    var acc = vec4f(0.0);
    var wsum = 0.0;
    for (var i = 0u; i < n; i = i + 1u) {
        let s = span * f32(i) / f32(n);
        let w = exp(su.blur.y * s);
        acc = acc + w * bilinear_load(src_tex, su.sun.xy + from_sun * exp(su.blur.x * s), size);
        wsum = wsum + w;
    }
    return acc / wsum;
}

// Compose into the HDR target with blending (src One, dst SrcAlpha): the shafts add, the
// fog-shadow term scales the scene toward (1 − fog shadow) where the way to the sun is
// occluded, weighted by the scattering lobe.
@fragment
fn fs_compose(in: FullscreenOut) -> @location(0) vec4f {
    let s = textureSampleLevel(src_tex, lin, in.uv, 0.0);
    let shadow = su.compose.y * (1.0 - clamp(s.a, 0.0, 1.0)) * lobe(in.uv);
    return vec4f(s.rgb * su.compose.x, 1.0 - shadow);
}
