// The box filter of `seafrost render --supersample N`: each output pixel is the mean of the
// N×N pixels of the large image that it covers, taken in linear display light (sRGB decoded,
// averaged, encoded again). Keep in sync with `post/supersample/mod.rs` (`downsample_cpu`).

#import seafrost::common::{FullscreenOut, fullscreen_vertex, srgb_decode, srgb_encode}

// Keep in sync with `DownsampleUniform` (post/supersample/mod.rs).
struct Downsample {
    // x = N, y = 1 when the values are sRGB-encoded (decode, average, encode), zw unused
    params: vec4u,
};

@group(0) @binding(0) var<uniform> u: Downsample;
@group(0) @binding(1) var src: texture_2d<f32>;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut {
    return fullscreen_vertex(i);
}

@fragment
fn fs_main(in: FullscreenOut) -> @location(0) vec4f {
    let n = i32(u.params.x);
    let encoded = u.params.y == 1u;
    let base = vec2i(floor(in.position.xy)) * n;
    var sum = vec4f(0.0);
    for (var j = 0; j < n; j++) {
        for (var i = 0; i < n; i++) {
            var c = textureLoad(src, base + vec2i(i, j), 0);
            if encoded {
                c = vec4f(srgb_decode(c.rgb), c.a);
            }
            sum += c;
        }
    }
    var m = sum / f32(n * n);
    if encoded {
        m = vec4f(srgb_encode(m.rgb), m.a);
    }
    return m;
}
