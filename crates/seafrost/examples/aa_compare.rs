//! FLIP of images against a reference, and a side-by-side crop: the measurements of
//! docs/QUALITY.md, "Anti-aliasing".
//!
//! ```sh
//! cargo run -p seafrost --example aa_compare -- REF.png A.png B.png [--crop X,Y,W,H,ZOOM OUT.png]
//! ```
//! prints the FLIP mean (NVIDIA FLIP, 67 pixels per degree, as the tests) of each image
//! against REF and its share of pixels over 0.1 (the image tests' `PIXEL_ERROR`), and with `--crop` writes A, B, ..., REF side by side: the crop, zoomed ZOOM×
//! (nearest), with a 2-pixel gap. With `AA_COMPARE_MAPS=1`, each image's FLIP error map is
//! written beside it (`A.flip.png`, magma colours); with `AA_COMPARE_RAW=1`, its values
//! (`A.flip.f32`, little-endian f32, row by row) for analysis by region.

use std::process::ExitCode;

fn load(p: &str) -> Result<image::RgbImage, String> {
    image::open(p)
        .map(|i| i.into_rgb8())
        .map_err(|e| format!("{p}: {e}"))
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (files, crop) = match args.iter().position(|a| a == "--crop") {
        Some(i) => (&args[..i], args.get(i + 1..i + 3)),
        None => (&args[..], None),
    };
    let [reference, tests @ ..] = files else {
        return Err("usage: aa_compare REF.png A.png ... [--crop X,Y,W,H,ZOOM OUT.png]".into());
    };
    let r = load(reference)?;
    let (w, h) = r.dimensions();
    let mut images = Vec::new();
    for t in tests {
        let img = load(t)?;
        if img.dimensions() != (w, h) {
            return Err(format!(
                "{t} is {:?}, {reference} is {w}x{h}",
                img.dimensions()
            ));
        }
        let map = nv_flip::flip(
            nv_flip::FlipImageRgb8::with_data(w, h, r.as_raw()),
            nv_flip::FlipImageRgb8::with_data(w, h, img.as_raw()),
            nv_flip::DEFAULT_PIXELS_PER_DEGREE,
        );
        let v = map.to_vec();
        let over = v.iter().filter(|&&e| e > 0.1).count() as f32 / v.len() as f32;
        println!(
            "{t}: FLIP mean {:.5}, pixels over 0.1: {:.2} %",
            v.iter().sum::<f32>() / v.len() as f32,
            over * 100.0
        );
        if std::env::var_os("AA_COMPARE_RAW").is_some() {
            let out = format!("{}.flip.f32", t.trim_end_matches(".png"));
            let bytes: Vec<u8> = v.iter().flat_map(|e| e.to_le_bytes()).collect();
            std::fs::write(&out, bytes).map_err(|e| format!("{out}: {e}"))?;
        }
        if std::env::var_os("AA_COMPARE_MAPS").is_some() {
            let m = map.apply_color_lut(&nv_flip::magma_lut()).to_vec();
            let out = format!("{}.flip.png", t.trim_end_matches(".png"));
            image::save_buffer(&out, &m, w, h, image::ExtendedColorType::Rgb8)
                .map_err(|e| format!("{out}: {e}"))?;
        }
        images.push(img);
    }
    let Some([spec, out]) = crop.map(|c| [&c[0], &c[1]]) else {
        return Ok(());
    };
    let n: Vec<u32> = spec
        .split(',')
        .map(|s| s.parse().map_err(|e| format!("--crop {spec}: {e}")))
        .collect::<Result<_, _>>()?;
    let [x, y, cw, ch, zoom] = n[..] else {
        return Err(format!("--crop {spec}: want X,Y,W,H,ZOOM"));
    };
    if x + cw > w || y + ch > h || zoom == 0 {
        return Err(format!("--crop {spec}: outside the {w}x{h} image"));
    }
    images.push(r);
    let gap = 2;
    let tile = (cw * zoom, ch * zoom);
    let n = images.len() as u32;
    let mut pic =
        image::RgbImage::from_pixel(n * tile.0 + (n - 1) * gap, tile.1, image::Rgb([255; 3]));
    for (k, img) in images.iter().enumerate() {
        let ox = k as u32 * (tile.0 + gap);
        for py in 0..tile.1 {
            for px in 0..tile.0 {
                let p = *img.get_pixel(x + px / zoom, y + py / zoom);
                pic.put_pixel(ox + px, py, p);
            }
        }
    }
    pic.save(out).map_err(|e| format!("{out}: {e}"))
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("aa_compare: {e}");
            ExitCode::from(2)
        }
    }
}
