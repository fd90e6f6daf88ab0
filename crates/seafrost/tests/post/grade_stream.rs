//! `seafrost grade`'s PNG stream (`post::grade::stream`): band by band on several threads, its
//! pixels are exactly the CPU twin's (`cpu::grade_image`, rounded to nearest) for every kind of
//! look (a LUT alone, point-wise steps, sharpen and grain across band edges), for RGB and
//! RGBA, on one thread or many; and damaged or unsupported PNGs are errors, never a panic.

use seafrost::post::grade::stream::{self, StreamError};
use seafrost::post::grade::{Look, LookLut, cpu};
use std::path::Path;

fn repo() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A PNG of `w`×`h` with smooth gradients, flat areas and noise (so that both the cache's
/// hits and misses are exercised), RGB or RGBA.
fn test_png(w: u32, h: u32, alpha: bool) -> (Vec<u8>, Vec<u8>) {
    let ch = if alpha { 4 } else { 3 };
    let mut px = Vec::with_capacity((w * h) as usize * ch);
    let mut state = 12345u32;
    for y in 0..h {
        for x in 0..w {
            state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            let noise = (state >> 24) as u8;
            let flat = x < w / 4;
            px.push(if flat { 40 } else { (x * 255 / w) as u8 });
            px.push(if flat { 90 } else { (y * 255 / h) as u8 });
            px.push(if flat { 200 } else { noise });
            if alpha {
                px.push((x + y) as u8);
            }
        }
    }
    let mut png = Vec::new();
    let mut enc = png::Encoder::new(&mut png, w, h);
    enc.set_color(if alpha {
        png::ColorType::Rgba
    } else {
        png::ColorType::Rgb
    });
    enc.set_depth(png::BitDepth::Eight);
    enc.write_header().unwrap().write_image_data(&px).unwrap();
    (png, px)
}

fn decode(png: &[u8]) -> (u32, u32, Vec<u8>) {
    let mut r = png::Decoder::new(std::io::Cursor::new(png))
        .read_info()
        .unwrap();
    let mut buf = vec![0; r.output_buffer_size().unwrap()];
    let info = r.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

/// The CPU twin on the whole image, as 8-bit pixels of `ch` channels.
fn twin(w: u32, h: u32, px: &[u8], ch: usize, look: &Look, frame: u32) -> Vec<u8> {
    let pixels = px
        .chunks_exact(ch)
        .map(|p| {
            let a = if ch == 4 { p[3] } else { 255 };
            [p[0], p[1], p[2], a].map(|v| v as f32 / 255.0)
        })
        .collect();
    let out = cpu::grade_image(&cpu::Image::new(w, h, pixels), look, frame);
    out.pixels
        .iter()
        .flat_map(|p| p[..ch].iter().map(|&v| cpu::to_u8(v)).collect::<Vec<_>>())
        .collect()
}

#[test]
fn the_stream_is_the_cpu_twin_exactly() {
    let crysis = Look::load(&repo().join("looks/crysis.toml")).unwrap();
    assert!(!crysis.sharpen.is_identity() && !crysis.grain.is_identity());
    let mut pointwise = crysis.clone();
    pointwise.sharpen = Default::default();
    pointwise.grain = Default::default();
    let cube = seafrost::post::grade::cpu::bake_cube(&pointwise, 17, None);
    let lut_only = Look {
        lut: Some(LookLut::from_cube(cube)),
        ..Look::default()
    };
    let looks = [
        ("lut only", &lut_only),
        ("point-wise", &pointwise),
        ("crysis", &crysis),
    ];
    // 70 rows: two whole bands of 32 and a short one, so band edges fall inside the image.
    for alpha in [false, true] {
        let (png, px) = test_png(97, 70, alpha);
        let ch = if alpha { 4 } else { 3 };
        for (name, look) in looks {
            let want = twin(97, 70, &px, ch, look, 3);
            for threads in [1, 3] {
                let mut out = Vec::new();
                let info = stream::grade_png(&png, &mut out, look, 3, threads)
                    .unwrap_or_else(|e| panic!("{name}: {e}"));
                assert_eq!((info.width, info.height, info.has_alpha), (97, 70, alpha));
                let (w, h, got) = decode(&out);
                assert_eq!((w, h), (97, 70));
                let differ = got.iter().zip(&want).filter(|(a, b)| a != b).count();
                assert_eq!(differ, 0, "{name}, alpha {alpha}, {threads} threads");
            }
        }
    }
    // The identity look copies the pixels.
    let (png, px) = test_png(33, 5, false);
    let mut out = Vec::new();
    stream::grade_png(&png, &mut out, &Look::default(), 0, 2).unwrap();
    assert_eq!(decode(&out).2, px);
}

#[test]
fn damaged_and_unsupported_pngs_are_errors() {
    let look = Look::default();
    let (png, _) = test_png(64, 80, false);
    // Cut in the middle of the image data: an input error, whatever was written before.
    let cut = &png[..png.len() / 2];
    let mut out = Vec::new();
    match stream::grade_png(cut, &mut out, &look, 0, 2) {
        Err(StreamError::Input(m)) => assert!(m.contains("decoding PNG"), "{m}"),
        other => panic!("{other:?}"),
    }
    for bad in [&b""[..], b"not a png", &png[..20]] {
        assert!(matches!(stream::probe_png(bad), Err(StreamError::Input(_))));
    }
    // 16-bit and grey PNGs are for the whole-image path.
    for (color, depth) in [
        (png::ColorType::Rgb, png::BitDepth::Sixteen),
        (png::ColorType::Grayscale, png::BitDepth::Eight),
    ] {
        let mut p = Vec::new();
        let mut enc = png::Encoder::new(&mut p, 4, 4);
        enc.set_color(color);
        enc.set_depth(depth);
        let n = 16
            * color.samples()
            * if depth == png::BitDepth::Sixteen {
                2
            } else {
                1
            };
        enc.write_header()
            .unwrap()
            .write_image_data(&vec![7; n])
            .unwrap();
        assert!(
            matches!(stream::probe_png(&p), Err(StreamError::Unsupported(_))),
            "{color:?} {depth:?}"
        );
    }
    // A header declaring more pixels than the grade allows is refused before decoding.
    let mut huge = png.clone();
    huge[16..20].copy_from_slice(&65536u32.to_be_bytes());
    huge[20..24].copy_from_slice(&65536u32.to_be_bytes());
    assert!(matches!(
        stream::probe_png(&huge),
        Err(StreamError::Input(_))
    ));
}
