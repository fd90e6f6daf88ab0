// Shading models and light falloff. CPU twins live in `render/lighting.rs`; tests compare them.
#define_import_path seafrost::lighting

#import seafrost::common::PI

// Point light falloff: inverse square windowed to zero at the radius (Karis 2013).
fn point_falloff(dist2: f32, radius: f32) -> f32 {
    let r = dist2 / (radius * radius);
    let w = clamp(1.0 - r * r, 0.0, 1.0);
    return w * w / max(dist2, 1e-4);
}

// Geometric specular anti-aliasing (Tokuyoshi & Kaplanyan, "Improved Geometric Specular
// Antialiasing", I3D 2019; the isotropic form of their JCGT 2021 listing): the normal's change
// across the pixel footprint (its screen derivatives) is a variance of the normal
// distribution, added to α² = roughness⁴ (α² = 2 × the slope variance) and clamped at
// κ = 0.18, so that a highlight narrower than a pixel widens to the pixel instead of
// flickering between pixels. The pixel filter's variance is a box's, σ² = 1/12 (the paper
// uses a Gaussian of σ² = 1/(2π), about twice as wide; our ground truth, `--supersample`,
// averages a box). `strength` scales the added variance (0: off). CPU twin:
// `lighting::filtered_roughness`.
fn filtered_roughness(roughness: f32, dndx: vec3f, dndy: vec3f, strength: f32) -> f32 {
    let a = roughness * roughness;
    let kernel = 2.0 * (1.0 / 12.0) * (dot(dndx, dndx) + dot(dndy, dndy)) * strength;
    let a2 = clamp(a * a + min(kernel, 0.18), 0.0, 1.0);
    return sqrt(sqrt(a2));
}

// GGX / Trowbridge-Reitz normal distribution, a = roughness².
fn d_ggx(noh: f32, a: f32) -> f32 {
    let a2 = a * a;
    let d = noh * noh * (a2 - 1.0) + 1.0;
    return a2 / (PI * d * d);
}

// Height-correlated Smith visibility V = G / (4 N·L N·V) (Heitz 2014).
fn v_smith(nov: f32, nol: f32, a: f32) -> f32 {
    let a2 = a * a;
    // Not `gl`: naga renames a second `gl` in a module to `gl_1`, a reserved GLSL prefix.
    let lambda_v = nol * sqrt(nov * nov * (1.0 - a2) + a2);
    let lambda_l = nov * sqrt(nol * nol * (1.0 - a2) + a2);
    return 0.5 / max(lambda_v + lambda_l, 1e-5);
}

fn f_schlick(f0: vec3f, voh: f32) -> vec3f {
    return f0 + (vec3f(1.0) - f0) * pow(1.0 - voh, 5.0);
}

struct Surface {
    albedo: vec3f,
    normal: vec3f,
    roughness: f32,
    metallic: f32,
    // f0, the reflectance at normal incidence (the CPU twin's `f0`). Members of shared structs
    // never end in a digit: naga_oil rejects names that naga's WGSL writer would change.
    reflectance: f32,
    model: u32,       // 0 Blinn-Phong, 1 GGX, 2 foliage
    translucency: f32,
    wrap: f32,
};

// Outgoing radiance toward v for unit irradiance from direction l (times N·L where due).
fn shade(s: Surface, v: vec3f, l: vec3f) -> vec3f {
    let n = s.normal;
    let nol_raw = dot(n, l);
    let h = normalize(v + l);
    let nov = max(dot(n, v), 1e-4);
    let noh = max(dot(n, h), 0.0);
    let voh = max(dot(v, h), 0.0);
    if (s.model == 2u) {
        // Foliage / thin surfaces: wrap diffuse plus light transmitted from behind.
        let w = s.wrap;
        let diffuse = max((nol_raw + w) / ((1.0 + w) * (1.0 + w)), 0.0);
        let back = max(-nol_raw, 0.0) * s.translucency;
        let a = max(s.roughness * s.roughness, 0.002);
        let spec = d_ggx(noh, a) * v_smith(nov, max(nol_raw, 0.0), a) * 0.04 * max(nol_raw, 0.0);
        return s.albedo / PI * (diffuse * (1.0 - s.translucency * 0.5) + back) + vec3f(spec);
    }
    let nol = max(nol_raw, 0.0);
    if (nol <= 0.0) { return vec3f(0.0); }
    if (s.model == 0u) {
        // Blinn-Phong with the energy-normalised lobe (n + 8) / (8π).
        let a = max(s.roughness * s.roughness, 0.002);
        let e = max(2.0 / (a * a) - 2.0, 1.0);
        let spec = (e + 8.0) / (8.0 * PI) * pow(noh, e);
        let f = f_schlick(vec3f(s.reflectance), voh);
        return (s.albedo / PI + f * spec) * nol;
    }
    // GGX: Lambert diffuse + D·V·F specular.
    let a = max(s.roughness * s.roughness, 0.002);
    let f0 = mix(vec3f(s.reflectance), s.albedo, s.metallic);
    let f = f_schlick(f0, voh);
    let spec = d_ggx(noh, a) * v_smith(nov, nol, a) * f;
    let diffuse = (1.0 - s.metallic) * s.albedo / PI * (vec3f(1.0) - f);
    return (diffuse + spec) * nol;
}
