// The water surface above (and seen from below) the waterline. Group 0 is the lit passes'.
//
// Vertex: a camera-aligned polar grid (see water/grid.rs) displaced by the CPU simulation's
// FP32 displacement, sampled with the exact bilinear filter that physics uses.
// Fragment: FFT normals + 4 moving detail normal layers, Schlick fresnel, planar or sky
// reflection with sun glitter, masked refraction of the HDR scene with chromatic dispersion,
// depth absorption, crest scattering, shore and wave foam, soft intersection.

#import seafrost::common::PI
#import seafrost::frame::{linear_depth, world_from_uv_depth}
#import seafrost::lighting::{d_ggx, filtered_roughness, v_smith}
#import seafrost::scene_common::{frame, fog_amount, fog_color, sky_radiance, sun_shadow_factor}
#import seafrost_ocean::sines::ocean_sines
#import seafrost::medium::{camera_side, medium_apply, medium_inscatter}
#import seafrost::waterline::wave_height
#import seafrost::shore::{shore_wave, shore_fft_fade}
#import seafrost::water::{water, displacement, foam_tex, repeat_sampler, interaction_at, sample_displacement, sample_prev_displacement,
    shore0, shore1, surface_point}

// (the uniform `water` and bindings 0, 1, 4, 8, 11, 12 and 13: seafrost::water,
// water_common.wgsl)
@group(1) @binding(2) var surface_tex: texture_2d<f32>;    // Rgba16Float mips [nx, J, nz, h]
@group(1) @binding(3) var detail_tex: texture_2d<f32>;     // Rgba16Float mips [∂h/∂x, ∂h/∂z, 0, 0]
@group(1) @binding(5) var refraction_tex: texture_2d<f32>; // HDR scene before water
// The scene depth's bits in an R32Uint copy (`water::record_depth_copy`).
@group(1) @binding(6) var refraction_depth: texture_2d<u32>;
@group(1) @binding(7) var reflection_tex: texture_2d<f32>;
// Foam raised by particles dying in the water (water/particle_foam.rs): a header [centre x,
// centre z, cell (m), n] and n² levels, toroidally addressed.
@group(1) @binding(10) var<storage, read> particle_foam: array<f32>;
// Foam (r) and oil (g) of the water decals (water/decals), Rgba16Float, read with textureLoad.
@group(1) @binding(14) var decal_tex: texture_2d<f32>;
// The low-spec path: `ocean_sines` (seafrost-ocean's sines.wgsl; the composer registers it with
// its uniform at group 1, binding 9), and SINES selects it at pipeline creation.
override SINES: bool = false;

fn foam_level(i: i32, j: i32, n: i32) -> f32 {
    let ii = ((i % n) + n) % n;
    let jj = ((j % n) + n) % n;
    return particle_foam[4 + jj * n + ii];
}

// The particles' foam at world (x, z): bilinear over the cells' centres, 0 outside the window.
fn particle_foam_at(p: vec2f) -> f32 {
    let cell = particle_foam[2];
    let n = i32(particle_foam[3]);
    if (n < 1) { return 0.0; }
    let centre = vec2f(particle_foam[0], particle_foam[1]);
    let half = 0.5 * f32(n) * cell - 2.0 * cell;
    let u = p / cell - 0.5;
    let i0 = floor(u);
    let f = u - i0;
    let i = i32(i0.x);
    let j = i32(i0.y);
    let a = mix(foam_level(i, j, n), foam_level(i + 1, j, n), f.x);
    let b = mix(foam_level(i, j + 1, n), foam_level(i + 1, j + 1, n), f.x);
    let inside = all(abs(p - centre) < vec2f(half));
    return select(0.0, min(mix(a, b, f.y), 1.0), inside);
}

// The decals' (foam, oil) at world (x, z): bilinear over the texels' centres, fading to 0 over
// the window's outer 8 % (the window follows the camera). No branch on the uniform: the loads
// are clamped and weighted (lavapipe specialises shaders on uniform values that decide
// branches, docs/RELIABILITY.md).
fn decals_at(p: vec2f) -> vec2f {
    let n = max(water.decals.w, 1.0);
    let on = select(0.0, 1.0, water.decals.w > 0.5);
    let g = (p - water.decals.xy) / max(water.decals.z, 1e-6) - 0.5;
    let i0 = floor(g);
    let f = g - i0;
    let last = vec2i(i32(n) - 1);
    let a = clamp(vec2i(i0), vec2i(0), last);
    let b = clamp(vec2i(i0) + vec2i(1), vec2i(0), last);
    let t00 = textureLoad(decal_tex, a, 0).xy;
    let t10 = textureLoad(decal_tex, vec2i(b.x, a.y), 0).xy;
    let t01 = textureLoad(decal_tex, vec2i(a.x, b.y), 0).xy;
    let t11 = textureLoad(decal_tex, b, 0).xy;
    let v = mix(mix(t00, t10, f.x), mix(t01, t11, f.x), f.y);
    // 1 inside, 0 at and past the edge
    let uv = (g + 0.5) / n;
    let edge = min(min(uv.x, 1.0 - uv.x), min(uv.y, 1.0 - uv.y));
    return v * clamp(edge / 0.08, 0.0, 1.0) * on;
}

struct WaterVsOut {
    @invariant @builtin(position) clip: vec4f,
    @location(0) world: vec3f,
    @location(1) grid: vec2f,   // undisplaced grid point (world xz)
    @location(2) fade: f32,     // 1 where displacement is fully applied
    @location(3) wave: vec4f,   // SINES: the surface at the vertex as surface_tex has it [nx, J, nz, h]
    // The vertex now and one frame before, both through this frame's camera: the surface's
    // own motion (the camera's is the camera blur's reprojection of the depth).
    @location(4) now_clip: vec4f,
    @location(5) prev_clip: vec4f,
};

struct WaterFsOut {
    @location(0) colour: vec4f,
    // xy = the surface's own screen motion over the frame (uv, now − before), z = 1 (the
    // water is what is seen here); 0 where no water is seen
    @location(1) motion: vec4f,
};

// Grid vertex: x = angle relative to the snapped yaw (rad), y = radius (m), z = local spacing (m).
@vertex
fn vs_water(@location(0) g: vec3f) -> WaterVsOut {
    let ang = water.grid.z + g.x;
    let p = water.grid.xy + vec2f(sin(ang), -cos(ang)) * g.y;
    // Fade the displacement out where the grid is too coarse to carry it (no aliasing, no
    // swimming far away); normals take over from there.
    let fade = 1.0 - smoothstep(water.fade.x, water.fade.y, g.z);
    var d = vec4f(0.0, 0.0, 0.0, 1.0);
    var o: WaterVsOut;
    o.wave = vec4f(0.0, 1.0, 0.0, 0.0);
    if (SINES) {
        // The sum of sines in the vertex shader (the seed's lower specs), relative to the
        // epoch of the uploaded waves (fade.w).
        let sw = ocean_sines(p, water.fade.z - water.fade.w);
        d = vec4f(sw.offset, sw.jacobian);
        let ny = max(sw.normal.y, 0.05);
        o.wave = vec4f(sw.normal.x / ny * sw.jacobian, sw.jacobian, sw.normal.z / ny * sw.jacobian, sw.offset.y);
    } else if (fade > 0.0) {
        d = sample_displacement(p);
    }
    // The shore's swell near the beach; the FFT ocean (deep water everywhere) fades out
    // toward the waterline, where it would otherwise run through the sand.
    let sh = shore_wave(shore0, shore1, water.shore[0], water.shore[1], p);
    let world = surface_point(p, d, fade, sh);
    o.world = world;
    o.grid = p;
    o.fade = fade;
    o.clip = frame.view_proj * vec4f(world, 1.0);
    // The same grid point one frame before: the waves' displacement then and the swell at its
    // phase then (the wave field's height is taken as it is now: its motion is not included).
    var dp = d;
    if (SINES) {
        let sw = ocean_sines(p, water.prev.z);
        dp = vec4f(sw.offset, sw.jacobian);
    } else if (fade > 0.0) {
        dp = select(d, sample_prev_displacement(p), water.prev.w > 0.5);
    }
    let shp = shore_wave(shore0, shore1, water.shore[0], vec4f(water.prev.xy, water.shore[1].zw), p);
    // What the eye follows on the water is its slope pattern (glints, the sky's reflection),
    // which travels with the waves' phase speed on top of the surface's own (orbital) motion:
    // the shading seen here was a drift's length upwind a frame before. Both fade where the
    // FFT's waves give way to the swell.
    let drift = water.drift.xy * shore_fft_fade(sh.depth, water.shore[1].z);
    let prev_world = surface_point(p, dp, fade, shp) - vec3f(drift.x, 0.0, drift.y);
    o.now_clip = o.clip;
    o.prev_clip = frame.view_proj * vec4f(prev_world, 1.0);
    return o;
}

// The surface's own screen motion at a fragment, uv (now − before).
fn own_motion(in: WaterVsOut) -> vec2f {
    let a = in.now_clip.xy / max(in.now_clip.w, 1e-6);
    let b = in.prev_clip.xy / max(in.prev_clip.w, 1e-6);
    return select(vec2f(0.0), (a - b) * vec2f(0.5, -0.5), water.prev.w > 0.5 && in.prev_clip.w > 1e-6);
}

fn flag(bit: u32) -> bool {
    return (u32(water.misc.w) & (1u << bit)) != 0u;
}

// Sum of the 4 moving detail layers' slopes (∂h/∂x, ∂h/∂z), faded by distance.
fn detail_slope(p: vec2f, dist: f32) -> vec2f {
    if (!flag(4u)) { return vec2f(0.0); }
    var s = vec2f(0.0);
    let t = water.fade.z;
    for (var i = 0; i < 4; i = i + 1) {
        let l = water.layers[i];
        let uv = p * l.z + l.xy * t;
        s = s + textureSample(detail_tex, repeat_sampler, uv).xy * l.w * l.z;
    }
    return s * water.misc.x;
}

fn schlick(f0: f32, cos_t: f32) -> f32 {
    return f0 + (1.0 - f0) * pow(1.0 - clamp(cos_t, 0.0, 1.0), 5.0);
}

fn scene_depth_at(uv: vec2f) -> f32 {
    let dims = vec2f(textureDimensions(refraction_depth));
    let p = vec2i(clamp(uv, vec2f(0.0), vec2f(0.9999)) * dims);
    return bitcast<f32>(textureLoad(refraction_depth, p, 0).r);
}

// A refraction sample is valid only if what it sees lies below the water: behind the surface
// (depth farther than the water's, the seed's mask) and below the water's height where that
// point is (our addition: geometry seen through a crest but standing above the water at its
// own place must not leak in either). The height is the filtered surface at the point's xz
// (the choppy shift is ignored; the 2 cm slack covers it at this scale).
fn refraction_valid(uv: vec2f, water_depth: f32) -> bool {
    let d = scene_depth_at(uv);
    if (d > water_depth) { return false; }
    if (d <= 0.0) { return true; }
    let p = world_from_uv_depth(frame, uv, d);
    let h = water.grid.w + textureSampleLevel(surface_tex, repeat_sampler, p.xz / water.tile.x, 0.0).w;
    return p.y <= h + 0.02;
}

// The texel the mask tested (nearest, not bilinear: a filtered fetch next to an object's
// edge would blend the rejected neighbour back in).
fn refraction_at(uv: vec2f) -> vec3f {
    let dims = vec2f(textureDimensions(refraction_tex));
    let p = vec2i(clamp(uv, vec2f(0.0), vec2f(0.9999)) * dims);
    return textureLoad(refraction_tex, p, 0).rgb;
}

// Which side of the animated surface this pixel's point on the near plane is on: the
// per-pixel waterline (the camera's side from the CPU when the near plane is clear of the
// water). The sum of sines has no texture to invert here: a flat surface at the height under
// the camera stands in.
fn pixel_below(uv: vec2f) -> bool {
    let side = camera_side();
    if (side != 2) { return side == 1; }
    let pn = world_from_uv_depth(frame, uv, 1.0);
    var h = frame.water_inscatter.w;
    if (!SINES) { h = water.grid.w + wave_height(displacement, pn.xz, water.tile.x, water.tile.y); }
    return pn.y < h;
}

fn project_uv(p: vec3f) -> vec3f {
    let c = frame.view_proj * vec4f(p, 1.0);
    let ndc = c.xyz / c.w;
    return vec3f(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5, select(-1.0, ndc.z, c.w > 0.0));
}

fn on_screen(uv: vec3f) -> bool {
    return uv.z > 0.0 && all(uv.xy >= vec2f(0.0)) && all(uv.xy <= vec2f(1.0));
}

// The surface seen from below (water to air, n = 1.33). Inside Snell's window: the refracted
// view of what is above the water from the frame (sky and objects), found by projecting a
// point along the refracted ray at the distance of what stands behind the surface and masked
// like the refraction from above (it must lie above the water), else the sky along the ray.
// Outside it: total internal reflection of the underwater scene, again from the frame along
// the reflected ray through the medium, fading to the medium's own colour along that ray
// where the frame has nothing. Between: Schlick's Fresnel on the transmitted angle (for
// n1 > n2 the reflectance is a function of the angle in the thinner medium).
fn from_below(world: vec3f, n: vec3f, v: vec3f, uv: vec2f, water_depth: f32, e0: vec3f) -> vec3f {
    let cos_i = clamp(dot(n, v), 0.0, 1.0);
    let depth0 = max(water.grid.w - world.y, 0.0);
    // Total internal reflection: the underwater scene along r (which goes down), found by
    // marching r through the frame's depth: 14 steps growing 1.4× from 0.2 m (to about 90 m);
    // the first point that lies behind what the frame shows there, within the step's length,
    // on geometry under the water, is what the mirror shows. No early exit (lavapipe).
    let r = reflect(-v, n);
    let dy = max(-r.y, 0.0);
    var tir = medium_inscatter(e0, depth0, dy, 1e4);
    var found = false;
    var hit = vec3f(0.0);
    var hit_s = 0.0;
    var s0 = 0.0;
    var s1 = 0.2;
    for (var i = 0u; i < 14u; i = i + 1u) {
        let p = world + r * s1;
        let puv = project_uv(p);
        if (!found && on_screen(puv)) {
            let d = scene_depth_at(puv.xy);
            // Reversed z: the point is behind the frame's surface when its depth is smaller.
            if (d > 0.0 && puv.z <= d) {
                let q = world_from_uv_depth(frame, puv.xy, d);
                if (q.y < water.grid.w && length(q - p) < (s1 - s0) * 1.5 + 0.3) {
                    found = true;
                    hit = puv;
                    hit_s = length(q - world);
                }
            }
        }
        s0 = s1;
        s1 = s1 * 1.4;
    }
    if (found) {
        let edge = min(min(hit.x, 1.0 - hit.x), min(hit.y, 1.0 - hit.y));
        let seen = medium_apply(refraction_at(hit.xy), e0, depth0, dy, hit_s);
        tir = mix(tir, seen, clamp(edge * 10.0, 0.0, 1.0));
    }
    let sin_t2 = (1.0 - cos_i * cos_i) * 1.33 * 1.33;
    if (sin_t2 >= 1.0) { return tir; }
    let cos_t = sqrt(1.0 - sin_t2);
    let t = refract(-v, n, 1.33);
    // What stands behind the surface straight on: its distance sets the projected point.
    let d_behind = scene_depth_at(uv);
    var dist = 60.0;
    if (d_behind > 0.0 && d_behind < water_depth) {
        dist = clamp(length(world_from_uv_depth(frame, uv, d_behind) - world), 0.5, 60.0);
    }
    var above = sky_radiance(normalize(vec3f(t.x, max(t.y, 0.01), t.z))) * frame.sun_color.w;
    let tuv = project_uv(world + t * dist);
    if (on_screen(tuv)) {
        let d = scene_depth_at(tuv.xy);
        var ok = d <= 0.0;
        if (!ok && d < water_depth) {
            ok = world_from_uv_depth(frame, tuv.xy, d).y >= water.grid.w - 0.02;
        }
        if (ok) { above = refraction_at(tuv.xy); }
    }
    // The sun seen through the window: a tight lobe around its direction.
    if (frame.sun_dir.w > 0.0) {
        above = above + frame.sun_color.rgb * pow(max(dot(t, frame.sun_dir.xyz), 0.0), 800.0) * 2.0;
    }
    let fr = schlick(0.02, cos_t);
    return mix(above, tir, fr);
}

@fragment
fn fs_water(in: WaterVsOut, @builtin(front_facing) front: bool) -> WaterFsOut {
    var o: WaterFsOut;
    o.colour = water_colour(in, front);
    o.motion = vec4f(own_motion(in), 1.0, 0.0);
    return o;
}

fn water_colour(in: WaterVsOut, front: bool) -> vec4f {
    let cam = frame.camera_pos.xyz;
    let to_cam = cam - in.world;
    let dist = length(to_cam);
    let v = to_cam / max(dist, 1e-4);
    let screen_uv = in.clip.xy * frame.viewport.zw;

    // Normal: FFT surface (nx, J, nz) at the grid point, filtered, plus the detail layers.
    var s = textureSample(surface_tex, repeat_sampler, in.grid / water.tile.x);
    if (SINES) { s = in.wave; }
    let j = max(s.y, 0.05);
    let sh = shore_wave(shore0, shore1, water.shore[0], water.shore[1], in.grid);
    let fft_weight = shore_fft_fade(sh.depth, water.shore[1].z);
    var slope = vec2f(-s.x, -s.z) / j * mix(0.35, 1.0, in.fade) * fft_weight
        + detail_slope(in.grid, dist) + sh.slope + interaction_at(in.grid).yz;
    var n = normalize(vec3f(-slope.x, 1.0, -slope.y));
    // The normal's change across the pixel, for the glitter's specular anti-aliasing (taken
    // here, in uniform control flow).
    let dn = mat2x3f(dpdx(n), dpdy(n));
    let height = s.w;
    let below = pixel_below(screen_uv);
    if (below) { n = -n; }

    // ---- the scene behind the surface (refraction) and the water's thickness there
    let water_depth = in.clip.z;
    let scene_d = scene_depth_at(screen_uv);
    let scene_dist = linear_depth(scene_d, frame.fog.z);
    let water_view = linear_depth(water_depth, frame.fog.z);
    let thickness = max(scene_dist - water_view, 0.0);
    var offset = n.xz * water.optics.x * clamp(thickness * 0.5, 0.0, 1.0) / max(1.0, dist * 0.05);
    if (!flag(0u)) { offset = vec2f(0.0); }
    // Mask: a perturbed sample that lands on geometry nearer than the water surface would
    // leak what stands above the water into the refraction; fall back to the straight sample.
    // When even that one sees something above the water (through a wave crest in front of
    // it), no sample is valid: the crest shows only the water's own colour (fully absorbed).
    let straight_ok = refraction_valid(screen_uv, water_depth);
    var uv_g = screen_uv + offset;
    var ok = vec3<bool>(true);
    if (!refraction_valid(uv_g, water_depth)) { uv_g = screen_uv; ok.y = straight_ok; }
    var refr: vec3f;
    if (flag(1u)) {
        // Chromatic dispersion: red bends least, blue most (offset scales 1 − k, 1, 1 + k).
        // Only where all three samples pass the mask: a channel falling back alone to
        // another sample would put a one-pixel red or blue fringe on every masked edge (the
        // posts' sparkles); there all three take green's sample (issue 12, aliasing at the
        // source).
        let k = water.optics.y;
        var uv_r = screen_uv + offset * (1.0 - k);
        var uv_b = screen_uv + offset * (1.0 + k);
        let rb_ok = refraction_valid(uv_r, water_depth) && refraction_valid(uv_b, water_depth);
        if (!rb_ok) { uv_r = uv_g; uv_b = uv_g; }
        ok = vec3<bool>(ok.y);
        refr = vec3f(refraction_at(uv_r).r, refraction_at(uv_g).g, refraction_at(uv_b).b);
    } else {
        refr = refraction_at(uv_g);
        ok = vec3<bool>(ok.y);
    }
    refr = select(vec3f(0.0), refr, ok);
    // Thickness along the (perturbed) view ray; none visible: deep.
    var thick_g = max(linear_depth(scene_depth_at(uv_g), frame.fog.z) - water_view, 0.0);
    if (!ok.y) { thick_g = 1e4; }

    // ---- light
    let sun = frame.sun_dir.xyz;
    let sun_on = frame.sun_dir.w > 0.0;
    var shadow = 1.0;
    if (sun_on) { shadow = sun_shadow_factor(in.world, vec3f(0.0, 1.0, 0.0)); }
    let sun_light = frame.sun_color.rgb * select(0.0, 1.0, sun_on) * shadow;
    let amb = frame.ambient_up.rgb * frame.sun_color.w;

    // Absorption and in-scattering toward the viewer along the ray in the water: the medium
    // (water/underwater/medium.rs), the same as `water.underwater` applies from below.
    let e0 = amb + sun_light * max(sun.y, 0.0) * 0.25;
    let deep = water.scatter.rgb * e0;
    var under = medium_apply(refr, e0, 0.0, max(v.y, 0.0), thick_g);
    // Scattering through thin crests facing the sun.
    let crest = clamp(height / max(water.misc.z, 0.01), 0.0, 1.0);
    let facing = pow(clamp(dot(-v, sun) * 0.5 + 0.5, 0.0, 1.0), 3.0);
    under = under + water.scatter.rgb * sun_light * crest * facing * water.scatter.w;

    // Reflection: planar (half resolution, blurred) or the sky along the reflected ray.
    let cos_v = max(dot(n, v), 0.0);
    let fres = schlick(0.02, cos_v);
    var refl: vec3f;
    let r = reflect(-v, n);
    if (water.optics.w > 0.5 && !below) {
        let ruv = screen_uv + n.xz * water.optics.z;
        refl = textureSampleLevel(reflection_tex, repeat_sampler, clamp(ruv, vec2f(0.001), vec2f(0.999)), 0.0).rgb;
    } else {
        refl = sky_radiance(normalize(vec3f(r.x, max(r.y, 0.01), r.z))) * frame.sun_color.w;
    }
    // Sun glitter: GGX on the wave slopes; roughness grows with distance (sub-pixel slopes).
    var spec = vec3f(0.0);
    if (sun_on && !below) {
        let h = normalize(v + sun);
        // The distance term stands for the slopes the filtered (mipmapped) normals no longer
        // hold; the normal-variance filter for what changes within the pixel.
        let a0 = clamp(water.misc.y + dist * 0.0004, 0.02, 0.5);
        let a = filtered_roughness(a0, dn[0], dn[1], frame.specular_aa.y);
        let nol = max(dot(n, sun), 0.0);
        spec = sun_light * d_ggx(max(dot(n, h), 0.0), a * a) * v_smith(cos_v + 1e-3, nol, a * a) * fres * nol;
    }
    // ---- water decals (water/decals): oil darkens the water seen into and tints the
    // reflection with a thin film's colours; their foam joins the foam below. Skipped in a
    // frame without decals (the film's arithmetic is a tenth of this pass on lavapipe).
    var decal = vec2f(0.0);
    if (water.decals.w > 0.5) {
        decal = decals_at(in.world.xz);
        let oil = clamp(decal.y, 0.0, 1.0) * select(1.0, 0.0, below);
        // The film's optical path 2·n·d·cos θt (n = 1.47, d up to 1 µm at oil = 1: thin at a
        // slick's soft edge, thick inside) in wavelengths of red, green and blue light (650,
        // 550, 450 nm); the reflection goes with the two-beam interference 1 − cos(2π·path),
        // whose fringes fade as the film grows thicker than sunlight's coherence (a few
        // wavelengths): colour bands at the rim, a grey sheen inside, around oil's higher
        // Fresnel (f0 0.036).
        let cos_t = sqrt(max(1.0 - (1.0 - cos_v * cos_v) / (1.47 * 1.47), 0.0));
        let path = 2.0 * 1.47 * oil * cos_t / vec3f(0.65, 0.55, 0.45);
        let film = 1.0 - 0.8 * exp(-path / 6.0) * cos(2.0 * PI * path);
        let fres_oil = mix(fres, schlick(0.036, cos_v), oil);
        under = under * (1.0 - 0.85 * oil);
        refl = refl * mix(vec3f(1.0), film * (fres_oil / max(fres, 1e-4)), oil);
    }
    var c: vec3f;
    if (below) {
        c = from_below(in.world, n, v, screen_uv, water_depth, e0);    } else {
        c = mix(under, refl, fres) + spec;
    }

    // ---- foam: waves (height near the maximum, J low) and the shore, 2 moving layers whose
    // offsets are perturbed by the water bump.
    if (flag(2u) || flag(3u)) {
        var amount = 0.0;
        if (flag(2u)) {
            let jj = s.y;
            let by_j = clamp((water.foam.y - jj) / 0.3, 0.0, 1.0);
            let by_h = clamp((height - water.foam.x) / max(water.misc.z - water.foam.x, 0.05), 0.0, 1.0);
            amount = max(by_j, by_h);
        }
        if (flag(3u)) {
            amount = max(amount, 1.0 - clamp(thickness / max(water.foam.z, 0.01), 0.0, 1.0));
        }
        amount = max(amount, particle_foam_at(in.world.xz));
        amount = max(amount, clamp(decal.x, 0.0, 1.0));
        // where the swell breaks: on its crests and front faces
        amount = max(amount, sh.breaking * smoothstep(-0.1, 0.25, sh.height) * water.shore[1].w);
        let t = water.fade.z;
        let bump = n.xz * 0.6;
        let f1 = textureSample(foam_tex, repeat_sampler, in.grid * 0.11 + vec2f(0.013, 0.007) * t + bump).r;
        let f2 = textureSample(foam_tex, repeat_sampler, in.grid * 0.23 - vec2f(0.009, 0.015) * t - bump).r;
        let pattern = clamp(f1 * f2 * 2.2, 0.0, 1.0);
        let foam = clamp(amount * water.foam.w * (0.35 + pattern) * pattern * 1.6, 0.0, 1.0);
        // (From below the foam is lit through itself: the same light.)
        let foam_light = sun_light * abs(n.y) / PI + amb;
        c = mix(c, vec3f(0.9) * foam_light, foam);
    }

    // ---- soft intersection with the terrain
    // (Not where the scene straight behind stands above the water: it would leak back in.)
    if (!below && straight_ok) {
        let soft = clamp(thickness / max(water.absorption.w, 1e-3), 0.0, 1.0);
        c = mix(refraction_at(screen_uv), c, soft);
    }
    let f = fog_amount(in.world);
    return vec4f(mix(c, fog_color(in.world) * frame.sun_color.w, f), 1.0);
}
