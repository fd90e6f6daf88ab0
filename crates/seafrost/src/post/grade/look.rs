//! One colour grade: the [`Look`] and its parts, one per step of the grade (see the module
//! documentation of [`super`] for the order and the formulas), with the look file's parser.
//!
//! Each part is declared once with [`settings_struct!`](crate::settings_struct): its keys (the
//! look file's, under the part's table `[levels]`), defaults (the identity), ranges and the
//! viewer's labels. From that declaration the look file is read ([`schema::table`]: unknown
//! keys and wrong types are TOML errors at their place), [`Look::validate`] checks the ranges
//! ([`schema`]; the one cross-field rule, `in_white − in_black ≥ 1/255`, is explicit), and the
//! viewer draws its sliders. The parts' `PATH` is their table's name in the look, so messages
//! name a value as `levels.gamma`.

use super::Cube;
use super::{GradeError, issue_error, place_of_key, read_text, toml_error};
use crate::limits::{AssetDir, PathPolicy};
use crate::schema::{self, Mut, Ref, Settings};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

// ---------------------------------------------------------------------------------------------
// Settings
// ---------------------------------------------------------------------------------------------

crate::settings_struct! {
    /// Step 1: sharpening by extrapolation from a 3×3 binomial blur (Haeberli & Voorhies 1994).
    ///
    /// `c' = lerp(blur(c), c, 1 + amount)`. Known artifact: large amounts ring (dark/bright
    /// halos) around hard edges and amplify noise and grain; it is not point-wise, so a
    /// `.cube` export cannot hold it.
    #[derive(Clone, Debug, PartialEq)]
    pub struct Sharpen in "sharpen" {
        /// Extrapolation away from the blur, [−1, 4]: 0 is off, −1 gives the blur itself.
        pub amount: f32 = 0.0 => "sharpen", range(-1.0, 4.0);
    }
}

impl Sharpen {
    pub fn is_identity(&self) -> bool {
        self.amount == 0.0
    }
}

crate::settings_struct! {
    /// Step 2: levels, as in Photoshop and Far Cry: an input range stretched to an output
    /// range, with a gamma on the normalised value.
    ///
    /// `c' = out_black + (out_white − out_black)·saturate((c − in_black)/(in_white − in_black))^(1/gamma)`.
    /// Besides the ranges, `in_white − in_black` must be at least
    /// [`Levels::MIN_INPUT_RANGE`].
    #[derive(Clone, Debug, PartialEq)]
    pub struct Levels in "levels" {
        /// Input value that maps to `out_black`, [0, 1] (below `in_white`).
        pub in_black: f32 = 0.0 => "input black", range(0.0, 1.0);
        /// Input value that maps to `out_white`, [0, 1] (above `in_black`).
        pub in_white: f32 = 1.0 => "input white", range(0.0, 1.0);
        /// Gamma on the normalised input, [0.1, 10]: above 1 brightens the midtones.
        pub gamma: f32 = 1.0 => "gamma", range(0.1, 10.0), log(1e-3);
        /// Output value of `in_black`, [0, 1] (out_black > out_white inverts).
        pub out_black: f32 = 0.0 => "output black", range(0.0, 1.0);
        /// Output value of `in_white`, [0, 1].
        pub out_white: f32 = 1.0 => "output white", range(0.0, 1.0);
    }
}

impl Levels {
    /// The smallest input range, to keep the division well conditioned.
    pub const MIN_INPUT_RANGE: f32 = 1.0 / 255.0;
    pub fn is_identity(&self) -> bool {
        *self == Levels::default()
    }
}

crate::settings_struct! {
    /// Steps 3–5: brightness, contrast and saturation, each an extrapolation from a degenerate
    /// image (black, mid grey, the luma image) in the sense of Haeberli & Voorhies 1994: 1 is
    /// the identity, values above 1 extrapolate.
    #[derive(Clone, Debug, PartialEq)]
    pub struct Adjust in "adjust" {
        /// `c·brightness` (from black), [0, 4].
        pub brightness: f32 = 1.0 => "brightness", range(0.0, 4.0);
        /// `(c − 0.5)·contrast + 0.5` (from mid grey), [0, 4].
        pub contrast: f32 = 1.0 => "contrast", range(0.0, 4.0);
        /// `lerp(lum(c), c, saturation)` (from the luma image), [0, 4].
        pub saturation: f32 = 1.0 => "saturation", range(0.0, 4.0);
    }
}

impl Adjust {
    pub fn is_identity(&self) -> bool {
        *self == Adjust::default()
    }
}

crate::settings_struct! {
    /// Step 6: the seed's single selective colour correction, done in CMYK.
    ///
    /// Pixels near `color` (Euclidean distance in RGB under 1) get `cmyk` added to their CMYK
    /// values, weighted by closeness. Known artifact: the range is a sphere of radius 1 in
    /// RGB, so it is wide: a pure red target also touches oranges, magentas and greys.
    #[derive(Clone, Debug, PartialEq)]
    pub struct Selective in "selective" {
        /// The colour to correct, each channel in [0, 1].
        pub color: [f32; 3] = [1.0, 0.0, 0.0] => "target colour", range(0.0, 1.0);
        /// Added to the CMYK values of colours near the target, each in [−1, 1]; 0 is off.
        pub cmyk: [f32; 4] = [0.0; 4] => "CMYK", range(-1.0, 1.0);
    }
}

impl Selective {
    pub fn is_identity(&self) -> bool {
        self.cmyk == [0.0; 4]
    }
}

crate::settings_struct! {
    /// Step 7: the seed's photo filter: blend toward a "mood colour" that follows the pixel's
    /// luma (black in the shadows, the colour at mid grey, white in the highlights).
    #[derive(Clone, Debug, PartialEq)]
    pub struct PhotoFilter in "photo_filter" {
        /// The mood colour, each channel in [0, 1].
        pub color: [f32; 3] = [1.0, 0.5, 0.2] => "filter colour", range(0.0, 1.0);
        /// How strongly the image moves toward the mood colour, [0, 10]; 0 is off (the seed's
        /// user ratio `fRatio`).
        pub density: f32 = 0.0 => "density", range(0.0, 10.0);
    }
}

impl PhotoFilter {
    pub fn is_identity(&self) -> bool {
        self.density == 0.0
    }
}

crate::settings_struct! {
    /// Step 9: film grain.
    ///
    /// Zero-mean triangular noise n in (−1, 1) (standard deviation 1/√6 ≈ 0.408), the same for
    /// the three channels, from a PCG integer hash of pixel, frame and seed:
    /// `c' = saturate(c + amount·n·(1 − luma_weight·lum(c)))`.
    #[derive(Clone, Debug, PartialEq)]
    pub struct Grain in "grain" {
        /// Strength of the noise, [0, 1]; 0 is off.
        pub amount: f32 = 0.0 => "amount", range(0.0, 1.0);
        /// Seed of the hash (any u32): another seed, another noise.
        pub seed: u32 = 0 => "seed";
        /// How much less grain shows in highlights, [0, 1].
        pub luma_weight: f32 = 0.0 => "luma weight", range(0.0, 1.0);
    }
}

impl Grain {
    pub fn is_identity(&self) -> bool {
        self.amount == 0.0
    }
}

crate::settings_struct! {
    /// Step 8: a `.cube` 3D LUT (or 1D LUT, or shaper + 3D) carried by the look, applied after
    /// steps 1–7 with trilinear interpolation: `c' = lerp(c, lut(c), mix)`.
    ///
    /// Only `mix` is a setting of the schema; `file` (a path, which the schema has no kind
    /// for, and required) and `cube` (no key: the parsed table) are the look's to handle, so
    /// the `[lut]` table is read and written through `RawLut`, not [`schema::table`].
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    #[serde(from = "RawLut", into = "RawLut")]
    pub struct LookLut in "lut" {
        /// Blend of the LUT's output over its input, [0, 1]; 0 is off.
        pub mix: f32 = 1.0 => "LUT mix", range(0.0, 1.0);
    }
    nested {
        /// The `.cube` file, relative to the look file.
        pub file: PathBuf = PathBuf::new();
        /// The parsed table (filled when the look is loaded, or by the caller).
        pub cube: Option<Arc<Cube>> = None;
    }
}

/// The look file's `[lut]` table: `file` required, `mix` defaulting to the declared default.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLut {
    file: PathBuf,
    #[serde(default = "default_mix")]
    mix: f32,
}

fn default_mix() -> f32 {
    LookLut::default().mix
}

impl From<RawLut> for LookLut {
    fn from(r: RawLut) -> Self {
        LookLut {
            file: r.file,
            mix: r.mix,
            cube: None,
        }
    }
}

impl From<LookLut> for RawLut {
    fn from(l: LookLut) -> Self {
        RawLut {
            file: l.file,
            mix: l.mix,
        }
    }
}

impl LookLut {
    /// A LUT from a parsed cube, applied fully.
    pub fn from_cube(cube: Cube) -> Self {
        LookLut {
            cube: Some(Arc::new(cube)),
            ..LookLut::default()
        }
    }
}

/// One colour grade. `Look::default()` is the identity.
///
/// As a file, each part is a table of its own (`[levels]`), read through its schema.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Look {
    #[serde(with = "schema::table")]
    pub sharpen: Sharpen,
    #[serde(with = "schema::table")]
    pub levels: Levels,
    #[serde(with = "schema::table")]
    pub adjust: Adjust,
    #[serde(with = "schema::table")]
    pub selective: Selective,
    #[serde(with = "schema::table")]
    pub photo_filter: PhotoFilter,
    #[serde(with = "schema::table")]
    pub grain: Grain,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lut: Option<LookLut>,
}

/// A value out of range, found by [`Look::validate`].
#[derive(Clone, Debug, PartialEq)]
pub struct LookIssue {
    /// The dotted key of the value in the look, e.g. `levels.gamma` (to find it in a file).
    pub key: String,
    /// What is wrong, starting with the key: `levels.gamma = 0 is out of range [0.1, 10]`.
    pub message: String,
}

impl fmt::Display for LookIssue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

/// The declared ranges of a part (the schema's check, field by field so that the issue also
/// carries the key).
fn check_part<S: Settings>(s: &S) -> Result<(), LookIssue> {
    S::FIELDS.iter().try_for_each(|f| {
        f.check(s, S::PATH).map_err(|message| LookIssue {
            key: format!("{}.{}", S::PATH, f.key),
            message,
        })
    })
}

/// A part blended from `a` (t = 0) to `b` (t = 1): every `f32` field (and every element of
/// the `[f32; N]` ones) as `x(1 − t) + y·t`, which is exact at both ends; the other fields
/// (the grain seed) are the nearer part's.
fn lerp_part<S: Settings + Clone>(a: &S, b: &S, t: f32) -> S {
    let f = |x: f32, y: f32| x * (1.0 - t) + y * t;
    let mut out = if t < 0.5 { a.clone() } else { b.clone() };
    for field in S::FIELDS {
        match ((field.get)(a), (field.get)(b), (field.get_mut)(&mut out)) {
            (Ref::Float(x), Ref::Float(y), Mut::Float(o)) => *o = f(*x, *y),
            (Ref::Floats(x), Ref::Floats(y), Mut::Floats(o)) => {
                for ((o, x), y) in o.iter_mut().zip(x).zip(y) {
                    *o = f(*x, *y);
                }
            }
            _ => {}
        }
    }
    out
}

impl Look {
    /// True when grading with this look returns the input unchanged, so the pass is skipped.
    pub fn is_identity(&self) -> bool {
        self.sharpen.is_identity()
            && self.levels.is_identity()
            && self.adjust.is_identity()
            && self.selective.is_identity()
            && self.photo_filter.is_identity()
            && self.grain.is_identity()
            && self.lut_cube().is_none()
    }

    /// True when the look uses operations that a `.cube` LUT cannot hold (sharpen, grain).
    pub fn non_pointwise(&self) -> Vec<&'static str> {
        let mut v = Vec::new();
        if !self.sharpen.is_identity() {
            v.push("sharpen");
        }
        if !self.grain.is_identity() {
            v.push("grain");
        }
        v
    }

    /// The LUT to apply, if the look carries one that is loaded and has a non-zero mix.
    pub fn lut_cube(&self) -> Option<(&Arc<Cube>, f32)> {
        let l = self.lut.as_ref()?;
        let cube = l.cube.as_ref()?;
        (l.mix > 0.0).then_some((cube, l.mix))
    }

    /// Check every declared range (each part's schema), then the levels' input range and a
    /// carried cube. The issue names the key.
    pub fn validate(&self) -> Result<(), LookIssue> {
        check_part(&self.sharpen)?;
        check_part(&self.levels)?;
        let l = &self.levels;
        if l.in_white - l.in_black < Levels::MIN_INPUT_RANGE {
            return Err(LookIssue {
                key: "levels.in_white".into(),
                message: format!(
                    "levels.in_white = {} must exceed in_black = {} by at least 1/255",
                    l.in_white, l.in_black
                ),
            });
        }
        check_part(&self.adjust)?;
        check_part(&self.selective)?;
        check_part(&self.photo_filter)?;
        check_part(&self.grain)?;
        if let Some(lut) = &self.lut {
            check_part(lut)?;
            if let Some(cube) = &lut.cube {
                cube.validate().map_err(|message| LookIssue {
                    key: "lut.file".into(),
                    message: format!("lut.file: {message}"),
                })?;
            }
        }
        Ok(())
    }

    /// Parse a look from TOML. A `[lut]` file is resolved against `base_dir`, and must stay
    /// inside it (see [`Look::from_toml_str_in`] for another root or policy). Errors name the
    /// line.
    pub fn from_toml_str(src: &str, base_dir: &Path) -> Result<Look, GradeError> {
        Look::from_toml_str_in(src, &AssetDir::new(base_dir, PathPolicy::default()))
    }

    /// [`Look::from_toml_str`] with the `[lut]` file resolved by `assets`: relative to its
    /// folder, inside its root unless its policy is [`PathPolicy::Anywhere`]
    /// (`docs/RELIABILITY.md`, "Paths inside files").
    pub fn from_toml_str_in(src: &str, assets: &AssetDir) -> Result<Look, GradeError> {
        let mut look: Look = toml::from_str(src).map_err(|e| toml_error(src, &e))?;
        look.validate().map_err(|i| issue_error(src, "", &i))?;
        look.load_lut(src, "", assets)?;
        Ok(look)
    }

    /// Read and parse a look file (see [`Look::from_toml_str`]): its LUT must be in its folder.
    pub fn load(path: &Path) -> Result<Look, GradeError> {
        let base = path.parent().unwrap_or(Path::new("."));
        Look::load_in(path, &AssetDir::new(base, PathPolicy::default()))
    }

    /// Read and parse a look file whose LUT is resolved relative to the look's folder, within
    /// the root and policy of `assets` (a scene's, for a look the scene names).
    pub fn load_in(path: &Path, assets: &AssetDir) -> Result<Look, GradeError> {
        let src = read_text(path)?;
        let here = assets.at(path.parent().unwrap_or(Path::new(".")));
        Look::from_toml_str_in(&src, &here).map_err(|e| e.with_file(path))
    }

    /// The look as TOML (the LUT is referred to by its file name).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    pub(super) fn load_lut(
        &mut self,
        src: &str,
        prefix: &str,
        assets: &AssetDir,
    ) -> Result<(), GradeError> {
        if let Some(lut) = &mut self.lut
            && lut.cube.is_none()
        {
            let key = format!("{prefix}lut.file");
            let path = assets
                .resolve(&lut.file.to_string_lossy())
                .map_err(|m| GradeError::look(place_of_key(src, &key), format!("{key}: {m}")))?;
            let cube = Cube::load(&path).map_err(|e| match e {
                GradeError::Io { path, source } => GradeError::look(
                    place_of_key(src, &format!("{prefix}lut.file")),
                    format!("lut.file: cannot read '{}': {source}", path.display()),
                ),
                e => e,
            })?;
            lut.cube = Some(Arc::new(cube));
        }
        Ok(())
    }

    /// Blend two looks: every number is interpolated linearly (each part by its schema, see
    /// `lerp_part`); the grain seed is the nearer look's. A LUT fades in or out through `mix` when only one look has it, and switches
    /// at t = 0.5 when the two carry different LUTs.
    pub fn lerp(a: &Look, b: &Look, t: f32) -> Look {
        let t = t.clamp(0.0, 1.0);
        // x(1 − t) + y·t is exact at both ends, so a schedule returns its keyframes exactly.
        let f = |x: f32, y: f32| x * (1.0 - t) + y * t;
        let lut = match (&a.lut, &b.lut) {
            (None, None) => None,
            (Some(la), None) => Some(LookLut {
                mix: f(la.mix, 0.0),
                ..la.clone()
            }),
            (None, Some(lb)) => Some(LookLut {
                mix: f(0.0, lb.mix),
                ..lb.clone()
            }),
            (Some(la), Some(lb)) => {
                let same = match (&la.cube, &lb.cube) {
                    (Some(x), Some(y)) => Arc::ptr_eq(x, y) || x == y,
                    (None, None) => la.file == lb.file,
                    _ => false,
                };
                if same {
                    Some(LookLut {
                        mix: f(la.mix, lb.mix),
                        ..la.clone()
                    })
                } else if t < 0.5 {
                    Some(la.clone())
                } else {
                    Some(lb.clone())
                }
            }
        };
        Look {
            sharpen: lerp_part(&a.sharpen, &b.sharpen, t),
            levels: lerp_part(&a.levels, &b.levels, t),
            adjust: lerp_part(&a.adjust, &b.adjust, t),
            selective: lerp_part(&a.selective, &b.selective, t),
            photo_filter: lerp_part(&a.photo_filter, &b.photo_filter, t),
            grain: lerp_part(&a.grain, &b.grain, t),
            lut,
        }
    }
}
