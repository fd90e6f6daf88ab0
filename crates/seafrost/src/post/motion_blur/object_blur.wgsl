// Object motion blur (the seed's OMB): velocity pass, 8× smaller velocity mask, separable
// dilation, and the gather with instance ids and an alpha blend mask.
// Keep the uniforms in sync with `object.rs`.

#import seafrost::common::{FullscreenOut, fullscreen_vertex, ign}
#import seafrost::frame::Frame

// ---- step 1: the velocity pass (moving objects only, against the prepass depth) -----------

// Keep in sync with `render::frame::ObjectUniform`.
struct BlurObject {
    model: mat4x4f,
    prev_model: mat4x4f,
    normal_matrix: mat4x4f,
    params: vec4u, // x = instance id (drawable index + 1)
};

struct VelocityParams {
    params: vec4f, // x shutter ratio, y threshold (px), z width, w height
};

@group(0) @binding(0) var<uniform> frame: Frame;
@group(1) @binding(0) var<uniform> object: BlurObject;
@group(2) @binding(0) var<uniform> vp: VelocityParams;

struct VelIn {
    @location(0) position: vec3f,
    @location(4) prev_position: vec3f,
};

struct VelOut {
    // Same expression as the prepass (scene.wgsl), so depths match exactly.
    @invariant @builtin(position) clip: vec4f,
    @location(0) curr: vec4f,
    @location(1) prev: vec4f,
};

@vertex
fn vs_velocity(v: VelIn) -> VelOut {
    var o: VelOut;
    let world = object.model * vec4f(v.position, 1.0);
    let prev_world = object.prev_model * vec4f(v.prev_position, 1.0);
    o.clip = frame.view_proj * world;
    o.curr = o.clip;
    o.prev = frame.prev_view_proj * prev_world;
    return o;
}

// xy = screen velocity × shutter (uv units, the blur vector), z = view depth (m),
// w = instance id. Under the threshold the velocity is 0 but the id stays: the pixel belongs
// to a moving object, so camera blur must leave it alone. FP16 holds integers exactly up to
// 2048: ids wrap into 1..=2047, so in scenes with more drawables two objects 2047 apart share
// an id (they then do not mask each other's blur where they overlap on screen).
// A drawable id (0 = none) as the velocity target stores it: wrapped into 0..=2047, exact in FP16.
fn blur_id(id: u32) -> f32 {
    if (id == 0u) { return 0.0; }
    return f32(1u + (id - 1u) % 2047u);
}

@fragment
fn fs_velocity(in: VelOut) -> @location(0) vec4f {
    let c = in.curr.xy / in.curr.w;
    let p = in.prev.xy / max(in.prev.w, 1e-6);
    var v = (c - p) * vec2f(0.5, -0.5) * vp.params.x;
    if (length(v * vp.params.zw) < vp.params.y) {
        v = vec2f(0.0);
    }
    return vec4f(v, in.curr.w, blur_id(object.params.x));
}

// ---- steps 2-4: full-screen passes ----------------------------------------------------------

struct BlurPass {
    // mask blur: dir.xy, radius (texels), sigma | dilate: dir.xy, step (px), taps per side |
    // gather: taps, unused, jitter, pass index
    a: vec4f,
    // x camera near plane, y max blur length (px), z 1 = write the composite, 0 = the layer
    b: vec4f,
    viewport: vec4f, // full-resolution width, height, 1/width, 1/height
};

@group(0) @binding(1) var<uniform> ob: BlurPass;
@group(0) @binding(2) var vel_tex: texture_2d<f32>;
@group(0) @binding(3) var mask_tex: texture_2d<f32>;
@group(0) @binding(4) var depth_tex: texture_2d<f32>; // Depth32Float read as unfilterable float (GL has no textureLoad on depth)
@group(0) @binding(5) var id_tex: texture_2d<u32>;
@group(0) @binding(6) var colour_tex: texture_2d<f32>;
@group(0) @binding(7) var background_tex: texture_2d<f32>;
@group(0) @binding(8) var layer_tex: texture_2d<f32>;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut {
    return fullscreen_vertex(i);
}

fn view_dist(p: vec2i) -> f32 {
    return ob.b.x / max(textureLoad(depth_tex, p, 0).r, 1e-12);
}

fn full_size() -> vec2i {
    return vec2i(ob.viewport.xy);
}

// Step 2a: the largest velocity length (px) of each 8×8 block.
@fragment
fn fs_mask_down(in: FullscreenOut) -> @location(0) vec4f {
    let size = full_size();
    let base = vec2i(in.position.xy) * 8;
    var m = 0.0;
    for (var y = 0; y < 8; y = y + 1) {
        for (var x = 0; x < 8; x = x + 1) {
            let q = base + vec2i(x, y);
            if (q.x < size.x && q.y < size.y) {
                m = max(m, length(textureLoad(vel_tex, q, 0).xy * ob.viewport.xy));
            }
        }
    }
    return vec4f(m, 0.0, 0.0, 1.0);
}

// Step 2b: one direction of the separable Gaussian over the mask.
@fragment
fn fs_mask_blur(in: FullscreenOut) -> @location(0) vec4f {
    let p = vec2i(in.position.xy);
    let size = vec2i(textureDimensions(mask_tex));
    let dir = vec2i(ob.a.xy);
    let r = i32(ob.a.z);
    let s2 = 2.0 * ob.a.w * ob.a.w;
    var sum = 0.0;
    var wsum = 0.0;
    for (var k = -r; k <= r; k = k + 1) {
        let q = p + dir * k;
        let w = exp(-f32(k * k) / s2);
        wsum = wsum + w;
        if (all(q >= vec2i(0)) && all(q < size)) {
            sum = sum + w * textureLoad(mask_tex, q, 0).x;
        }
    }
    return vec4f(sum / wsum, 0.0, 0.0, 1.0);
}

// Step 3: one of the 4 dilation passes (seed: "Dilation shader sample").
@fragment
fn fs_dilate(in: FullscreenOut) -> @location(0) vec4f {
    let p = vec2i(in.position.xy);
    let c = textureLoad(vel_tex, p, 0);
    let m = textureLoad(mask_tex, p / 8, 0).x;
    // Skip when the centre has velocity or nothing can reach it.
    if (m == 0.0 || dot(c.xy, c.xy) > 0.0) {
        return c;
    }
    let size = full_size();
    let dist = view_dist(p);
    let dir = vec2i(ob.a.xy);
    let step = i32(ob.a.z);
    let n = i32(ob.a.w);
    var best = c;
    var best_z = 3.0e38;
    for (var k = 1; k <= n; k = k + 1) {
        for (var sgn = -1; sgn <= 1; sgn = sgn + 2) {
            let q = p + dir * (k * step * sgn);
            if (any(q < vec2i(0)) || any(q >= size)) {
                continue;
            }
            let o = textureLoad(vel_tex, q, 0);
            let len = min(length(o.xy * ob.viewport.xy), ob.b.y);
            // Dilate only where the world behind is deeper than the moving surface, only as
            // far as that surface's (centred) smear reaches, and keep the nearest surface.
            if (len > 0.0 && dist > o.z && f32(k * step) <= 0.5 * len + f32(step) && o.z < best_z) {
                best = o;
                best_z = o.z;
            }
        }
    }
    return best;
}

fn clamp_len(v: vec2f) -> vec2f {
    let len = length(v * ob.viewport.xy);
    if (len > ob.b.y) {
        return v * (ob.b.y / len);
    }
    return v;
}

fn tap(uv: vec2f, v: vec2f, u: f32) -> vec2i {
    let q = uv + v * u;
    return clamp(vec2i(floor(q * ob.viewport.xy)), vec2i(0), full_size() - 1);
}

// Taps of the first gather pass for a blur of `len` pixels: about one per pixel, at most N.
fn first_taps(len: f32) -> u32 {
    return u32(clamp(ceil(len), 1.0, ob.a.x));
}

fn same_object(p: vec2i, obj: f32) -> bool {
    return blur_id(textureLoad(id_tex, p, 0).x) == obj;
}

// Step 4, first pass: N taps along the clamped velocity. Writes either the composite
// (smear over the scene) or the premultiplied smear layer and its coverage (alpha) for the
// refining pass.
@fragment
fn fs_gather(in: FullscreenOut) -> @location(0) vec4f {
    let p = vec2i(in.position.xy);
    let bg = textureLoad(colour_tex, p, 0);
    let composite = ob.b.z > 0.5;
    let dv = textureLoad(vel_tex, p, 0);
    let m = textureLoad(mask_tex, p / 8, 0).x;
    if (m == 0.0 || dot(dv.xy, dv.xy) == 0.0) {
        return select(vec4f(0.0), bg, composite);
    }
    let v = clamp_len(dv.xy);
    let obj = dv.w;
    let own = same_object(p, obj);
    let cd = view_dist(p);
    let uv = (vec2f(p) + 0.5) * ob.viewport.zw;
    // Adaptive tap count: about one per pixel of blur, at most `taps`.
    let n = first_taps(length(v * ob.viewport.xy));
    let j = mix(0.5, ign(vec2f(p) + ob.a.w * vec2f(5.588238, 3.129371)), ob.a.z);
    var acc = vec3f(0.0);
    var cov = 0.0;
    for (var i = 0u; i < n; i = i + 1u) {
        let q = tap(uv, v, (f32(i) + j) / f32(n) - 0.5);
        let hit = same_object(q, obj);
        let col = textureLoad(colour_tex, q, 0).rgb;
        if (own) {
            // Taps on other, nearer surfaces would leak them onto the object: use the centre.
            if (!hit && view_dist(q) < cd * 0.99) {
                acc = acc + bg.rgb;
            } else {
                acc = acc + col;
            }
        } else if (hit) {
            acc = acc + col;
            cov = cov + 1.0;
        }
    }
    let layer = acc / f32(n);
    let c = select(cov / f32(n), 1.0, own);
    if (composite) {
        return vec4f(layer + (1.0 - c) * bg.rgb, bg.a);
    }
    return vec4f(layer, c);
}

fn layer_composite(q: vec2i) -> vec3f {
    let l = textureLoad(layer_tex, q, 0);
    return l.rgb + (1.0 - l.a) * textureLoad(background_tex, q, 0).rgb;
}

// Step 4, refining pass: N taps over 1/N of the velocity, from the first pass's layer
// (N·N virtual taps). Only where the first pass's taps were over a pixel apart.
@fragment
fn fs_refine(in: FullscreenOut) -> @location(0) vec4f {
    let p = vec2i(in.position.xy);
    let composite = ob.b.z > 0.5;
    let l0 = textureLoad(layer_tex, p, 0);
    let bg = textureLoad(background_tex, p, 0);
    let dv = textureLoad(vel_tex, p, 0);
    let m = textureLoad(mask_tex, p / 8, 0).x;
    let v = clamp_len(dv.xy);
    let len = length(v * ob.viewport.xy);
    // Refine only where the first pass's taps were over a pixel apart; span the gap between
    // them with about one tap per pixel.
    let n1 = first_taps(len);
    let gap = len / f32(n1);
    if (m == 0.0 || gap <= 1.0) {
        return select(l0, vec4f(l0.rgb + (1.0 - l0.a) * bg.rgb, bg.a), composite);
    }
    let n = u32(clamp(ceil(gap), 1.0, ob.a.x));
    let obj = dv.w;
    let own = same_object(p, obj);
    let cd = view_dist(p);
    let uv = (vec2f(p) + 0.5) * ob.viewport.zw;
    let span = 1.0 / f32(n1);
    let j = mix(0.5, ign(vec2f(p) + ob.a.w * vec2f(5.588238, 3.129371)), ob.a.z);
    var acc = vec3f(0.0);
    var cov = 0.0;
    let centre = l0.rgb + (1.0 - l0.a) * bg.rgb;
    for (var i = 0u; i < n; i = i + 1u) {
        let q = tap(uv, v, span * ((f32(i) + j) / f32(n) - 0.5));
        if (own) {
            if (!same_object(q, obj) && view_dist(q) < cd * 0.99) {
                acc = acc + centre;
            } else {
                acc = acc + layer_composite(q);
            }
        } else {
            let l = textureLoad(layer_tex, q, 0);
            acc = acc + l.rgb;
            cov = cov + l.a;
        }
    }
    let layer = acc / f32(n);
    let c = select(cov / f32(n), 1.0, own);
    if (composite) {
        return vec4f(layer + (1.0 - c) * bg.rgb, bg.a);
    }
    return vec4f(layer, c);
}

// Premultiplied smear layer over the scene (blend: One, OneMinusSrcAlpha), when the scene is
// the target being written.
@fragment
fn fs_composite(in: FullscreenOut) -> @location(0) vec4f {
    return textureLoad(layer_tex, vec2i(in.position.xy), 0);
}
