// Group 0 of every lit pass (frame uniform, shadow maps, sky table) and the helpers that
// read it: cascaded sun shadows, point-light shadows, sky radiance, ambient, fog. A pass that
// imports any of them gets the bindings they read (and only those).
#define_import_path seafrost::scene_common

#import seafrost::common::sky_uv
#import seafrost::frame::Frame

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var sun_shadow: texture_depth_2d_array;
@group(0) @binding(2) var shadow_sampler: sampler_comparison;
@group(0) @binding(3) var point_shadow: texture_depth_2d_array;
@group(0) @binding(4) var<uniform> point_faces: array<mat4x4f, 48>;
@group(0) @binding(5) var sky_lut: texture_2d<f32>;
@group(0) @binding(6) var clamp_sampler: sampler;

// ---- shadows --------------------------------------------------------------------------------

fn sun_shadow_factor(world: vec3f, n: vec3f) -> f32 {
    let count = i32(frame.shadow.x);
    let dist = dot(world - frame.camera_pos.xyz, -vec3f(frame.view[0].z, frame.view[1].z, frame.view[2].z));
    var c = 0;
    loop {
        if (c >= count - 1 || dist < frame.cascade_far[c]) { break; }
        c = c + 1;
    }
    if (dist > frame.cascade_far[count - 1]) { return 1.0; }
    // Normal offset bias, in world units of this cascade's texels.
    let l = frame.sun_dir.xyz;
    let slope = clamp(1.0 - dot(n, l), 0.0, 1.0);
    let offset = n * frame.cascade_texel[c] * frame.shadow.z * (0.5 + 1.5 * slope);
    let lp = frame.cascade_view_proj[c] * vec4f(world + offset, 1.0);
    let uv = lp.xy * vec2f(0.5, -0.5) + 0.5;
    let depth = lp.z;
    if (any(uv < vec2f(0.0)) || any(uv > vec2f(1.0)) || depth > 1.0) { return 1.0; }
    // PCF: a 3×3 grid of hardware-filtered (bilinear) comparisons spaced by the kernel
    // radius, tent-weighted; 9 taps give a 4×4-texel-or-wider smooth penumbra.
    let spacing = max(frame.shadow.y, 0.5) * frame.shadow.w;
    var sum = 0.0;
    var wsum = 0.0;
    for (var y = -1; y <= 1; y = y + 1) {
        for (var x = -1; x <= 1; x = x + 1) {
            let w = (2.0 - abs(f32(x))) * (2.0 - abs(f32(y)));
            sum = sum + w * textureSampleCompareLevel(sun_shadow, shadow_sampler, uv + vec2f(f32(x), f32(y)) * spacing, c, depth);
            wsum = wsum + w;
        }
    }
    return sum / max(wsum, 1e-5);
}

fn point_shadow_factor(slot: i32, light_pos: vec3f, world: vec3f, n: vec3f) -> f32 {
    if (slot < 0) { return 1.0; }
    let d = world - light_pos;
    let a = abs(d);
    var face = 0;
    if (a.x >= a.y && a.x >= a.z) { face = select(1, 0, d.x > 0.0); }
    else if (a.y >= a.z) { face = select(3, 2, d.y > 0.0); }
    else { face = select(5, 4, d.z > 0.0); }
    let layer = slot * 6 + face;
    let dist = length(d);
    // Normal offset grows with distance (texel footprint of a 90° face).
    let offset = n * dist * 2.0 * frame.point_shadow.x * frame.point_shadow.y;
    let lp = point_faces[layer] * vec4f(world + offset, 1.0);
    let ndc = lp.xyz / lp.w;
    let uv = ndc.xy * vec2f(0.5, -0.5) + 0.5;
    // Four bilinear comparisons at ±½ texel: a 3×3-texel filtered footprint.
    let texel = frame.point_shadow.x;
    var sum = 0.0;
    for (var k = 0; k < 4; k = k + 1) {
        let o = vec2f(f32(k & 1) - 0.5, f32(k >> 1u) - 0.5) * texel;
        let t = clamp(uv + o, vec2f(texel * 0.5), vec2f(1.0 - texel * 0.5));
        sum = sum + textureSampleCompareLevel(point_shadow, shadow_sampler, t, layer, ndc.z);
    }
    return sum * 0.25;
}

// ---- sky helpers ----------------------------------------------------------------------------

fn sky_radiance(dir: vec3f) -> vec3f {
    return textureSampleLevel(sky_lut, clamp_sampler, sky_uv(dir), 0.0).rgb;
}

fn ambient(n: vec3f) -> vec3f {
    let up = frame.ambient_up.rgb;
    let hz = frame.ambient_horizon.rgb;
    let dn = frame.ambient_down.rgb;
    let y = n.y;
    return select(mix(hz, dn, -y), mix(hz, up, y), y >= 0.0);
}

// Air fog over the part of the way from the camera to `world` that lies above the water
// (a flat sea at the camera's surface height stands in for the waves): under the water the
// medium takes over (`seafrost::medium`, `water.underwater`).
fn fog_amount(world: vec3f) -> f32 {
    let cam = frame.camera_pos.xyz;
    var d = length(world - cam);
    if (frame.water_extinction.w > 0.5) {
        let a = cam.y - frame.water_inscatter.w;
        let b = world.y - frame.fog.y;
        if (a <= 0.0 && b <= 0.0) {
            d = 0.0;
        } else if (a > 0.0 && b < 0.0) {
            d = d * a / (a - b);
        } else if (a <= 0.0 && b > 0.0) {
            d = d * b / (b - a);
        }
    }
    return 1.0 - exp(-frame.fog.x * d);
}

fn fog_color(world: vec3f) -> vec3f {
    var dir = normalize(world - frame.camera_pos.xyz);
    dir.y = max(dir.y, 0.02);
    return sky_radiance(normalize(dir));
}

