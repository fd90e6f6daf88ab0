// FXAA 3.11, the "quality" algorithm with the steps of preset 29 (Lottes 2011). It works on the
// display-encoded (perceptual) image after tonemapping and grading. Keep in sync with
// `post/fxaa/cpu.rs` (the CPU twin). Every tap is `bilinear_load` (four texel loads), what
// the hardware's linear sampler does, so that the twin matches to rounding.

#import seafrost::common::{FullscreenOut, fullscreen_vertex, luma, bilinear_load}

// Keep in sync with `FxaaUniform` (post/fxaa/mod.rs).
struct Fxaa {
    // x, y = image size (pixels), z = subpix, w = edge threshold
    params: vec4f,
    // x = edge threshold min, yzw unused
    params2: vec4f,
};

@group(0) @binding(0) var<uniform> u: Fxaa;
@group(0) @binding(1) var src: texture_2d<f32>;

@vertex
fn vs_fullscreen(@builtin(vertex_index) i: u32) -> FullscreenOut {
    return fullscreen_vertex(i);
}

// Search steps of FXAA_QUALITY__PRESET 29 (12 steps).
const STEPS: array<f32, 12> = array<f32, 12>(1.0, 1.5, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 4.0, 8.0);

// The image at `p` (pixels; texel centres at +0.5), bilinear, clamped to the edge.
fn tap(p: vec2f) -> vec4f {
    let size = u.params.xy;
    return bilinear_load(src, p / size, vec2i(size));
}

fn lum(p: vec2f) -> f32 {
    return luma(tap(p).rgb);
}

@fragment
fn fs_main(in: FullscreenOut) -> @location(0) vec4f {
    let pos_m = floor(in.position.xy) + 0.5;
    let subpix = u.params.z;
    let edge_threshold = u.params.w;
    let edge_threshold_min = u.params2.x;
    let rgby_m = tap(pos_m);
    let luma_m = luma(rgby_m.rgb);
    var luma_s = lum(pos_m + vec2f(0.0, 1.0));
    var luma_e = lum(pos_m + vec2f(1.0, 0.0));
    var luma_n = lum(pos_m + vec2f(0.0, -1.0));
    var luma_w = lum(pos_m + vec2f(-1.0, 0.0));
    let range_max = max(max(luma_n, luma_w), max(luma_e, max(luma_s, luma_m)));
    let range_min = min(min(luma_n, luma_w), min(luma_e, min(luma_s, luma_m)));
    let range = range_max - range_min;
    if range < max(edge_threshold_min, range_max * edge_threshold) {
        return rgby_m;
    }
    let luma_nw = lum(pos_m + vec2f(-1.0, -1.0));
    let luma_se = lum(pos_m + vec2f(1.0, 1.0));
    let luma_ne = lum(pos_m + vec2f(1.0, -1.0));
    let luma_sw = lum(pos_m + vec2f(-1.0, 1.0));

    let luma_ns = luma_n + luma_s;
    let luma_we = luma_w + luma_e;
    let subpix_rcp_range = 1.0 / range;
    let subpix_nswe = luma_ns + luma_we;
    let edge_horz1 = -2.0 * luma_m + luma_ns;
    let edge_vert1 = -2.0 * luma_m + luma_we;
    let luma_nese = luma_ne + luma_se;
    let luma_nwne = luma_nw + luma_ne;
    let edge_horz2 = -2.0 * luma_e + luma_nese;
    let edge_vert2 = -2.0 * luma_n + luma_nwne;
    let luma_nwsw = luma_nw + luma_sw;
    let luma_swse = luma_sw + luma_se;
    let edge_horz4 = abs(edge_horz1) * 2.0 + abs(edge_horz2);
    let edge_vert4 = abs(edge_vert1) * 2.0 + abs(edge_vert2);
    let edge_horz3 = -2.0 * luma_w + luma_nwsw;
    let edge_vert3 = -2.0 * luma_s + luma_swse;
    let edge_horz = abs(edge_horz3) + edge_horz4;
    let edge_vert = abs(edge_vert3) + edge_vert4;

    let subpix_nwswnese = luma_nwsw + luma_nese;
    // A horizontal edge: search along x, blend along y.
    let horz_span = edge_horz >= edge_vert;
    let subpix_a = subpix_nswe * 2.0 + subpix_nwswnese;
    if !horz_span {
        luma_n = luma_w;
        luma_s = luma_e;
    }
    var length_sign = 1.0;
    let subpix_b = subpix_a * (1.0 / 12.0) - luma_m;
    let gradient_n = luma_n - luma_m;
    let gradient_s = luma_s - luma_m;
    var luma_nn = luma_n + luma_m;
    let luma_ss = luma_s + luma_m;
    let pair_n = abs(gradient_n) >= abs(gradient_s);
    let gradient = max(abs(gradient_n), abs(gradient_s));
    if pair_n {
        length_sign = -length_sign;
    }
    let subpix_c = clamp(abs(subpix_b) * subpix_rcp_range, 0.0, 1.0);

    var pos_b = pos_m;
    let off_np = select(vec2f(0.0, 1.0), vec2f(1.0, 0.0), horz_span);
    if horz_span {
        pos_b.y += length_sign * 0.5;
    } else {
        pos_b.x += length_sign * 0.5;
    }
    var pos_n = pos_b - off_np * STEPS[0];
    var pos_p = pos_b + off_np * STEPS[0];
    let subpix_d = -2.0 * subpix_c + 3.0;
    let subpix_e = subpix_c * subpix_c;
    if !pair_n {
        luma_nn = luma_ss;
    }
    let gradient_scaled = gradient * (1.0 / 4.0);
    let luma_mm = luma_m - luma_nn * 0.5;
    let subpix_f = subpix_d * subpix_e;
    let luma_m_lt_zero = luma_mm < 0.0;
    var luma_end_n = lum(pos_n) - luma_nn * 0.5;
    var luma_end_p = lum(pos_p) - luma_nn * 0.5;
    var done_n = abs(luma_end_n) >= gradient_scaled;
    var done_p = abs(luma_end_p) >= gradient_scaled;
    // As the unrolled original: step, then sample on the next round; an end not found by the
    // last step is left one step further out, unsampled.
    if !done_n {
        pos_n -= off_np * STEPS[1];
    }
    if !done_p {
        pos_p += off_np * STEPS[1];
    }
    for (var i = 2; i < 12; i++) {
        if done_n && done_p {
            break;
        }
        if !done_n {
            luma_end_n = lum(pos_n) - luma_nn * 0.5;
            done_n = abs(luma_end_n) >= gradient_scaled;
        }
        if !done_p {
            luma_end_p = lum(pos_p) - luma_nn * 0.5;
            done_p = abs(luma_end_p) >= gradient_scaled;
        }
        if !done_n {
            pos_n -= off_np * STEPS[i];
        }
        if !done_p {
            pos_p += off_np * STEPS[i];
        }
    }
    var dst_n = pos_m.y - pos_n.y;
    var dst_p = pos_p.y - pos_m.y;
    if horz_span {
        dst_n = pos_m.x - pos_n.x;
        dst_p = pos_p.x - pos_m.x;
    }
    let good_span_n = (luma_end_n < 0.0) != luma_m_lt_zero;
    let good_span_p = (luma_end_p < 0.0) != luma_m_lt_zero;
    let span_length = dst_p + dst_n;
    let direction_n = dst_n < dst_p;
    let dst = min(dst_n, dst_p);
    let good_span = select(good_span_p, good_span_n, direction_n);
    let subpix_g = subpix_f * subpix_f;
    let pixel_offset = dst * (-1.0 / span_length) + 0.5;
    let subpix_h = subpix_g * subpix;
    let pixel_offset_good = select(0.0, pixel_offset, good_span);
    let offset = max(pixel_offset_good, subpix_h);
    var pos = pos_m;
    if horz_span {
        pos.y += offset * length_sign;
    } else {
        pos.x += offset * length_sign;
    }
    return vec4f(tap(pos).rgb, rgby_m.a);
}
