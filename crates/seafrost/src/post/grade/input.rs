//! The images `seafrost grade` reads: PNG, JPEG and OpenEXR from bytes, with the size checks.
//!
//! The declared size is checked against [`limits::MAX_GRADE_PIXELS`] from the *header*,
//! before any pixel is decoded (a 524 KB EXR may declare 65536² pixels). EXR input is linear
//! scene colour and is tonemapped here, as a render would be; PNG and JPEG are display colour.
//! The command reads the file with [`limits::read_file`] and calls [`decode`]; the fuzz target
//! `grade_image` calls [`decode`] on its bytes.

use crate::limits;
use crate::post::tonemap::Tonemapper;
use crate::post::tonemap::tonemap_display;
use std::fmt;

/// A decoded input image: display-referred RGBA, as 8-bit or float.
#[derive(Clone, Debug)]
pub struct GradeInput {
    pub width: u32,
    pub height: u32,
    /// `width × height` pixels, rows top to bottom.
    pub pixels: Pixels,
    pub has_alpha: bool,
}

/// The pixels of a [`GradeInput`].
#[derive(Clone, Debug)]
pub enum Pixels {
    /// 8-bit RGBA (8-bit PNG and JPEG), 4 bytes a pixel.
    Rgba8(Vec<u8>),
    /// Float RGBA (16-bit PNG; EXR after the tonemapper), display-referred.
    Float(Vec<[f32; 4]>),
}

/// Why an image could not be graded. The variants keep the decoder's error, so that the
/// command can put the file's name in front as it always has.
#[derive(Debug)]
pub enum InputError {
    /// The OpenEXR header or pixels could not be read.
    Exr(exr::error::Error),
    /// The format could not be told from the first bytes.
    Format(std::io::Error),
    /// The PNG or JPEG (or an unknown format) could not be decoded.
    Decode(image::ImageError),
    /// The declared size is over the limits ([`limits::check_image`]'s message).
    Size(String),
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            InputError::Exr(e) => write!(f, "reading OpenEXR: {e}"),
            InputError::Format(e) => write!(f, "{e}"),
            InputError::Decode(e) => write!(f, "decoding (PNG, JPEG or OpenEXR expected): {e}"),
            InputError::Size(m) => f.write_str(m),
        }
    }
}

// No `source()`: the message already holds the cause (docs/RELIABILITY.md, Messages).
impl std::error::Error for InputError {}

/// The first bytes of an OpenEXR file.
const EXR_MAGIC: [u8; 4] = [0x76, 0x2f, 0x31, 0x01];

/// Decode an image to grade. EXR is tonemapped with `tonemapper` after scaling by
/// 2^`exposure_stops` (non-finite values become the largest finite value, or 0); PNG and
/// JPEG are taken as they are.
pub fn decode(
    bytes: &[u8],
    tonemapper: Tonemapper,
    exposure_stops: f32,
) -> Result<GradeInput, InputError> {
    if bytes.starts_with(&EXR_MAGIC) {
        let meta = exr::meta::MetaData::read_from_buffered(std::io::Cursor::new(bytes), false)
            .map_err(InputError::Exr)?;
        for header in &meta.headers {
            let s = header.layer_size;
            let (w, h) = (
                u32::try_from(s.width()).unwrap_or(u32::MAX),
                u32::try_from(s.height()).unwrap_or(u32::MAX),
            );
            limits::check_image(w, h, limits::MAX_GRADE_PIXELS).map_err(InputError::Size)?;
        }
        decode_exr(bytes, tonemapper, exposure_stops)
    } else {
        decode_image(bytes)
    }
}

fn decode_image(bytes: &[u8]) -> Result<GradeInput, InputError> {
    let reader = || {
        image::ImageReader::new(std::io::Cursor::new(bytes))
            .with_guessed_format()
            .map_err(InputError::Format)
    };
    let (w, h) = reader()?.into_dimensions().map_err(InputError::Decode)?;
    limits::check_image(w, h, limits::MAX_GRADE_PIXELS).map_err(InputError::Size)?;
    let mut lim = image::Limits::default();
    lim.max_image_width = Some(limits::MAX_IMAGE_SIDE);
    lim.max_image_height = Some(limits::MAX_IMAGE_SIDE);
    // RGBA in 16-bit channels, then the f32 copy: 8 + 16 bytes a pixel.
    lim.max_alloc = Some(limits::MAX_GRADE_PIXELS * 24);
    let mut reader = reader()?;
    reader.limits(lim);
    let decoded = reader.decode().map_err(InputError::Decode)?;
    let (width, height) = (decoded.width(), decoded.height());
    let has_alpha = decoded.color().has_alpha();
    use image::DynamicImage as D;
    let pixels = match &decoded {
        D::ImageLuma8(_) | D::ImageLumaA8(_) | D::ImageRgb8(_) | D::ImageRgba8(_) => {
            Pixels::Rgba8(decoded.to_rgba8().into_raw())
        }
        _ => Pixels::Float(decoded.to_rgba32f().pixels().map(|p| p.0).collect()),
    };
    Ok(GradeInput {
        width,
        height,
        pixels,
        has_alpha,
    })
}

fn decode_exr(
    bytes: &[u8],
    tonemapper: Tonemapper,
    exposure_stops: f32,
) -> Result<GradeInput, InputError> {
    use exr::prelude::*;
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .rgba_channels(
            |res, _| {
                (
                    res.width(),
                    vec![[0.0f32, 0.0, 0.0, 1.0]; res.width() * res.height()],
                )
            },
            |px: &mut (usize, Vec<[f32; 4]>), pos, (r, g, b, al): (f32, f32, f32, f32)| {
                px.1[pos.y() * px.0 + pos.x()] = [r, g, b, al];
            },
        )
        .first_valid_layer()
        .all_attributes()
        .from_buffered(std::io::Cursor::new(bytes))
        .map_err(InputError::Exr)?;
    let size = image.layer_data.size;
    let has_alpha = image.layer_data.channel_data.channels.3.is_some();
    let exposure = 2f32.powf(exposure_stops);
    let finite = |v: f32| {
        if v.is_finite() {
            v
        } else if v > 0.0 {
            f32::MAX
        } else {
            0.0
        }
    };
    let pixels = image
        .layer_data
        .channel_data
        .pixels
        .1
        .into_iter()
        .map(|p| {
            let d = tonemap_display(
                [finite(p[0]), finite(p[1]), finite(p[2])],
                tonemapper,
                exposure,
            );
            [d[0], d[1], d[2], p[3].clamp(0.0, 1.0)]
        })
        .collect();
    Ok(GradeInput {
        width: size.width() as u32,
        height: size.height() as u32,
        pixels: Pixels::Float(pixels),
        has_alpha,
    })
}
