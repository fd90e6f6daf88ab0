// Scene geometry: the depth/normal/id/velocity prepass and the multi-pass forward lighting.

#import seafrost::frozen::{Frost, FrostInput, FrostedSurface, frost_glint, frost_layer}
#import seafrost::lighting::{Surface, f_schlick, filtered_roughness, point_falloff, shade}
#import seafrost::scene_common::{ambient, fog_amount, fog_color, frame, point_shadow_factor, sky_radiance, sun_shadow_factor}
#import seafrost::medium::{camera_side, medium_apply, medium_transmittance, surface_light}

struct Object {
    model: mat4x4f,
    prev_model: mat4x4f,
    normal_matrix: mat4x4f,
    params: vec4u, // x = object id (1-based), y = flags (1 = first person)
};
@group(1) @binding(0) var<uniform> object: Object;

struct Material {
    base_color: vec4f,
    emissive: vec4f,   // rgb, w = shading model
    params: vec4f,     // roughness, metallic, f0, normal scale
    params2: vec4f,    // translucency, wrap, has normal map, alpha cutoff (mask; 0 = none)
    params3: vec4f,    // x = blend: 0 opaque, 1 mask, 2 alpha, 3 additive
};
// Read-only storage, not uniform, on purpose: the shading branches on the material (its
// shading model in `shade`, once per light, and its normal-map flag). Mesa's lavapipe 22.x
// inlines uniform-buffer values that decide branches into a new copy of the shader, compiled
// again at every draw whose uniform bindings changed and never freed; for `fs_add` that leaked
// about 1 MB per additive draw per frame. It never does that with storage-buffer loads
// (docs/RELIABILITY.md, "Memory and soak").
@group(2) @binding(0) var<storage, read> material: Material;
@group(2) @binding(1) var base_tex: texture_2d<f32>;
@group(2) @binding(2) var normal_tex: texture_2d<f32>;
@group(2) @binding(3) var mat_sampler: sampler;

struct PointLight {
    pos_radius: vec4f,
    color_shadow: vec4f, // rgb = colour · intensity, w = shadow slot (-1 = none)
};
// LIGHTS_PER_PASS (frame/uniforms.rs): 7, what one 256-byte record holds.
const BATCH_LIGHTS: u32 = 7u;
struct LightBatch {
    count: vec4u,
    lights: array<PointLight, BATCH_LIGHTS>,
};
// Read-only storage too (see `material`): the light loop runs `count` times and branches on
// each light's shadow slot. A pipeline whose first draw saw a batch with no lights, or none
// with shadows, would be recompiled at every draw.
@group(3) @binding(0) var<storage, read> batch: LightBatch;

// Frozen surfaces (frozen/frozen.wgsl): the frost settings and its generated textures.
@group(0) @binding(7) var<uniform> frost: Frost;
@group(0) @binding(8) var frost_drops: texture_2d<f32>;
@group(0) @binding(9) var frost_glitter: texture_2d<f32>;
// Set by the pipelines of frozen objects only: CPU rasterisers run a skipped branch's body
// anyway (masked SIMD), so the layer must not be in the others' code at all.
override FROST_LAYER: bool = false;
// Set by the prepass pipelines of `blend = "mask"` materials: cut where alpha < the cutoff.
override ALPHA_MASK: bool = false;
// The transparent pass's side of the water (`scene_pass::transparent`): 0 everything, 1 only
// fragments on the other side of the sea plane from the camera (drawn before the water, so
// they are refracted), 2 only those on the camera's side (drawn after it).
override CLIP_SIDE: u32 = 0u;

struct VsIn {
    @location(0) position: vec3f,
    @location(1) normal: vec3f,
    @location(2) uv: vec2f,
    @location(3) tangent: vec4f,
    @location(4) prev_position: vec3f,
};

struct VsOut {
    @invariant @builtin(position) clip: vec4f,
    @location(0) world: vec3f,
    @location(1) normal: vec3f,
    @location(2) uv: vec2f,
    @location(3) tangent: vec4f,
    @location(4) curr_clip: vec4f,
    @location(5) prev_clip: vec4f,
    @location(6) local: vec3f, // object-space position (the frost layer sticks to the object)
};

@vertex
fn vs_main(v: VsIn) -> VsOut {
    var o: VsOut;
    let world = object.model * vec4f(v.position, 1.0);
    let prev_world = object.prev_model * vec4f(v.prev_position, 1.0);
    o.world = world.xyz;
    o.clip = frame.view_proj * world;
    o.curr_clip = o.clip;
    o.prev_clip = frame.prev_view_proj * prev_world;
    o.normal = (object.normal_matrix * vec4f(v.normal, 0.0)).xyz;
    o.tangent = vec4f((object.model * vec4f(v.tangent.xyz, 0.0)).xyz, v.tangent.w);
    o.uv = v.uv;
    o.local = v.position;
    return o;
}

fn surface_normal(in: VsOut, front: bool) -> vec3f {
    var n = normalize(in.normal);
    if (!front) { n = -n; }
    if (material.params2.z > 0.5) {
        let t = normalize(in.tangent.xyz - n * dot(n, in.tangent.xyz));
        let b = cross(n, t) * in.tangent.w;
        var m = textureSample(normal_tex, mat_sampler, in.uv).xyz * 2.0 - 1.0;
        m = vec3f(m.xy * material.params.w, m.z);
        n = normalize(t * m.x + b * m.y + n * m.z);
    }
    return n;
}

struct PrepassOut {
    @location(0) normal: vec4f,   // world normal, roughness
    @location(1) id: u32,         // object id, 0 = sky
    @location(2) velocity: vec2f, // screen-space uv motion since the previous frame
};

@fragment
fn fs_prepass(in: VsOut, @builtin(front_facing) front: bool) -> PrepassOut {
    var o: PrepassOut;
    if (ALPHA_MASK) {
        let a = textureSample(base_tex, mat_sampler, in.uv).a * material.base_color.a;
        if (a < material.params2.w) { discard; }
    }
    // The frost layer's normal is not evaluated here: on CPU rasterisers a skipped branch
    // still costs its whole body (masked SIMD execution), which made this pass 100× slower.
    o.normal = vec4f(surface_normal(in, front), material.params.x);
    o.id = object.params.x;
    let c = in.curr_clip.xy / in.curr_clip.w;
    let p = in.prev_clip.xy / in.prev_clip.w;
    o.velocity = (c - p) * vec2f(0.5, -0.5);
    return o;
}

// ---- lighting -------------------------------------------------------------------------------

fn material_surface(in: VsOut, front: bool) -> Surface {
    var s: Surface;
    let base = textureSample(base_tex, mat_sampler, in.uv) * material.base_color;
    s.albedo = base.rgb;
    s.normal = surface_normal(in, front);
    s.roughness = clamp(material.params.x, 0.02, 1.0);
    s.metallic = material.params.y;
    s.reflectance = material.params.z;
    s.model = u32(material.emissive.w);
    s.translucency = material.params2.x;
    s.wrap = material.params2.y;
    return s;
}

// The material with the frost layer on top where the object is frozen (amount in params.z,
// snow space in flag bit 1). Amount 0 skips the layer: the surface is the material's, exactly.
fn frosted_surface(in: VsOut, front: bool) -> FrostedSurface {
    var o: FrostedSurface;
    o.s = material_surface(in, front);
    o.glint = 0.0;
    let amount = bitcast<f32>(object.params.z);
    if (FROST_LAYER && amount > 0.0) {
        var fi: FrostInput;
        fi.amount = amount;
        fi.object_space = (object.params.y >> 1u) & 1u;
        fi.local = in.local;
        fi.model = object.model;
        fi.view = normalize(frame.camera_pos.xyz - in.world);
        fi.geo_normal = normalize(in.normal) * select(-1.0, 1.0, front);
        o = frost_layer(o.s, fi, frost, frost_drops, frost_glitter, mat_sampler);
    }
    return o;
}

// The lit surface: the material, the frost layer, and the roughness widened where the normal
// changes within the pixel (geometric specular anti-aliasing, `filtered_roughness`; strength
// `frame.specular_aa.x`, `[render.antialiasing] specular` with `specular_materials`). Called from the entry points, in uniform
// control flow (screen derivatives).
fn lit_surface(in: VsOut, front: bool) -> FrostedSurface {
    var o = frosted_surface(in, front);
    let n = o.s.normal;
    o.s.roughness = filtered_roughness(o.s.roughness, dpdx(n), dpdy(n), frame.specular_aa.x);
    return o;
}

// The lights of the current batch whose sphere holds `world`, one bit each. The light loops
// below run over these bits, not over the batch: a loop ends when none of its SIMD lanes has a
// light left, so pixels that no light reaches (most of the island's) skip the shading and the
// shadow lookups. A loop over the batch with `continue` for the lights out of reach gave the
// same image, but a CPU rasteriser runs a branch's body for all lanes (masked), so every pixel
// paid for every light of its batch: `scene.opaque` on the island 231 ms at 1280×720, 93 ms
// with no point lights (docs/PERFORMANCE.md).
fn reaching(world: vec3f) -> u32 {
    var m = 0u;
    let count = min(batch.count.x, BATCH_LIGHTS);
    for (var i = 0u; i < count; i = i + 1u) {
        let pl = batch.lights[i];
        let d = pl.pos_radius.xyz - world;
        let r = pl.pos_radius.w;
        m = m | select(0u, 1u << i, dot(d, d) < r * r);
    }
    return m;
}

fn batch_lights(fs: FrostedSurface, world: vec3f, v: vec3f) -> vec3f {
    let s = fs.s;
    var sum = vec3f(0.0);
    var m = reaching(world);
    while (m != 0u) {
        let i = firstTrailingBit(m);
        m = m & (m - 1u);
        let pl = batch.lights[i];
        let d = pl.pos_radius.xyz - world;
        let d2 = dot(d, d);
        let r = pl.pos_radius.w;
        let l = d * inverseSqrt(max(d2, 1e-8));
        let atten = point_falloff(d2, r);
        let sh = point_shadow_factor(i32(pl.color_shadow.w), pl.pos_radius.xyz, world, s.normal);
        sum = sum + (shade(s, v, l) + frost_glint(fs, l)) * pl.color_shadow.rgb * atten * sh;
    }
    return sum;
}

@fragment
fn fs_base(in: VsOut, @builtin(front_facing) front: bool) -> @location(0) vec4f {
    let fsurf = lit_surface(in, front);
    let s = fsurf.s;
    let v = normalize(frame.camera_pos.xyz - in.world);
    var c = material.emissive.rgb;
    // Sun.
    if (frame.sun_dir.w > 0.0) {
        let l = frame.sun_dir.xyz;
        let sh = sun_shadow_factor(in.world, s.normal);
        c = c + (shade(s, v, l) + frost_glint(fsurf, l)) * frame.sun_color.rgb * sh;
    }
    // Sky ambient: diffuse hemisphere plus a fresnel-weighted sky reflection.
    let amb = ambient(s.normal) * frame.sun_color.w;
    let diffuse_k = select(1.0 - s.metallic, 1.0, s.model == 2u);
    c = c + s.albedo * amb * diffuse_k;
    let r = reflect(-v, s.normal);
    let nov = max(dot(s.normal, v), 0.0);
    let f0 = mix(vec3f(s.reflectance), s.albedo, s.metallic);
    let fr = f_schlick(f0, nov) * (1.0 - s.roughness) * (1.0 - s.roughness);
    c = c + fr * sky_radiance(normalize(vec3f(r.x, max(r.y, 0.0), r.z))) * frame.sun_color.w;
    // The first batch of point lights.
    c = c + batch_lights(fsurf, in.world, v);
    // Cut-outs where no prepass ran first (the planar reflection's pipelines for masks).
    if (ALPHA_MASK) {
        let a = textureSample(base_tex, mat_sampler, in.uv).a * material.base_color.a;
        if (a < material.params2.w) { discard; }
    }
    let f = fog_amount(in.world);
    return vec4f(mix(c, fog_color(in.world) * frame.sun_color.w, f), 1.0);
}

// Further batches of 7 lights, blended additively.
@fragment
fn fs_add(in: VsOut, @builtin(front_facing) front: bool) -> @location(0) vec4f {
    let fsurf = lit_surface(in, front);
    let v = normalize(frame.camera_pos.xyz - in.world);
    let c = batch_lights(fsurf, in.world, v);
    return vec4f(c * (1.0 - fog_amount(in.world)), 1.0);
}

// ---- blended surfaces (`scene_pass::transparent`) -------------------------------------------

// Whether this pass leaves the fragment to the other one (`CLIP_SIDE`).
fn clipped(world: vec3f) -> bool {
    let level = frame.fog.y;
    let same = (frame.camera_pos.y >= level) == (world.y >= level);
    return (CLIP_SIDE == 1u && same) || (CLIP_SIDE == 2u && !same);
}

// The light a blended surface sends toward the eye, premultiplied: `diffuse · α + specular`
// (the surface's own light is as opaque as the surface; its reflections are not: glass at
// opacity 0.1 still mirrors the sun, as Unity HDRP's "preserve specular lighting"), then fog
// above the water or the medium below it. `alpha`: what the surface hides of what is behind
// it, which the air or water in front of it lights instead (0 for additive surfaces, which hide
// nothing).
fn toward_eye(diffuse: vec3f, specular: vec3f, alpha: f32, world: vec3f) -> vec3f {
    let c = diffuse * alpha + specular;
    let cam = frame.camera_pos.xyz;
    if (camera_side() == 1 && world.y < frame.fog.y) {
        // Both under the water: the medium along the whole way (water.underwater's model).
        let ray = world - cam;
        let s = length(ray);
        let dy = -ray.y / max(s, 1e-6);
        let d0 = max(frame.water_inscatter.w - cam.y, 0.0);
        return c * medium_transmittance(s)
            + (medium_apply(vec3f(0.0), surface_light(), d0, dy, s)) * alpha;
    }
    let f = fog_amount(world);
    return c * (1.0 - f) + fog_color(world) * frame.sun_color.w * f * alpha;
}

// The specular part of `shade` (the same lobe on a black surface; exact for dielectrics, and
// for metals the base colour tints it, as `shade` does).
fn shade_specular(s: Surface, v: vec3f, l: vec3f) -> vec3f {
    var black = s;
    black.albedo = vec3f(0.0);
    let spec = shade(black, v, l);
    return select(spec, shade(s, v, l), s.metallic > 0.0);
}

// Point lights of the current batch on a blended surface: (diffuse, specular).
fn batch_lights_split(s: Surface, world: vec3f, v: vec3f) -> array<vec3f, 2> {
    var diffuse = vec3f(0.0);
    var specular = vec3f(0.0);
    var m = reaching(world);
    while (m != 0u) {
        let i = firstTrailingBit(m);
        m = m & (m - 1u);
        let pl = batch.lights[i];
        let d = pl.pos_radius.xyz - world;
        let d2 = dot(d, d);
        let r = pl.pos_radius.w;
        let l = d * inverseSqrt(max(d2, 1e-8));
        let k = pl.color_shadow.rgb * point_falloff(d2, r)
            * point_shadow_factor(i32(pl.color_shadow.w), pl.pos_radius.xyz, world, s.normal);
        let all = shade(s, v, l) * k;
        let spec = shade_specular(s, v, l) * k;
        diffuse = diffuse + all - spec;
        specular = specular + spec;
    }
    return array<vec3f, 2>(diffuse, specular);
}

// The base of a blended surface: emissive, sun with shadows, sky ambient and reflection, the
// first 7 point lights, then fog or the medium (`toward_eye`); premultiplied by alpha (the
// pipelines blend `One, OneMinusSrcAlpha` for alpha materials and `One, One` for additive
// ones, whose light is all scaled by alpha).
@fragment
fn fs_transparent(in: VsOut, @builtin(front_facing) front: bool) -> @location(0) vec4f {
    let fsurf = lit_surface(in, front);
    let s = fsurf.s;
    let alpha = textureSample(base_tex, mat_sampler, in.uv).a * material.base_color.a;
    let v = normalize(frame.camera_pos.xyz - in.world);
    var diffuse = material.emissive.rgb;
    var specular = vec3f(0.0);
    if (frame.sun_dir.w > 0.0) {
        let l = frame.sun_dir.xyz;
        let k = frame.sun_color.rgb * sun_shadow_factor(in.world, s.normal);
        let spec = shade_specular(s, v, l) * k;
        diffuse = diffuse + shade(s, v, l) * k - spec;
        specular = specular + spec;
    }
    let amb = ambient(s.normal) * frame.sun_color.w;
    let diffuse_k = select(1.0 - s.metallic, 1.0, s.model == 2u);
    diffuse = diffuse + s.albedo * amb * diffuse_k;
    let r = reflect(-v, s.normal);
    let nov = max(dot(s.normal, v), 0.0);
    let f0 = mix(vec3f(s.reflectance), s.albedo, s.metallic);
    let fr = f_schlick(f0, nov) * (1.0 - s.roughness) * (1.0 - s.roughness);
    specular = specular + fr * sky_radiance(normalize(vec3f(r.x, max(r.y, 0.0), r.z))) * frame.sun_color.w;
    let lights = batch_lights_split(s, in.world, v);
    diffuse = diffuse + lights[0];
    specular = specular + lights[1];
    let additive = material.params3.x > 2.5;
    // Additive surfaces: all their light scaled by alpha, hiding nothing.
    let out = select(
        toward_eye(diffuse, specular, alpha, in.world),
        toward_eye(diffuse + specular, vec3f(0.0), alpha, in.world) - fog_hidden(alpha, in.world),
        additive,
    );
    if (clipped(in.world)) { discard; }
    return vec4f(out, select(alpha, 0.0, additive));
}

// What `toward_eye` adds for the air or water a surface hides (removed for additive surfaces).
fn fog_hidden(alpha: f32, world: vec3f) -> vec3f {
    return toward_eye(vec3f(0.0), vec3f(0.0), alpha, world);
}

// Further batches of 7 lights on a blended surface, added (`One, One`).
@fragment
fn fs_transparent_add(in: VsOut, @builtin(front_facing) front: bool) -> @location(0) vec4f {
    let fsurf = lit_surface(in, front);
    let alpha = textureSample(base_tex, mat_sampler, in.uv).a * material.base_color.a;
    let v = normalize(frame.camera_pos.xyz - in.world);
    let lights = batch_lights_split(fsurf.s, in.world, v);
    let additive = material.params3.x > 2.5;
    let spec = select(lights[1], vec3f(0.0), additive);
    let diff = select(lights[0], lights[0] + lights[1], additive);
    let c = toward_eye(diff, spec, alpha, in.world) - fog_hidden(alpha, in.world);
    if (clipped(in.world)) { discard; }
    return vec4f(c, 0.0);
}
