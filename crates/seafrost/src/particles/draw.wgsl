// particles.draw: camera-facing sprites, six vertices each from the vertex index, one
// instance per live particle (the lists particles.simulate wrote), softened against the depth
// of the opaque scene and the water (soft particles), lit by the sun with its cascaded shadow
// and the sky's ambient, fogged like the scene. The output is premultiplied: the additive
// pipeline blends One + One, the alpha one One + (1 − src alpha).
#import seafrost::frame::linear_depth
#import seafrost::scene_common::{ambient, fog_amount, fog_color, frame, sun_shadow_factor}

@group(1) @binding(0) var depth_tex: texture_2d<f32>;

// Lorach's contrast exponent (cpu::SOFT_POWER).
const SOFT_POWER: f32 = 2.0;
const PI: f32 = 3.14159265359;

struct VsIn {
    @builtin(vertex_index) vi: u32,
    @location(0) pos_size: vec4f,
    @location(1) color: vec4f,
    @location(2) misc: vec4f,
};

struct VsOut {
    @builtin(position) clip: vec4f,
    // sprite coordinates in [-1, 1]²
    @location(0) q: vec2f,
    @location(1) color: vec4f,
    @location(2) misc: vec4f,
    @location(3) world: vec3f,
    // view distance along the camera's axis (what linear_depth of the depth buffer gives)
    @location(4) view_z: f32,
};

@vertex
fn vs_sprite(in: VsIn) -> VsOut {
    var corners = array<vec2f, 6>(
        vec2f(-1.0, -1.0), vec2f(1.0, -1.0), vec2f(1.0, 1.0),
        vec2f(-1.0, -1.0), vec2f(1.0, 1.0), vec2f(-1.0, 1.0),
    );
    let c = corners[in.vi % 6u];
    // camera right and up: the view matrix's first two rows
    let right = vec3f(frame.view[0].x, frame.view[1].x, frame.view[2].x);
    let up = vec3f(frame.view[0].y, frame.view[1].y, frame.view[2].y);
    let fwd = -vec3f(frame.view[0].z, frame.view[1].z, frame.view[2].z);
    // each sprite turned by its own angle (the smoke's lumps differ)
    let a = in.misc.w * 6.28318530718;
    let rc = vec2f(c.x * cos(a) - c.y * sin(a), c.x * sin(a) + c.y * cos(a));
    let half = 0.5 * in.pos_size.w;
    let world = in.pos_size.xyz + (right * rc.x + up * rc.y) * half;
    var out: VsOut;
    out.clip = frame.view_proj * vec4f(world, 1.0);
    out.q = c;
    out.color = in.color;
    out.misc = in.misc;
    out.world = world;
    out.view_z = dot(world - frame.camera_pos.xyz, fwd);
    return out;
}

fn contrast(x_in: f32, p: f32) -> f32 {
    let x = clamp(x_in, 0.0, 1.0);
    if (x < 0.5) {
        return 0.5 * pow(2.0 * x, p);
    }
    return 1.0 - 0.5 * pow(2.0 * (1.0 - x), p);
}

// cpu::soft_fade
fn soft_fade(scene: f32, particle: f32, distance: f32) -> f32 {
    let d = scene - particle;
    if (distance <= 0.0) {
        return select(0.0, 1.0, d > 0.0);
    }
    return contrast(d / distance, SOFT_POWER);
}

fn hash2(i: f32, j: f32) -> f32 {
    let v = pcg(u32(i32(i)) * 73856093u ^ u32(i32(j)) * 19349663u);
    return f32(v >> 8u) / 16777216.0;
}

fn pcg(v: u32) -> u32 {
    let s = v * 747796405u + 2891336453u;
    let w = ((s >> ((s >> 28u) + 4u)) ^ s) * 277803737u;
    return (w >> 22u) ^ w;
}

fn value_noise(x: f32, y: f32) -> f32 {
    let xi = floor(x);
    let yi = floor(y);
    let fx = x - xi;
    let fy = y - yi;
    let sx = fx * fx * (3.0 - 2.0 * fx);
    let sy = fy * fy * (3.0 - 2.0 * fy);
    let a = hash2(xi, yi) + (hash2(xi + 1.0, yi) - hash2(xi, yi)) * sx;
    let b = hash2(xi, yi + 1.0) + (hash2(xi + 1.0, yi + 1.0) - hash2(xi, yi + 1.0)) * sx;
    return a + (b - a) * sy;
}

// cpu::smoke_noise
fn smoke_noise(q: vec2f, r: f32) -> f32 {
    var sum = 0.0;
    var amp = 0.5;
    var f = 2.5;
    for (var o = 0u; o < 2u; o = o + 1u) {
        let x = q.x * f + r * 17.0 + f32(o) * 5.3;
        let y = q.y * f + r * 31.0;
        sum = sum + amp * value_noise(x, y);
        amp = amp * 0.5;
        f = f * 2.0;
    }
    return sum / 0.75;
}

// cpu::sprite_alpha
fn sprite_alpha(sprite: f32, q: vec2f, r: f32) -> f32 {
    let r2 = dot(q, q);
    let blob = max(1.0 - r2, 0.0);
    if (sprite < 0.5) {
        return blob * blob;
    }
    let n = smoke_noise(q, r);
    return clamp(blob * (0.55 + 0.9 * n), 0.0, 1.0) * sqrt(blob);
}

struct SpriteOut {
    @location(0) colour: vec4f,
    // the sprite's alpha: blended as src + dst (1 − src), the union of the sprites' coverage
    // (particles/coverage.rs, TAA's reactive mask)
    @location(1) coverage: vec4f,
};

@fragment
fn fs_sprite(in: VsOut) -> SpriteOut {
    let px = vec2i(in.clip.xy);
    let d = textureLoad(depth_tex, px, 0).r;
    let scene = linear_depth(d, frame.fog.z);
    let fade = soft_fade(scene, in.view_z, in.misc.x);
    let alpha = sprite_alpha(in.misc.z, in.q, in.misc.w) * in.color.a * fade;
    // Light: a sphere-like normal across the sprite, wrapped diffuse of the sun (light seen
    // through a thin cloud, not only on its lit side) with the cascaded shadow at the
    // particle, and the hemisphere ambient.
    let right = vec3f(frame.view[0].x, frame.view[1].x, frame.view[2].x);
    let up = vec3f(frame.view[0].y, frame.view[1].y, frame.view[2].y);
    let to_eye = normalize(frame.camera_pos.xyz - in.world);
    let n = normalize(right * in.q.x + up * in.q.y + to_eye * sqrt(max(1.0 - dot(in.q, in.q), 0.0)) + vec3f(0.0, 1e-4, 0.0));
    var light = ambient(n) * frame.sun_color.w;
    if (frame.sun_dir.w > 0.0) {
        let l = frame.sun_dir.xyz;
        let wrap = max((dot(n, l) + 0.6) / 1.6, 0.0);
        light = light + frame.sun_color.rgb * (wrap / PI) * sun_shadow_factor(in.world, n);
    }
    let lit = in.misc.y;
    var c = mix(in.color.rgb, in.color.rgb * light, lit);
    // Fog like the scene's: over for the alpha list, dimmed for the additive one (its alpha
    // goes to 0 in the blend, so the sum is the same formula).
    let f = fog_amount(in.world);
    c = mix(c, fog_color(in.world) * frame.sun_color.w * lit, f);
    var o: SpriteOut;
    o.colour = vec4f(c * alpha, alpha);
    o.coverage = vec4f(alpha);
    return o;
}
