// `water.god_rays` (seed: "Underwater god-rays": "essentially the same procedural caustics
// shader, based on real sun direction projection, projected into multiple planes in front of
// the camera, rendered into a 4× smaller than screen render target, finally added to the
// frame buffer"). Group 0 is the lit passes' (frame uniform, sun shadows).
//
// `fs_rays` runs at the reduced size. Plane k of N stands at view depth (k + ½)·reach/N; this
// pixel's fragment of it is the point of its view ray at that depth, kept when nearer than
// the scene (the planes' depth test) and under the water. There the caustic pattern is looked
// up where that point's sunlight entered the water, projected along the *refracted* sun
// direction (the caustics on geometry use the same projection), its bright ridges lit by the
// sun's light after exp(−Kd·depth) of water and by the sun's shadow map (occluders under and
// above the water cut shafts), scattered toward the camera with a forward lobe and dimmed by
// the water between. The planes' sum is one slice integral of the light; `fs_add` adds it,
// upsampled, to the frame.

#import seafrost::common::{FullscreenOut, fullscreen_vertex}
#import seafrost::frame::{linear_depth, world_from_uv_depth}
#import seafrost::scene_common::{frame, shadow_sampler, sun_shadow}
#import seafrost::caustic_pattern::caustic_pattern

struct GodRays {
    // x = planes, y = reach (m), z = intensity, w = time (s)
    a: vec4f,
    // x = caustic frequency (1/m), y = sea level, z = resolution divisor, w = unused
    b: vec4f,
    // xyz = toward the sun under the water (refracted), w = unused
    sun: vec4f,
};

@group(1) @binding(0) var<uniform> gr: GodRays;
@group(1) @binding(1) var depth_tex: texture_2d<f32>; // Depth32Float read as unfilterable float (GL has no textureLoad on depth)
@group(1) @binding(2) var pattern_tex: texture_2d<f32>;
@group(1) @binding(3) var wrap_sampler: sampler;
@group(1) @binding(4) var rays_tex: texture_2d<f32>;
@group(1) @binding(5) var clamp_edge: sampler;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut {
    return fullscreen_vertex(i);
}

// One filtered comparison in the cascade that holds p (the shafts are blurred by the
// reduced target anyway). Branch-free: lavapipe (Mesa 22.3) crashes on the lit passes'
// `sun_shadow_factor` (early returns) inside this loop.
fn ray_shadow(p: vec3f, view_z: f32) -> f32 {
    let count = i32(frame.shadow.x);
    var c = 0;
    for (var i = 0; i < 3; i = i + 1) {
        c = c + select(0, 1, i < count - 1 && view_z >= frame.cascade_far[i]);
    }
    let lp = frame.cascade_view_proj[c] * vec4f(p, 1.0);
    let uv = lp.xy * vec2f(0.5, -0.5) + 0.5;
    let inside = all(uv >= vec2f(0.0)) && all(uv <= vec2f(1.0)) && lp.z <= 1.0
        && view_z <= frame.cascade_far[count - 1];
    let s = textureSampleCompareLevel(sun_shadow, shadow_sampler, clamp(uv, vec2f(0.0), vec2f(1.0)), c, lp.z);
    return select(1.0, s, inside);
}

// Henyey-Greenstein, × 4π (1 for isotropic scattering).
fn phase(cos_t: f32, g: f32) -> f32 {
    let g2 = g * g;
    return (1.0 - g2) / pow(max(1.0 + g2 - 2.0 * g * cos_t, 1e-4), 1.5);
}

@fragment
fn fs_rays(in: FullscreenOut) -> @location(0) vec4f {
    let full = vec2i(in.position.xy * gr.b.z);
    let dims = vec2i(textureDimensions(depth_tex));
    let d = textureLoad(depth_tex, min(full, dims - vec2i(1)), 0).r;
    let near = frame.fog.z;
    var scene_z = 1e9;
    if (d > 0.0) { scene_z = linear_depth(d, near); }
    let cam = frame.camera_pos.xyz;
    let dir = normalize(world_from_uv_depth(frame, in.uv, 1.0) - cam);
    let fwd = -vec3f(frame.view[0].z, frame.view[1].z, frame.view[2].z);
    let cos_v = max(dot(dir, fwd), 1e-3);
    let sw = gr.sun.xyz;
    let c_ext = frame.water_extinction.rgb;
    let b = c_ext * frame.water_inscatter.rgb;
    let n = i32(gr.a.x);
    let step_z = gr.a.y / f32(n);
    let step_t = step_z / cos_v;
    var sum = vec3f(0.0);
    for (var k = 0; k < n; k = k + 1) {
        let z = (f32(k) + 0.5) * step_z;
        let t = z / cos_v;
        let p = cam + dir * t;
        let depth = gr.b.y - p.y;
        // (No early exit: lavapipe, Mesa 22.3, crashes on a break out of this loop.)
        if (depth > 0.0 && z <= scene_z) {
            let q = p.xz + sw.xz / max(sw.y, 0.05) * depth;
            let c = caustic_pattern(pattern_tex, wrap_sampler, q, gr.b.x, gr.a.w);
            let ridge = max(c - 1.0, 0.0);
            let shadow = ray_shadow(p, z);
            let light = exp(-frame.water_kd.rgb * depth) * shadow;
            sum = sum + ridge * light * exp(-c_ext * t) * step_t;
        }
    }
    let sun_on = select(0.0, 1.0, frame.sun_dir.w > 0.0);
    let rays = sum * b * frame.sun_color.rgb * phase(dot(dir, sw), 0.5) * gr.a.z * sun_on;
    return vec4f(rays, 1.0);
}

// Added to the HDR frame (blend one + one), bilinear from the reduced target.
@fragment
fn fs_add(in: FullscreenOut) -> @location(0) vec4f {
    return vec4f(textureSampleLevel(rays_tex, clamp_edge, in.uv, 0.0).rgb, 0.0);
}
