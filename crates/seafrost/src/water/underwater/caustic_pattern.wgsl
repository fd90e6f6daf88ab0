// The procedural caustics' pattern (seed: "Procedural Caustics"): three layers of a tileable
// pattern moving in different directions at different scales; their sum, plus a triple
// product that brightens where all three ridges cross. `water.caustics` lights underwater
// geometry with it, `water.god_rays` projects it into planes in front of the camera.
#define_import_path seafrost::caustic_pattern

fn caustic_pattern(tex: texture_2d<f32>, samp: sampler, q: vec2f, scale: f32, t: f32) -> f32 {
    let s = scale;
    let l1 = textureSampleLevel(tex, samp, q * s + vec2f(0.021, 0.013) * t, 0.0).r;
    let l2 = textureSampleLevel(tex, samp, q * s * 1.37 + vec2f(-0.017, 0.011) * t + 0.31, 0.0).r;
    let l3 = textureSampleLevel(tex, samp, q * s * 0.71 + vec2f(0.006, -0.019) * t + 0.67, 0.0).r;
    return (l1 + l2 + l3) * 0.8 + l1 * l2 * l3 * 4.0;
}
