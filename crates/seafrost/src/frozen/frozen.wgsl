// Frozen surfaces: a procedural frost layer over any material (`seafrost::frozen`).
//
// Pure functions: textures and the sampler come in as arguments, so that tests can import
// this module with their own bindings. CPU twins of `freeze_coverage`,
// `snow_amount`, `frost_variation` and `glitter_value` are in `frozen/mod.rs`.
//
// The layer, after the seed (Crytek, "Frozen Surfaces", GDC 2008):
// * variation: 3 octaves of Perlin's improved noise in object space, offset and warped;
// * the freeze front: a per-pixel threshold of that noise against the object's freeze amount;
// * snow on top by the normal's up component (world or object space);
// * frozen droplets on the sides: two layers of a generated droplet texture with different
//   scales and parallax depths ("offset bump scales"), projected on the object's side planes;
// * rime: a thin white hoarfrost over everything frozen;
// * glitter: random vectors from a 2D texture, g = pow(saturate(dot(noise, view)), big), boosted
//   above a threshold for HDR bloom, lit by every light.
#define_import_path seafrost::frozen

#import seafrost::common::luma
#import seafrost::lighting::Surface
#import seafrost::noise::{frost_fbm3, fbm_sum}

// Keep in sync with `seafrost::frozen::FrostUniform`.
struct Frost {
    snow: vec4f,        // rgb linear albedo of snow, w = snow roughness
    ice: vec4f,         // rgb ice tint (droplets, rime), w = ice roughness
    snow_params: vec4f, // snow level (up component), softness, noise variation, rime amount
    drops: vec4f,       // layer repeats per metre (2), layer parallax depths in metres (2)
    drops_b: vec4f,     // droplet amount, droplet normal strength, unused, unused
    noise: vec4f,       // frequency (1/m), warp (noise cells), freeze front width, unused
    glitter: vec4f,     // exponent, threshold, HDR boost, strength
    glitter_b: vec4f,   // cell size (m) at level 0, smallest cell on screen (px), usable levels, unused
};

struct FrostInput {
    amount: f32,        // the object's frost amount now, in (0, 1]
    object_space: u32,  // 1: snow by the object's own up axis, 0: by world up
    local: vec3f,       // object-space position, as in the vertex buffer
    model: mat4x4f,     // object to world
    view: vec3f,        // unit vector from the surface to the camera, world
    geo_normal: vec3f,  // unit interpolated vertex normal, world, on the viewer's side
};

struct FrostedSurface {
    s: Surface,
    // Glitter: extra outgoing radiance per unit irradiance and N·L (HDR); 0 where none.
    glint: f32,
};

// The frozen fraction at freeze amount `a` where the variation noise is `n01` in [0, 1]: exactly
// 0 at a = 0 and exactly 1 at a = 1, the front sweeping through the noise's values in between.
fn freeze_coverage(a: f32, n01: f32, width: f32) -> f32 {
    let x = a * (1.0 + 2.0 * width) - width;
    return smoothstep(n01 - width, n01 + width, x);
}

// Snow cover from the normal's up component `up`, the variation noise `n` in [-1, 1] and the
// frozen fraction `cover`: the snow line falls from above the top (cover 0: no snow) to `level`
// (cover 1). Non-decreasing in `up` for every n and cover.
fn snow_amount(up: f32, n: f32, cover: f32, level: f32, softness: f32, variation: f32) -> f32 {
    let line = level + (1.0 - cover) * (1.0 - level + 2.0 * softness + variation);
    return smoothstep(line - softness, line + softness, up + variation * n);
}

// The noise values the layer uses from the three octaves: the freeze front's n01 in [0, 1],
// the snow line's variation and the rime's, in [-1, 1].
fn frost_variation(n: vec3f) -> vec3f {
    let n01 = clamp(fbm_sum(n) * 1.8 + 0.5, 0.0, 1.0);
    let snow = clamp(n.y + 0.5 * n.z - 0.3 * n.x, -1.0, 1.0);
    let rime = clamp(1.5 * n.z + 0.5 * n.y, -1.0, 1.0);
    return vec3f(n01, snow, rime);
}

// The seed's glitter: pow(saturate(dot(noise, view)), exponent), multiplied by `boost` above
// `threshold` so that HDR bloom picks the sparkles up.
fn glitter_value(d: f32, exponent: f32, threshold: f32, boost: f32) -> f32 {
    let g = pow(clamp(d, 0.0, 1.0), exponent);
    return select(g, g * boost, g > threshold);
}

// Droplet texel: slopes dh/du, dh/dv (per texel, decoded), height, coverage.
fn frost_drop(t: texture_2d<f32>, smp: sampler, uv: vec2f) -> vec4f {
    let d = textureSample(t, smp, uv);
    return vec4f((d.rg - 0.5) * 4.0, d.b, d.a);
}

// One glitter level: cells of `cell` metres on the plane coordinates `c`, one random vector per
// cell (texture level `level`), a round sparkle at each cell's centre.
fn frost_glitter_cell(t: texture_2d<f32>, c: vec2f, level: f32, v: vec3f, fr: Frost) -> f32 {
    let lv = u32(level);
    let cell = fr.glitter_b.x * exp2(level);
    let q = c / cell;
    let size = vec2i(textureDimensions(t, lv));
    let ij = vec2i(floor(q));
    let texel = ((ij % size) + size) % size;
    let nv = textureLoad(t, texel, i32(lv));
    let f = fract(q) - 0.5;
    // A flat-topped round sparkle, 0 at the cell's inscribed circle: continuous across cells.
    let k = smoothstep(0.5, 0.15, length(f));
    let g = glitter_value(dot(nv.xyz, v), fr.glitter.x, fr.glitter.y, fr.glitter.z);
    return g * k * (0.6 + 0.4 * nv.w);
}

// The frost layer over surface `s_in`. Call it in uniform control flow (it samples textures
// and takes derivatives); the caller skips it for objects whose amount is 0.
fn frost_layer(s_in: Surface, fi: FrostInput, fr: Frost, drops: texture_2d<f32>, glit: texture_2d<f32>, smp: sampler) -> FrostedSurface {
    var s = s_in;
    // Object frame: rotation axes and scale, so that the pattern sticks to the object and keeps
    // its size in metres whatever the object's scale.
    let m3 = mat3x3f(fi.model[0].xyz, fi.model[1].xyz, fi.model[2].xyz);
    let sc = max(vec3f(length(m3[0]), length(m3[1]), length(m3[2])), vec3f(1e-8));
    let ax = m3[0] / sc.x;
    let ay = m3[1] / sc.y;
    let az = m3[2] / sc.z;
    let to_obj = transpose(mat3x3f(ax, ay, az));
    let p = fi.local * sc;
    let n_o = to_obj * s.normal;
    let g_o = to_obj * fi.geo_normal;
    let v_o = to_obj * fi.view;
    let obj = fi.object_space == 1u;
    let up = select(s.normal.y, n_o.y, obj);
    let gup = select(fi.geo_normal.y, g_o.y, obj);

    // Variation and the freeze front.
    let var3 = frost_variation(frost_fbm3(p * fr.noise.x, fr.noise.y));
    let cover = freeze_coverage(fi.amount, var3.x, fr.noise.z);

    // Snow on top.
    let snow = snow_amount(up, var3.y, cover, fr.snow_params.x, fr.snow_params.y, fr.snow_params.z);

    // Frozen droplets on the sides: planes x (u = z) and z (u = x) of the object, v = down.
    var wpl = pow(abs(g_o.xz), vec2f(4.0));
    wpl = wpl / max(wpl.x + wpl.y, 1e-6);
    let px = vec2f(p.z, -p.y);
    let pz = vec2f(p.x, -p.y);
    // View in each plane's tangent frame, for the layers' parallax (depth below the surface).
    let ox = vec2f(v_o.z, -v_o.y) / max(abs(v_o.x), 0.35);
    let oz = vec2f(v_o.x, -v_o.y) / max(abs(v_o.z), 0.35);
    let s0 = fr.drops.x;
    let s1 = fr.drops.y;
    let d0 = fr.drops.z * s0;
    let d1 = fr.drops.w * s1;
    let shift = vec2f(0.37, 0.61);
    let mu = vec2f(-1.0, 1.0); // the second layer is mirrored in u
    let a0x = frost_drop(drops, smp, px * s0 - ox * d0);
    let a0z = frost_drop(drops, smp, pz * s0 - oz * d0);
    let a1x = frost_drop(drops, smp, (px * s1 - ox * d1) * mu + shift);
    let a1z = frost_drop(drops, smp, (pz * s1 - oz * d1) * mu + shift);
    // Height gradients back in world space (u, v axes of each plane; v points down).
    let g0 = (a0x.x * az - a0x.y * ay) * wpl.x + (a0z.x * ax - a0z.y * ay) * wpl.y;
    let g1 = (-a1x.x * az - a1x.y * ay) * wpl.x + (-a1z.x * ax - a1z.y * ay) * wpl.y;
    let m0 = a0x.w * wpl.x + a0z.w * wpl.y;
    let m1 = a1x.w * wpl.x + a1z.w * wpl.y;
    let side = 1.0 - smoothstep(0.35, 0.85, abs(gup));
    // Droplets gather in patches (the noise), never under snow.
    let patches = smoothstep(-0.45, 0.25, var3.z);
    let dw = fr.drops_b.x * side * cover * patches * (1.0 - snow);
    let drop = clamp(m0 + m1 * (1.0 - m0), 0.0, 1.0) * dw;
    let grad = (g0 + g1 * (1.0 - m0)) * dw * fr.drops_b.y;

    // Rime: white hoarfrost wherever it is frozen, in drifts (the noise), under the droplets.
    let rime = fr.snow_params.w * cover * smoothstep(-0.9, 0.35, var3.z) * (1.0 - snow);

    // Compose: colder base, rime, milky ice droplets, snow.
    var alb = mix(s.albedo, vec3f(luma(s.albedo)) * fr.ice.rgb, 0.35 * cover);
    alb = mix(alb, fr.ice.rgb * 0.85, rime);
    var rough = mix(s.roughness, 0.6, rime);
    alb = mix(alb, mix(alb, fr.ice.rgb * 0.7, 0.5), drop);
    rough = mix(rough, fr.ice.w, drop);
    var n = normalize(s.normal - grad);
    n = normalize(mix(n, fi.geo_normal, 0.7 * snow));
    alb = mix(alb, fr.snow.rgb, snow);
    rough = mix(rough, fr.snow.w, snow);
    let opaque = max(snow, rime);
    s.albedo = alb;
    s.normal = n;
    s.roughness = clamp(rough, 0.02, 1.0);
    s.metallic = s.metallic * (1.0 - opaque);
    s.reflectance = mix(s.reflectance, 0.02, max(opaque, drop));
    s.translucency = s.translucency * (1.0 - snow);

    // Glitter: cells on the plane of the dominant object axis, the level chosen so that a cell
    // covers at least `glitter_b.y` pixels, blended across levels; faded out past the last one.
    let ag = abs(g_o);
    let c2 = select(select(p.xy, p.zy, ag.x > ag.z), p.xz, ag.y > max(ag.x, ag.z));
    let fp = max(length(dpdx(p)), length(dpdy(p)));
    let raw = log2(max(fr.glitter_b.y * fp / fr.glitter_b.x, 1e-8));
    let top = fr.glitter_b.z - 1.0;
    let lod = clamp(raw, 0.0, top);
    let l0 = floor(lod);
    let l1 = min(l0 + 1.0, top);
    let gl = mix(frost_glitter_cell(glit, c2, l0, v_o, fr), frost_glitter_cell(glit, c2, l1, v_o, fr), lod - l0);
    let fade = 1.0 - clamp(raw - top, 0.0, 1.0);
    let glint = gl * fade * (snow + 0.35 * rime) * fr.glitter.w;

    var o: FrostedSurface;
    o.s = s;
    o.glint = glint;
    return o;
}

// The glitter's radiance per unit irradiance from direction l (add to `shade`).
fn frost_glint(f: FrostedSurface, l: vec3f) -> vec3f {
    return vec3f(f.glint * max(dot(f.s.normal, l), 0.0));
}
