// Swash and wet sand (water/swash): after each wave breaks, a sheet of foamy water runs up the
// beach and back, and leaves the sand darker behind it, drying until the next one. A
// full-screen pass over the opaque scene (before the water's refraction copy), blended
// premultiplied: colour = foam·f + scene·(1 − f)·(1 − darkening·wetness). Group 0 is the lit
// passes' (frame, sun shadows).

#import seafrost::common::{FullscreenOut, fullscreen_vertex}
#import seafrost::frame::world_from_uv_depth
#import seafrost::scene_common::{frame, sun_shadow_factor}
#import seafrost::swash::{swash_foam, swash_wetness}

struct Swash {
    // the shoreline texture's grid: origin x, z (m), cell (m), 1 (0: none)
    grid: vec4f,
    // cos ωt, sin ωt, sea level (m), run-up scale
    phase: vec4f,
    // deep-water wavelength L0 (m), foam, wet darkening (0..1), drying time (periods)
    look: vec4f,
    // fade-out start and end distances (m), damp floor (0..1), 0
    fade: vec4f,
};

@group(1) @binding(0) var<uniform> sw: Swash;
@group(1) @binding(1) var depth_tex: texture_2d<u32>;    // scene depth bits (R32Uint copy)
@group(1) @binding(2) var normal_tex: texture_2d<f32>;   // prepass world normals
// [Re A, Im A, beach slope, 1] carried up the beach (cpu::shoreline); 0 elsewhere
@group(1) @binding(3) var shore_tex: texture_2d<f32>;
@group(1) @binding(4) var foam_tex: texture_2d<f32>;
@group(1) @binding(5) var wrap_sampler: sampler;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut {
    return fullscreen_vertex(i);
}

// The shoreline texture at world (x, z): bilinear over the valid texels (weights renormalised),
// w = the valid fraction. No branch: every load is clamped.
fn shoreline_at(p: vec2f) -> vec4f {
    let n = vec2i(textureDimensions(shore_tex));
    let f = (p - sw.grid.xy) / max(sw.grid.z, 1e-6);
    let i0 = clamp(vec2i(floor(f)), vec2i(0), max(n - vec2i(2), vec2i(0)));
    let uv = clamp(f - vec2f(i0), vec2f(0.0), vec2f(1.0));
    let a = textureLoad(shore_tex, i0, 0);
    let b = textureLoad(shore_tex, i0 + vec2i(1, 0), 0);
    let c = textureLoad(shore_tex, i0 + vec2i(0, 1), 0);
    let d = textureLoad(shore_tex, i0 + vec2i(1, 1), 0);
    let w = vec4f((1.0 - uv.x) * (1.0 - uv.y) * a.w, uv.x * (1.0 - uv.y) * b.w,
        (1.0 - uv.x) * uv.y * c.w, uv.x * uv.y * d.w);
    let sum = w.x + w.y + w.z + w.w;
    let v = (a * w.x + b * w.y + c * w.z + d * w.w) / max(sum, 1e-6);
    let inside = sw.grid.w > 0.5 && all(f >= vec2f(0.0)) && all(f <= vec2f(n - vec2i(1)));
    return select(vec4f(0.0), vec4f(v.xyz, sum), inside);
}

@fragment
fn fs_swash(in: FullscreenOut) -> @location(0) vec4f {
    let p = vec2i(in.position.xy);
    let d = bitcast<f32>(textureLoad(depth_tex, p, 0).r);
    let world = world_from_uv_depth(frame, in.uv, max(d, 1e-7));
    // the lace of the sheet's edge and its foam (sampled first: uniform control flow)
    let pattern = textureSample(foam_tex, wrap_sampler, world.xz * 0.35).r;
    let n = textureLoad(normal_tex, p, 0).xyz;
    let s = shoreline_at(world.xz);
    // The swash's cycle: the phase of A e^{−iωt} where the wave broke, 0 as it arrives.
    let re = s.x * sw.phase.x + s.y * sw.phase.y;
    let im = s.y * sw.phase.x - s.x * sw.phase.y;
    let q = fract(-atan2(im, re) / 6.28318531 + 1.0);
    // Run-up (Hunt 1959): R = ξ·H with ξ = tan β / √(H / L0), H the breaking height here.
    let h = 2.0 * sqrt(re * re + im * im);
    let tan_b = clamp(s.z, 0.02, 0.3);
    let r = sw.phase.w * min(tan_b * sqrt(h * sw.look.x), 2.5 * h);
    let l = (world.y - sw.phase.z) / max(r, 1e-3) + 0.08 * (pattern - 0.5);
    let valid = smoothstep(0.2, 0.6, s.w) * select(0.0, 1.0, d > 0.0 && r > 0.02);
    let far = 1.0 - smoothstep(sw.fade.x, sw.fade.y, length(world - frame.camera_pos.xyz));
    let wet = swash_wetness(l, q, sw.look.w, sw.fade.z) * sw.look.z * valid * far;
    let foam = clamp(swash_foam(l, q) * (0.2 + 1.3 * pattern) * sw.look.y, 0.0, 1.0) * valid * far;
    let sun = frame.sun_dir.xyz;
    let lit = select(0.0, 1.0, frame.sun_dir.w > 0.0);
    let shadow = sun_shadow_factor(world, n);
    let light = frame.sun_color.rgb * lit * shadow * max(dot(n, sun), 0.0) / 3.14159265
        + frame.ambient_up.rgb * frame.sun_color.w;
    // foam lies on the sand, not up a post; a post is wet where the sheet reaches it
    let up = clamp(n.y, 0.0, 1.0);
    let keep = (1.0 - foam * smoothstep(0.5, 0.8, up)) * (1.0 - wet * mix(0.5, 1.0, up));
    return vec4f(vec3f(0.9) * light * foam * smoothstep(0.5, 0.8, up), 1.0 - keep);
}
