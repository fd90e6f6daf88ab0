// Rolling waves (water/rollers): the curl of water that each breaking crest of the shore's
// swell throws forward, drawn after the water surface as a translucent mesh. Group 0 is the
// lit passes', group 1 the water surface's (seafrost::water), group 2 this pass's.
//
// One instance per crest segment that the CPU found this frame (water/rollers/cpu.rs); each
// is COLS × (ROWS − 1) quads, along the segment and across the cross-section (seafrost::roller). Its two ends sit
// on the water surface exactly where `water.surface` puts it (the same displacement, swell
// and wave field), and the section is laid out along the swell's direction of travel there.

#import seafrost::common::PI
#import seafrost::scene_common::{frame, fog_amount, fog_color, sky_radiance, sun_shadow_factor}
#import seafrost_ocean::sines::ocean_sines
#import seafrost::shore::shore_wave
#import seafrost::water::{water, foam_tex, repeat_sampler, sample_displacement, surface_point, shore0, shore1}
#import seafrost::roller::roller_section

struct RollerParams {
    // x = curl radius per metre of amplitude, y = lean, z = foam, w = opacity
    shape: vec4f,
};

// [x0, z0, x1, z1] per crest segment (world metres, undisplaced)
@group(2) @binding(0) var<storage, read> segments: array<vec4f>;
@group(2) @binding(1) var<storage, read> params: RollerParams;

override SINES: bool = false;

// Sections across a roller, and columns along each segment (keep in step with `ROWS` and
// `COLS` in mod.rs). The columns follow the water between a segment's ends: the FFT's short
// waves rise and fall within a metre, and a straight strip between the ends would sink into
// them and rise out again, drawing a scalloped edge.
const ROWS: u32 = 10u;
const COLS: u32 = 4u;

struct RollerOut {
    @builtin(position) clip: vec4f,
    @location(0) world: vec3f,
    @location(1) normal: vec3f,
    // x = s across the section, y = breaking, z = distance along the crest (m)
    @location(2) sbu: vec3f,
};

@vertex
fn vs_roller(@builtin(vertex_index) vi: u32, @builtin(instance_index) ii: u32) -> RollerOut {
    let seg = segments[ii];
    let corner = vi % 6u;
    let quad = vi / 6u;
    // two triangles per quad: (column, row) = (0,0) (1,0) (0,1) and (0,1) (1,0) (1,1)
    let col = quad / (ROWS - 1u) + select(0u, 1u, corner == 1u || corner == 4u || corner == 5u);
    let row = quad % (ROWS - 1u) + select(0u, 1u, corner == 2u || corner == 3u || corner == 5u);
    // the ends exactly (the neighbours share them), the columns between
    let c = f32(col) / f32(COLS);
    let p = select(mix(seg.xy, seg.zw, c), seg.zw, col == COLS);
    let s = f32(row) / f32(ROWS - 1u);
    var d = vec4f(0.0, 0.0, 0.0, 1.0);
    if (SINES) {
        let sw = ocean_sines(p, water.fade.z - water.fade.w);
        d = vec4f(sw.offset, sw.jacobian);
    } else {
        d = sample_displacement(p);
    }
    let sh = shore_wave(shore0, shore1, water.shore[0], water.shore[1], p);
    let base = surface_point(p, d, 1.0, sh);
    // At the crest the swell's height is its amplitude. Along the crest (u, metres) the curl
    // swells and thins by ±25 %, so that a long roller is not one even tube.
    let u = dot(p, vec2f(-sh.direction.y, sh.direction.x));
    let vary = 1.0 + 0.25 * sin(0.23 * u + 1.9 * sin(0.061 * u));
    let q = roller_section(s, sh.height, sh.breaking, sh.depth, params.shape.x * vary, params.shape.y);
    let fwd = vec3f(sh.direction.x, 0.0, sh.direction.y);
    var o: RollerOut;
    o.world = base + fwd * q.x + vec3f(0.0, q.y, 0.0);
    o.normal = fwd * q.z + vec3f(0.0, q.w, 0.0);
    o.sbu = vec3f(s, sh.breaking, u);
    o.clip = frame.view_proj * vec4f(o.world, 1.0);
    return o;
}

fn schlick(f0: f32, cos_t: f32) -> f32 {
    return f0 + (1.0 - f0) * pow(1.0 - clamp(cos_t, 0.0, 1.0), 5.0);
}

// Premultiplied colour and coverage: the rising face is thin water, lit through from behind
// (the water's own scattering colour, brightest looking toward the sun) and reflecting the
// sky; toward the lip the water is aerated into foam, white under the moving foam pattern
// that streams over the curl.
@fragment
fn fs_roller(in: RollerOut) -> @location(0) vec4f {
    let t = water.fade.z;
    // The foam pattern streams over the curl (across it, toward the lip) at two scales;
    // sampled first, in uniform control flow, so that it is mip-filtered.
    let uv = vec2f(in.sbu.z * 0.8, in.sbu.x * 2.2 - 0.6 * t);
    let f1 = textureSample(foam_tex, repeat_sampler, uv + vec2f(0.02 * t, 0.0)).r;
    let f2 = textureSample(foam_tex, repeat_sampler, uv * vec2f(2.3, 1.9) + vec2f(0.37, 0.11)).r;
    let pattern = clamp(f1 * 0.6 + f2 * 0.6, 0.0, 1.0);
    let cam = frame.camera_pos.xyz;
    let v = normalize(cam - in.world);
    var n = normalize(in.normal);
    if (dot(n, v) < 0.0) { n = -n; }
    let s = in.sbu.x;
    let b = clamp(in.sbu.y, 0.0, 1.0);
    let sun = frame.sun_dir.xyz;
    let sun_on = frame.sun_dir.w > 0.0;
    var shadow = 1.0;
    if (sun_on) { shadow = sun_shadow_factor(in.world, n); }
    let sun_light = frame.sun_color.rgb * select(0.0, 1.0, sun_on) * shadow;
    let amb = frame.ambient_up.rgb * frame.sun_color.w;

    let lip = smoothstep(0.3, 0.8, s) * mix(0.7, 1.0, b);
    let foam = clamp((lip * (0.55 + 0.9 * pattern) + 0.3 * b * pattern) * params.shape.z, 0.0, 1.0);

    let through = pow(clamp(dot(-v, sun) * 0.5 + 0.5, 0.0, 1.0), 3.0);
    let face = water.scatter.rgb * (amb + sun_light * (0.3 + 1.5 * through));
    let r = reflect(-v, n);
    let sky = sky_radiance(normalize(vec3f(r.x, max(r.y, 0.01), r.z))) * frame.sun_color.w;
    let fres = schlick(0.02, dot(n, v));
    let foam_light = sun_light * (0.6 + 0.4 * dot(n, sun)) / PI + amb;
    var c = mix(mix(face, sky, fres), vec3f(0.9) * foam_light, foam);
    let fo = fog_amount(in.world);
    c = mix(c, fog_color(in.world) * frame.sun_color.w, fo);
    // emerging from under the crest's back (s near 0), opaque where foamy
    let alpha = params.shape.w * mix(0.45, 0.97, foam) * smoothstep(0.0, 0.25, s);
    return vec4f(c * alpha, alpha);
}
