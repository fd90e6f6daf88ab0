//! Grading an 8-bit PNG as a stream, on the CPU: decode a band of rows, grade it with the CPU
//! twin ([`super::cpu::grade_pixel_at`], so the result is the reference itself, bit for bit),
//! encode it, while the next bands are decoded and graded on other threads.
//!
//! This is what `seafrost grade` does for PNG in and PNG out. For one image on a CPU, a GPU
//! pass costs more than it saves: making the device, uploading the image, reading back a
//! full-size float copy, and holding all of them at once (614 MiB for a 3840×2160 image, where
//! this holds a few bands: about 30 MiB beyond the file). See `docs/PERFORMANCE.md`, "Colour
//! grading against ffmpeg".
//!
//! Bands carry one row above and below them, so that the look's sharpen sees the same
//! neighbours as on the whole image; the grain takes the row in the whole image.

use super::Look;
use super::cpu::{self, Image};
use std::collections::BTreeMap;
use std::io::Write;
use std::sync::mpsc;
use std::sync::{Arc, Mutex};

/// Rows per band.
const BAND: u32 = 32;
/// Bands decoded ahead of the encoder (bounds the memory held).
const AHEAD: usize = 6;

/// Why a stream could not be graded.
#[derive(Debug, thiserror::Error)]
pub enum StreamError {
    /// Not a PNG this path handles (16-bit, grey, interlaced): use the whole-image path.
    #[error("{0}")]
    Unsupported(String),
    /// The PNG is damaged, or too large ([`crate::limits::MAX_GRADE_PIXELS`]).
    #[error("{0}")]
    Input(String),
    /// Writing the output failed.
    #[error("{0}")]
    Output(String),
}

/// What was graded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StreamInfo {
    pub width: u32,
    pub height: u32,
    pub has_alpha: bool,
}

/// The header of an 8-bit RGB or RGBA PNG this path can stream, or why not.
pub fn probe_png(bytes: &[u8]) -> Result<StreamInfo, StreamError> {
    let (reader, info) = open(bytes)?;
    drop(reader);
    Ok(info)
}

fn open(bytes: &[u8]) -> Result<(png::Reader<std::io::Cursor<&[u8]>>, StreamInfo), StreamError> {
    let mut dec = png::Decoder::new(std::io::Cursor::new(bytes));
    // Palette to RGB(A), tRNS to alpha, bit depths under 8 to 8.
    dec.set_transformations(png::Transformations::EXPAND);
    let header = dec
        .read_header_info()
        .map_err(|e| StreamError::Input(format!("decoding PNG: {e}")))?;
    let (w, h, interlaced) = (header.width, header.height, header.interlaced);
    crate::limits::check_image(w, h, crate::limits::MAX_GRADE_PIXELS)
        .map_err(StreamError::Input)?;
    if interlaced {
        return Err(StreamError::Unsupported("an interlaced PNG".into()));
    }
    let reader = dec
        .read_info()
        .map_err(|e| StreamError::Input(format!("decoding PNG: {e}")))?;
    let has_alpha = match reader.output_color_type() {
        (png::ColorType::Rgb, png::BitDepth::Eight) => false,
        (png::ColorType::Rgba, png::BitDepth::Eight) => true,
        (c, d) => return Err(StreamError::Unsupported(format!("a {d:?}-bit {c:?} PNG"))),
    };
    Ok((
        reader,
        StreamInfo {
            width: w,
            height: h,
            has_alpha,
        },
    ))
}

/// A band of decoded rows: rows `first..first + n` of the image, with the rows before and
/// after it when the image has them.
struct Band {
    index: usize,
    /// First core row, in the image.
    start: u32,
    /// Core rows.
    rows: u32,
    /// Row of `pixels` that is `start` (0 or 1).
    offset: u32,
    /// Rows held (core plus halo).
    held: u32,
    pixels: Vec<u8>,
}

/// Grade the 8-bit RGB(A) PNG `bytes` with `look` into a PNG written to `out` (8-bit, the
/// input's channels), on `threads` grading threads. The pixels are exactly
/// [`cpu::grade_image`]'s, rounded to nearest.
pub fn grade_png<W: Write + Send>(
    bytes: &[u8],
    out: W,
    look: &Look,
    frame: u32,
    threads: usize,
) -> Result<StreamInfo, StreamError> {
    let (mut reader, info) = open(bytes)?;
    let (w, h) = (info.width, info.height);
    let channels = if info.has_alpha { 4 } else { 3 };
    let row_bytes = w as usize * channels;
    let mut enc = png::Encoder::new(std::io::BufWriter::new(out), w, h);
    enc.set_color(if info.has_alpha {
        png::ColorType::Rgba
    } else {
        png::ColorType::Rgb
    });
    enc.set_depth(png::BitDepth::Eight);
    // Fast deflate with the Up filter: encoding is the longest stage otherwise.
    enc.set_compression(png::Compression::Fast);
    enc.set_filter(png::Filter::Up);
    let out_err = |e: png::EncodingError| StreamError::Output(e.to_string());
    let mut writer = enc.write_header().map_err(out_err)?;
    let mut stream = writer.stream_writer().map_err(out_err)?;

    let identity = look.is_identity();
    let (band_tx, band_rx) = mpsc::sync_channel::<Band>(AHEAD);
    let band_rx = Arc::new(Mutex::new(band_rx));
    let (done_tx, done_rx) = mpsc::sync_channel::<(usize, Vec<u8>)>(AHEAD);
    std::thread::scope(|scope| -> Result<(), StreamError> {
        // Decoder: bands in order, each with its halo rows.
        let decoder = scope.spawn(move || -> Result<(), StreamError> {
            let mut held: Vec<u8> = Vec::new();
            let mut held_first = 0u32; // image row of held's first row
            let mut next = 0u32; // next row to decode
            let mut index = 0usize;
            let mut start = 0u32;
            while start < h {
                let end = (start + BAND).min(h);
                let want_last = (end + 1).min(h); // one row past the band, if any
                while next < want_last {
                    let row = reader
                        .next_row()
                        .map_err(|e| StreamError::Input(format!("decoding PNG row {next}: {e}")))?
                        .ok_or_else(|| {
                            StreamError::Input(format!("the PNG ends at row {next} of {h}"))
                        })?;
                    held.extend_from_slice(row.data());
                    next += 1;
                }
                let first = start.saturating_sub(1);
                // Drop rows before the halo.
                let drop = (first - held_first) as usize * row_bytes;
                held.drain(..drop);
                held_first = first;
                let band = Band {
                    index,
                    start,
                    rows: end - start,
                    offset: start - first,
                    held: want_last - first,
                    pixels: held.clone(),
                };
                if band_tx.send(band).is_err() {
                    return Ok(()); // the graders stopped: the encoder has an error
                }
                index += 1;
                start = end;
            }
            Ok(())
        });
        // Graders.
        let mut graders = Vec::new();
        for _ in 0..threads.max(1) {
            let rx = band_rx.clone();
            let tx = done_tx.clone();
            graders.push(scope.spawn(move || {
                loop {
                    let band = match rx.lock().map(|r| r.recv()) {
                        Ok(Ok(b)) => b,
                        _ => return,
                    };
                    let graded = grade_band(&band, w, channels, look, frame, identity);
                    if tx.send((band.index, graded)).is_err() {
                        return;
                    }
                }
            }));
        }
        drop(done_tx);
        drop(band_rx); // the graders hold the receiver now: when they stop, the decoder does
        // Encoder (this thread): bands in order.
        let mut pending: BTreeMap<usize, Vec<u8>> = BTreeMap::new();
        let mut next_band = 0usize;
        let mut result = Ok(());
        for (i, rows) in done_rx.iter() {
            pending.insert(i, rows);
            while let Some(rows) = pending.remove(&next_band) {
                if let Err(e) = stream.write_all(&rows) {
                    result = Err(StreamError::Output(e.to_string()));
                    break;
                }
                next_band += 1;
            }
            if result.is_err() {
                break;
            }
        }
        drop(done_rx); // graders and decoder stop if the encoder did
        for g in graders {
            let _ = g.join();
        }
        let decoded = decoder
            .join()
            .unwrap_or_else(|_| Err(StreamError::Input("the PNG decoder stopped".into())));
        result?;
        decoded?;
        if next_band as u32 != h.div_ceil(BAND) {
            return Err(StreamError::Input("the PNG ended early".into()));
        }
        Ok(())
    })?;
    stream.finish().map_err(out_err)?;
    writer.finish().map_err(out_err)?;
    Ok(info)
}

/// The graded core rows of `band`, as 8-bit pixels of `channels`.
fn grade_band(
    band: &Band,
    w: u32,
    channels: usize,
    look: &Look,
    frame: u32,
    identity: bool,
) -> Vec<u8> {
    let row_bytes = w as usize * channels;
    let core = band.offset as usize * row_bytes..(band.offset + band.rows) as usize * row_bytes;
    if identity {
        return band.pixels[core].to_vec();
    }
    if look.sharpen.is_identity() && look.grain.is_identity() {
        return grade_pointwise(&band.pixels[core], channels, look);
    }
    let pixels = band
        .pixels
        .chunks_exact(channels)
        .map(|p| {
            let a = if channels == 4 { p[3] } else { 255 };
            [p[0], p[1], p[2], a].map(|v| v as f32 / 255.0)
        })
        .collect();
    let img = Image::new(w, band.held, pixels);
    let mut out = Vec::with_capacity(core.len());
    for y in band.offset..band.offset + band.rows {
        let image_y = band.start + (y - band.offset);
        for x in 0..w {
            let p = cpu::grade_pixel_at(&img, x, y, image_y, look, frame);
            out.extend(p[..channels].iter().map(|&v| cpu::to_u8(v)));
        }
    }
    out
}

/// Entries of the per-band cache of [`grade_pointwise`] (a power of two).
const CACHE: usize = 1 << 14;

/// Grade 8-bit pixels with a look that is a function of the colour alone (no sharpen, no
/// grain): the same arithmetic as [`cpu::grade_pixel_at`] (load, steps 2–8, round), with the
/// result of each colour kept in a small direct-mapped cache, since neighbouring pixels often
/// share a colour. Exact: a hit returns what the miss computed for the same 24-bit colour.
fn grade_pointwise(src: &[u8], channels: usize, look: &Look) -> Vec<u8> {
    let mut cache = vec![(u32::MAX, [0u8; 3]); CACHE];
    let mut out = Vec::with_capacity(src.len());
    for p in src.chunks_exact(channels) {
        let key = p[0] as u32 | (p[1] as u32) << 8 | (p[2] as u32) << 16;
        // Fibonacci hashing of the 24-bit colour into the table.
        let slot = (key.wrapping_mul(0x9E37_79B1) >> (32 - CACHE.trailing_zeros())) as usize;
        let rgb = if cache[slot].0 == key {
            cache[slot].1
        } else {
            let c = glam::Vec3::new(
                p[0] as f32 / 255.0,
                p[1] as f32 / 255.0,
                p[2] as f32 / 255.0,
            )
            .clamp(glam::Vec3::ZERO, glam::Vec3::ONE);
            let g = cpu::grade_point(c, look);
            let rgb = [cpu::to_u8(g.x), cpu::to_u8(g.y), cpu::to_u8(g.z)];
            cache[slot] = (key, rgb);
            rgb
        };
        out.extend_from_slice(&rgb);
        if channels == 4 {
            out.push(cpu::to_u8(p[3] as f32 / 255.0));
        }
    }
    out
}
