// Procedural caustics on underwater geometry, the light's falloff with depth, and wet
// darkening just above the waterline (seed: "Procedural Caustics"). A full-screen pass over the opaque scene that multiplies the
// HDR colour by (1 + c): blend src·dst + dst. Group 0 is the lit passes' (frame, sun shadows).

#import seafrost::common::{FullscreenOut, fullscreen_vertex}
#import seafrost::frame::world_from_uv_depth
#import seafrost::scene_common::{frame, sun_shadow_factor}
#import seafrost::caustic_pattern::caustic_pattern

struct Caustics {
    // x = intensity, y = pattern scale (1/m), z = depth fade (1/m), w = time (s)
    a: vec4f,
    // x = sea level, y = wet band height (m), z = wet darkening (0..1), w = dispersion (m)
    b: vec4f,
    // x = patch size L (m), y = fade-out start distance (m), z = fade-out end, w = unused
    c: vec4f,
};

@group(1) @binding(0) var<uniform> ca: Caustics;
@group(1) @binding(1) var depth_tex: texture_2d<u32>;    // scene depth bits (R32Uint copy)
@group(1) @binding(2) var normal_tex: texture_2d<f32>;   // prepass world normals
@group(1) @binding(3) var pattern_tex: texture_2d<f32>;  // tileable caustic pattern
@group(1) @binding(4) var surface_tex: texture_2d<f32>;  // water [nx, J, nz, h]
@group(1) @binding(5) var wrap_sampler: sampler;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut {
    return fullscreen_vertex(i);
}

fn caustic_layers(q: vec2f) -> f32 {
    return caustic_pattern(pattern_tex, wrap_sampler, q, ca.a.y, ca.a.w);
}

@fragment
fn fs_caustics(in: FullscreenOut) -> @location(0) vec4f {
    // One exit at the end: lavapipe (Mesa 22.3) crashed on this shader with early returns.
    let p = vec2i(in.position.xy);
    let d = bitcast<f32>(textureLoad(depth_tex, p, 0).r);
    let world = world_from_uv_depth(frame, in.uv, max(d, 1e-7));
    let n = textureLoad(normal_tex, p, 0).xyz;
    let h = ca.b.x + textureSampleLevel(surface_tex, wrap_sampler, world.xz / ca.c.x, 0.0).w;
    let below = h - world.y;
    let dist = length(world - frame.camera_pos.xyz);
    let far_fade = 1.0 - smoothstep(ca.c.y, ca.c.z, dist);
    let sun = frame.sun_dir.xyz;
    // Where this point's sunlight entered the water: project along the real sun direction.
    let sy = max(sun.y, 0.05);
    let q = world.xz + sun.xz / sy * max(below, 0.0);
    // Chromatic dispersion: R, G and B refract slightly differently.
    let off = normalize(sun.xz + vec2f(1e-4)) * ca.b.w * max(below, 0.0);
    let c = vec3f(caustic_layers(q - off), caustic_layers(q), caustic_layers(q + off));
    let shadow = sun_shadow_factor(world, n);
    let lit = select(0.0, 1.0, frame.sun_dir.w > 0.0 && sun.y > 0.05);
    let atten = exp(-max(below, 0.0) * ca.a.z) * max(dot(n, sun), 0.0) * shadow * far_fade * lit;
    // The light reaching an underwater point has come down through the water: the medium's
    // falloff exp(−Kd·depth) (water/underwater/medium.rs), on everything the point received.
    // The blend multiplies by (1 + out), so out = exp(−Kd·d)·(1 + caustics) − 1.
    let down = exp(-frame.water_kd.rgb * max(below, 0.0));
    var out = down * (vec3f(1.0) + c * atten * ca.a.x) - vec3f(1.0);
    // Wet band above the waterline: darken slightly, fading out with height.
    let up = -below;
    let wet = select(0.0, -ca.b.z * (1.0 - up / max(ca.b.y, 1e-4)) * far_fade, up >= 0.0 && up < ca.b.y);
    out = select(vec3f(wet), out, below > 0.0);
    // Sky (no geometry): nothing.
    out = select(out, vec3f(0.0), d <= 0.0);
    return vec4f(out, 1.0);
}
