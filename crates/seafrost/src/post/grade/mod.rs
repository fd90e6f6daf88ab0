//! Colour grading: the artist's final make-up of the image, driven by the time of day.
//!
//! # What the seed did
//!
//! Crytek's "Crysis Next-Gen Effects" (GDC 2008), slides "Color Grading" to "Photo Filter":
//! after tonemapping, an artist-controlled pass applies "the usual saturation, contrast,
//! brightness controls and color levels like in Far Cry", image sharpening by extrapolation
//! (Haeberli & Voorhies 1994), a single selective colour correction done in CMYK space, a
//! photo filter that blends the image toward a "mood colour", and a grain filter. The settings
//! depend on the time of day: "night mood != day mood".
//!
//! # What this module does
//!
//! A [`Look`] holds one set of those controls; a [`LookSchedule`] keys several looks by hour
//! of day and interpolates between them as the sun moves, wrapping around midnight. Every
//! operation works on display-referred values in [0, 1] (the tonemapped image, or an 8-bit
//! image's stored values v/255), and each clamps its output to [0, 1]. In this order:
//!
//! 1. **Sharpen** — `c' = lerp(blur(c), c, 1 + amount)`, blur the 3×3 binomial kernel
//!    `[1 2 1]ᵀ[1 2 1]/16`, clamp-to-edge. This is Haeberli & Voorhies' extrapolation away from
//!    a degenerate (blurred) image: α = 1 + amount > 1 sharpens, α < 1 softens.
//! 2. **Levels** — `out_black + (out_white − out_black)·saturate((c − in_black)/(in_white −
//!    in_black))^(1/gamma)`.
//! 3. **Brightness** — `c·brightness` (extrapolation from black).
//! 4. **Contrast** — `(c − 0.5)·contrast + 0.5` (extrapolation from mid grey).
//! 5. **Saturation** — `lerp(lum(c), c, saturation)` (extrapolation from the luma image);
//!    lum is Rec. 709 luma 0.2126 r + 0.7152 g + 0.0722 b.
//! 6. **Selective colour in CMYK** — the seed's formula: `range = saturate(1 − |c − color|)`,
//!    `k = lerp(k, clamp(k + cmyk, −1, 1), range)` with `k = CMYK(c)`, then
//!    `c' = lerp(c, RGB(k), range)`.
//! 7. **Photo filter** — the seed's formula: `m = lerp(0, color, saturate(2·lum))`,
//!    `m = lerp(m, 1, saturate(lum − 0.5)·2)`, `c' = lerp(c, m, saturate(lum·density))`.
//! 8. **LUT** — when the look carries a `.cube` file ([`cube`]), it is applied with trilinear
//!    interpolation and blended by `mix`.
//! 9. **Grain** — zero-mean triangular noise from an integer hash (PCG), scaled by `amount` and
//!    optionally weighted down in highlights; new each frame, deterministic for seed and frame.
//!
//! What we changed from the seed, and why: the order is fixed and documented (the slides give
//! none); every step clamps, so that the GPU pass, the CPU reference ([`cpu`]) and a baked LUT
//! agree; a carried LUT sits before grain (grain belongs to the film, not to the colour
//! decision, and this keeps steps 2–8 one point-wise function that a `.cube` can hold); grain
//! uses an integer hash rather than the usual `sin`-hash, so CPU and GPU produce the same
//! noise bit for bit.
//!
//! Haeberli & Voorhies note that extrapolation is meant for linear values and that clamping
//! the result loses information; grading happens after tonemapping, on display values, as in
//! the seed, because that is where artists judge the picture.
//!
//! # Files
//!
//! A look is TOML; every key is optional and the defaults are the identity:
//!
//! ```toml
//! [sharpen]      # amount
//! [levels]       # in_black  in_white  gamma  out_black  out_white
//! [adjust]       # brightness  contrast  saturation
//! [selective]    # color = [r, g, b]  cmyk = [c, m, y, k]
//! [photo_filter] # color = [r, g, b]  density
//! [grain]        # amount  seed  luma_weight
//! [lut]          # file = "film.cube" (relative to the look file)  mix
//! ```
//!
//! Each key's default, range and meaning are declared once, on its part ([`Sharpen`],
//! [`Levels`], [`Adjust`], [`Selective`], [`PhotoFilter`], [`Grain`], [`LookLut`]; see
//! [`crate::schema`]); `docs/GRADING.md` tabulates them. Unknown keys, wrong types and values
//! out of range are errors that give the line and column and name the key.

pub mod cpu;
pub mod cube;
pub mod input;
mod look;
mod pass;
pub mod stream;

pub use cube::{Cube, CubeError, Lut1d, Lut3d};
pub use look::{Adjust, Grain, Levels, Look, LookIssue, LookLut, PhotoFilter, Selective, Sharpen};
pub use pass::{GradePass, GradeUniforms};

/// The grading pass in the renderer (`post.grade`, after `post.tonemap`).
#[derive(Clone, Debug, PartialEq)]
pub struct GradeSettings {
    /// Run the grade; off, the tonemapped image is the output.
    pub enabled: bool,
    /// A look that replaces [`GradeSettings::looks`] (the viewer's live edits go here).
    pub look: Option<Look>,
    /// Looks keyed by hour of day (the scene file's `[grade]` table); the renderer
    /// interpolates between them as the sun moves. `None`: no grade unless `look` is set.
    pub looks: Option<LookSchedule>,
}

impl Default for GradeSettings {
    fn default() -> Self {
        GradeSettings {
            enabled: true,
            look: None,
            looks: None,
        }
    }
}

impl GradeSettings {
    pub fn validate(&self) -> Result<(), String> {
        match &self.look {
            Some(l) => l
                .validate()
                .map_err(|i| format!("grade.look.{}", i.message)),
            None => Ok(()),
        }
    }

    /// The look to apply at `hour`: the override, else the schedule sampled at that hour;
    /// None when grading is off, there is no look, or the look is the identity (then the pass
    /// is skipped).
    pub fn effective(&self, hour: f32) -> Option<Look> {
        if !self.enabled {
            return None;
        }
        let look = match (&self.look, &self.looks) {
            (Some(l), _) => l.clone(),
            (None, Some(s)) => s.sample(hour),
            (None, None) => return None,
        };
        (!look.is_identity()).then_some(look)
    }
}

use serde::Deserialize;
use std::fmt;
use std::path::{Path, PathBuf};

/// The WGSL of the grading pass (it imports what it needs; see [`crate::shaders`]).
pub const WGSL: &str = include_str!("grade.wgsl");

// ---------------------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------------------

/// Why a look, a schedule or a `.cube` file could not be used.
#[derive(Debug)]
pub enum GradeError {
    /// A look or schedule is malformed or has a value out of range. `line` and `column`
    /// (in characters) are 1-based: where the offending key or value is written.
    Look {
        file: Option<PathBuf>,
        line: Option<usize>,
        column: Option<usize>,
        message: String,
    },
    /// A `.cube` file is malformed or uses what the parser does not support.
    Cube {
        file: Option<PathBuf>,
        error: CubeError,
    },
    /// A file could not be read.
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
}

impl fmt::Display for GradeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GradeError::Look {
                file,
                line,
                column,
                message,
            } => {
                if let Some(p) = file {
                    write!(f, "{}: ", p.display())?;
                }
                match (line, column) {
                    (Some(l), Some(c)) => write!(f, "line {l}, column {c}: ")?,
                    (Some(l), None) => write!(f, "line {l}: ")?,
                    _ => {}
                }
                write!(f, "{message}")
            }
            GradeError::Cube { file, error } => {
                if let Some(p) = file {
                    write!(f, "{}: ", p.display())?;
                }
                write!(f, "{error}")
            }
            GradeError::Io { path, source } => write!(f, "{}: {source}", path.display()),
        }
    }
}

/// No `source()`: every cause is already part of the message, and a chain of causes
/// (`anyhow`'s `{:#}`) would print it twice.
impl std::error::Error for GradeError {}

impl GradeError {
    /// The 1-based line the error is on, where known.
    pub fn line(&self) -> Option<usize> {
        match self {
            GradeError::Look { line, .. } => *line,
            GradeError::Cube { error, .. } => Some(error.line),
            GradeError::Io { .. } => None,
        }
    }

    /// The 1-based column (in characters) of a look or schedule error, where known.
    pub fn column(&self) -> Option<usize> {
        match self {
            GradeError::Look { column, .. } => *column,
            _ => None,
        }
    }

    /// A look or schedule error at `at` (line, column), if known.
    pub(crate) fn look(at: Option<(usize, usize)>, message: String) -> Self {
        GradeError::Look {
            file: None,
            line: at.map(|a| a.0),
            column: at.map(|a| a.1),
            message,
        }
    }

    fn with_file(self, path: &Path) -> Self {
        match self {
            GradeError::Look {
                file: None,
                line,
                column,
                message,
            } => GradeError::Look {
                file: Some(path.to_path_buf()),
                line,
                column,
                message,
            },
            e => e,
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Time of day
// ---------------------------------------------------------------------------------------------

/// Looks keyed by hour of day ("night mood != day mood"). [`LookSchedule::sample`] blends the
/// two keys around an hour linearly, wrapping around midnight, so the grade follows the sun.
///
/// As a file:
///
/// ```toml
/// [[keyframe]]
/// hour = 6.0
/// file = "sunset.toml"        # a look file, relative to this file
///
/// [[keyframe]]
/// hour = 12.0
/// [keyframe.look.adjust]      # or the look inline
/// saturation = 1.1
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct LookSchedule {
    keys: Vec<(f32, Look)>,
}

/// Another name for [`LookSchedule`].
pub type Looks = LookSchedule;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSchedule {
    keyframe: Vec<RawKey>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawKey {
    hour: f32,
    file: Option<PathBuf>,
    look: Option<Look>,
}

impl LookSchedule {
    /// A schedule from (hour, look) pairs; hours in [0, 24) and distinct, at least one key.
    pub fn new(mut keys: Vec<(f32, Look)>) -> Result<LookSchedule, String> {
        if keys.is_empty() {
            return Err("a look schedule needs at least one keyframe".into());
        }
        for (h, look) in &keys {
            if !(h.is_finite() && (0.0..24.0).contains(h)) {
                return Err(format!("hour = {h} is out of range [0, 24)"));
            }
            look.validate()
                .map_err(|i| format!("look at hour {h}: {i}"))?;
        }
        keys.sort_by(|a, b| a.0.total_cmp(&b.0));
        if let Some(w) = keys.windows(2).find(|w| w[0].0 == w[1].0) {
            return Err(format!("two keyframes at hour {}", w[0].0));
        }
        Ok(LookSchedule { keys })
    }

    /// The same look at every hour.
    pub fn constant(look: Look) -> LookSchedule {
        LookSchedule {
            keys: vec![(0.0, look)],
        }
    }

    /// The keyframes, sorted by hour.
    pub fn keys(&self) -> &[(f32, Look)] {
        &self.keys
    }

    /// The look at `hour` (any real number; taken modulo 24).
    pub fn sample(&self, hour: f32) -> Look {
        let n = self.keys.len();
        if n == 1 || !hour.is_finite() {
            return self.keys[0].1.clone();
        }
        let h = hour.rem_euclid(24.0);
        // The last key at or before h (wrapping to the last key of the day before).
        let next = self.keys.iter().position(|(k, _)| *k > h).unwrap_or(n);
        let i0 = (next + n - 1) % n;
        let i1 = next % n;
        let (h0, a) = &self.keys[i0];
        let (h1, b) = &self.keys[i1];
        let span = (h1 - h0).rem_euclid(24.0);
        let t = if span > 0.0 {
            (h - h0).rem_euclid(24.0) / span
        } else {
            0.0
        };
        Look::lerp(a, b, t)
    }

    /// Parse a schedule from TOML (see the type's documentation). Look files and LUTs are
    /// resolved against `base_dir`, and must stay inside it (see
    /// [`LookSchedule::from_toml_str_in`]).
    pub fn from_toml_str(src: &str, base_dir: &Path) -> Result<LookSchedule, GradeError> {
        Self::from_toml_str_in(
            src,
            &crate::limits::AssetDir::new(base_dir, crate::limits::PathPolicy::default()),
        )
    }

    /// [`LookSchedule::from_toml_str`] with keyframe files and LUTs resolved by `assets`
    /// (relative to its folder, inside its root unless its policy allows any path).
    pub fn from_toml_str_in(
        src: &str,
        assets: &crate::limits::AssetDir,
    ) -> Result<LookSchedule, GradeError> {
        let load = |file: &Path| -> Result<Look, GradeError> {
            let path = assets
                .resolve(&file.to_string_lossy())
                .map_err(|m| GradeError::look(None, m))?;
            Look::load_in(&path, assets)
        };
        Self::from_toml_str_with(src, assets, &load)
    }

    /// [`LookSchedule::from_toml_str_in`] with keyframe look files read by `load` (given the
    /// path as written), e.g. from the project's embedded assets. Inline looks' LUTs are
    /// resolved by `assets`.
    pub fn from_toml_str_with(
        src: &str,
        assets: &crate::limits::AssetDir,
        load: &dyn Fn(&Path) -> Result<Look, GradeError>,
    ) -> Result<LookSchedule, GradeError> {
        let raw: RawSchedule = toml::from_str(src).map_err(|e| toml_error(src, &e))?;
        let mut keys = Vec::with_capacity(raw.keyframe.len());
        if raw.keyframe.is_empty() {
            return Err(GradeError::look(
                None,
                "a look schedule needs at least one [[keyframe]]".into(),
            ));
        }
        for (i, k) in raw.keyframe.into_iter().enumerate() {
            let prefix = format!("keyframe[{i}].");
            let at = |key: &str| place_of_key(src, &format!("{prefix}{key}"));
            if !(k.hour.is_finite() && (0.0..24.0).contains(&k.hour)) {
                return Err(GradeError::look(
                    at("hour"),
                    format!("{prefix}hour = {} is out of range [0, 24)", k.hour),
                ));
            }
            let look = match (k.file, k.look) {
                (Some(file), None) => load(&file).map_err(|e| match e {
                    GradeError::Io { path, source } => GradeError::look(
                        at("file"),
                        format!("{prefix}file: cannot read '{}': {source}", path.display()),
                    ),
                    // A path refused before any file was read: its place is this key.
                    GradeError::Look {
                        file: None,
                        line: None,
                        message,
                        ..
                    } => GradeError::look(at("file"), format!("{prefix}file: {message}")),
                    e => e,
                })?,
                (None, Some(mut look)) => {
                    let p = format!("{prefix}look.");
                    look.validate().map_err(|i| issue_error(src, &p, &i))?;
                    look.load_lut(src, &p, assets)?;
                    look
                }
                _ => {
                    return Err(GradeError::look(
                        at("hour"),
                        format!("{prefix}: give exactly one of `file` or `look`"),
                    ));
                }
            };
            keys.push((k.hour, look));
        }
        LookSchedule::new(keys).map_err(|message| GradeError::look(None, message))
    }

    /// Read and parse a schedule file; its look files and LUTs must be in its folder.
    pub fn load(path: &Path) -> Result<LookSchedule, GradeError> {
        let base = path.parent().unwrap_or(Path::new("."));
        let assets = crate::limits::AssetDir::new(base, crate::limits::PathPolicy::default());
        LookSchedule::load_in(path, &assets)
    }

    /// Read and parse a schedule file whose files are resolved relative to its folder, within
    /// the root and policy of `assets` (a scene's, for a schedule the scene names).
    pub fn load_in(
        path: &Path,
        assets: &crate::limits::AssetDir,
    ) -> Result<LookSchedule, GradeError> {
        let src = read_text(path)?;
        let here = assets.at(path.parent().unwrap_or(Path::new(".")));
        LookSchedule::from_toml_str_in(&src, &here).map_err(|e| e.with_file(path))
    }
}

// ---------------------------------------------------------------------------------------------
// Places in the text
// ---------------------------------------------------------------------------------------------

/// A look or schedule file, read within [`crate::limits`] (a regular file, at most the size
/// limit of look files, UTF-8: a bad byte is an error at its line and column).
fn read_text(path: &Path) -> Result<String, GradeError> {
    use crate::limits::{FileError, FileKind};
    crate::limits::read_text(path, FileKind::Look).map_err(|e| match e {
        FileError::NotUtf8 { line, column } => GradeError::Look {
            file: Some(path.to_path_buf()),
            line: Some(line),
            column: Some(column),
            message: "not UTF-8 text".into(),
        },
        e => GradeError::Io {
            path: path.to_path_buf(),
            source: e.into(),
        },
    })
}

/// The 1-based line of byte offset `at` in `src`.
pub(crate) fn line_at(src: &str, at: usize) -> usize {
    line_col(src, at).0
}

/// The 1-based line and column (in characters) of byte offset `at` in `src`.
fn line_col(src: &str, at: usize) -> (usize, usize) {
    let mut at = at.min(src.len());
    while !src.is_char_boundary(at) {
        at -= 1;
    }
    let before = &src[..at];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (
        1 + before.matches('\n').count(),
        1 + before[line_start..].chars().count(),
    )
}

/// A TOML error (syntax, unknown key, wrong type) at the place its span starts.
fn toml_error(src: &str, e: &toml::de::Error) -> GradeError {
    GradeError::look(
        e.span().map(|s| line_col(src, s.start)),
        e.message().trim_end().to_string(),
    )
}

/// A [`LookIssue`] of the look at `prefix` (`keyframe[1].look.`, or empty for a look file),
/// at the place of its value.
fn issue_error(src: &str, prefix: &str, issue: &LookIssue) -> GradeError {
    let key = format!("{prefix}{}", issue.key);
    // The key's value, or its section when the key was left at its default.
    let at = place_of_key(src, &key).or_else(|| place_of_key(src, key.rsplit_once('.')?.0));
    GradeError::look(at, format!("{prefix}{}", issue.message))
}

/// The line and column where the value of a dotted key (`keyframe[1].look.levels.gamma`) is
/// written.
fn place_of_key(src: &str, key: &str) -> Option<(usize, usize)> {
    use toml::de::{DeTable, DeValue};
    let doc = DeTable::parse(src).ok()?;
    let mut segments = Vec::new();
    for part in key.split('.') {
        match part.split_once('[') {
            Some((name, idx)) => {
                segments.push((name, None));
                segments.push(("", idx.trim_end_matches(']').parse::<usize>().ok()));
            }
            None => segments.push((part, None)),
        }
    }
    let mut table = doc.get_ref();
    let mut span = None;
    let mut value: Option<&toml::Spanned<DeValue<'_>>> = None;
    for (name, index) in segments {
        let v = match (value.map(|v| v.get_ref()), index) {
            (Some(DeValue::Array(a)), Some(i)) => a.get(i)?,
            (None, None) => table.get(name)?,
            (Some(DeValue::Table(t)), None) => t.get(name)?,
            _ => return None,
        };
        if let DeValue::Table(t) = v.get_ref() {
            table = t;
        }
        span = Some(v.span());
        value = Some(v);
    }
    span.map(|s| line_col(src, s.start))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_identity_and_valid() {
        assert!(Look::default().is_identity());
        Look::default().validate().unwrap();
    }

    #[test]
    fn line_lookup() {
        let src = "[adjust]\nbrightness = 1.0\n\n[levels]\ngamma = 0.01\n";
        let e = Look::from_toml_str(src, Path::new(".")).unwrap_err();
        assert_eq!(e.line(), Some(5), "{e}");
        let src = "[[keyframe]]\nhour = 1\n[keyframe.look.adjust]\ncontrast = 9\n";
        let e = LookSchedule::from_toml_str(src, Path::new(".")).unwrap_err();
        assert_eq!(e.line(), Some(4), "{e}");
    }

    #[test]
    fn columns_count_characters_from_one() {
        // The unknown key, after a two-byte character on its line.
        let src = "[adjust]\n\"é\" = 1\n";
        let e = Look::from_toml_str(src, Path::new(".")).unwrap_err();
        assert_eq!((e.line(), e.column()), (Some(2), Some(1)), "{e}");
        // A value out of range: the column of the value.
        let src = "[levels]\n  gamma =  0.01\n";
        let e = Look::from_toml_str(src, Path::new(".")).unwrap_err();
        assert_eq!((e.line(), e.column()), (Some(2), Some(12)), "{e}");
        assert!(
            e.to_string()
                .starts_with("line 2, column 12: levels.gamma = 0.01"),
            "{e}"
        );
        assert_eq!(line_col("aé\nb", 4), (2, 1));
        assert_eq!(line_col("aé\nb", 3), (1, 3));
    }

    #[test]
    fn integers_are_numbers() {
        let look = Look::from_toml_str("[adjust]\ncontrast = 2\n", Path::new(".")).unwrap();
        assert_eq!(look.adjust.contrast, 2.0);
    }

    #[test]
    fn schedule_wraps_midnight() {
        let mut night = Look::default();
        night.adjust.saturation = 0.5;
        let mut day = Look::default();
        day.adjust.saturation = 1.5;
        let s = LookSchedule::new(vec![(22.0, night.clone()), (10.0, day.clone())]).unwrap();
        assert_eq!(s.sample(22.0).adjust.saturation, 0.5);
        assert_eq!(s.sample(10.0).adjust.saturation, 1.5);
        // 22 → 10 is 12 hours; 4:00 is half way.
        assert!((s.sample(4.0).adjust.saturation - 1.0).abs() < 1e-6);
        assert!((s.sample(16.0).adjust.saturation - 1.0).abs() < 1e-6);
        assert!((s.sample(28.0).adjust.saturation - 1.0).abs() < 1e-6);
    }
}
