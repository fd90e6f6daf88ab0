// The planar reflection's vertical blur (`seafrost::water::reflection`): 9 bilinear taps along
// y at i·σ/2 texels, i = −4..4, weights exp(−i²/8) (a Gaussian of σ over ±2σ). σ = 0 copies.
// CPU twin: `reflection::blur_reference`.

#import seafrost::common::{FullscreenOut, fullscreen_vertex}

// Keep in sync with `reflection::BlurUniform`.
struct Blur {
    params: vec4f, // 1/width, 1/height, sigma (texels), unused
};

@group(0) @binding(0) var src: texture_2d<f32>;
@group(0) @binding(1) var smp: sampler;
@group(0) @binding(2) var<uniform> blur: Blur;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut {
    return fullscreen_vertex(i);
}

@fragment
fn fs_blur_v(in: FullscreenOut) -> @location(0) vec4f {
    let step = max(blur.params.z, 0.0) * 0.5 * blur.params.y;
    var sum = vec4f(0.0);
    var wsum = 0.0;
    for (var i = -4; i <= 4; i = i + 1) {
        let fi = f32(i);
        let w = exp(-fi * fi / 8.0);
        sum = sum + w * textureSampleLevel(src, smp, in.uv + vec2f(0.0, fi * step), 0.0);
        wsum = wsum + w;
    }
    return sum / wsum;
}
