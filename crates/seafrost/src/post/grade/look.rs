//! One colour grade: the [`Look`] and its parts, one per step of the grade (see the module
//! documentation of [`super`] for the order and the formulas), with the look file's parser.

use super::Cube;
use super::{GradeError, issue_error, line_of_key, read_text, toml_error};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

// ---------------------------------------------------------------------------------------------
// Settings
// ---------------------------------------------------------------------------------------------

/// Step 1: sharpening by extrapolation from a 3×3 binomial blur (Haeberli & Voorhies 1994).
///
/// `c' = lerp(blur(c), c, 1 + amount)`. Range −1 ..= 4; 0 is off, −1 gives the blur itself.
/// Known artifact: large amounts ring (dark/bright halos) around hard edges and amplify noise
/// and grain; it is not point-wise, so a `.cube` export cannot hold it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Sharpen {
    pub amount: f32,
}

impl Default for Sharpen {
    fn default() -> Self {
        Sharpen { amount: 0.0 }
    }
}

impl Sharpen {
    pub const AMOUNT: (f32, f32) = (-1.0, 4.0);
    pub fn is_identity(&self) -> bool {
        self.amount == 0.0
    }
}

/// Step 2: levels, as in Photoshop and Far Cry: an input range stretched to an output range,
/// with a gamma on the normalised value.
///
/// `c' = out_black + (out_white − out_black)·saturate((c − in_black)/(in_white − in_black))^(1/gamma)`.
/// `in_black < in_white`, both in [0, 1]; `gamma` in [0.1, 10] (above 1 brightens the
/// midtones); `out_black` and `out_white` in [0, 1] (out_black > out_white inverts).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Levels {
    pub in_black: f32,
    pub in_white: f32,
    pub gamma: f32,
    pub out_black: f32,
    pub out_white: f32,
}

impl Default for Levels {
    fn default() -> Self {
        Levels {
            in_black: 0.0,
            in_white: 1.0,
            gamma: 1.0,
            out_black: 0.0,
            out_white: 1.0,
        }
    }
}

impl Levels {
    pub const GAMMA: (f32, f32) = (0.1, 10.0);
    /// The smallest input range, to keep the division well conditioned.
    pub const MIN_INPUT_RANGE: f32 = 1.0 / 255.0;
    pub fn is_identity(&self) -> bool {
        *self == Levels::default()
    }
}

/// Steps 3–5: brightness, contrast and saturation, each an extrapolation from a degenerate
/// image (black, mid grey, the luma image) in the sense of Haeberli & Voorhies 1994.
/// Each is in [0, 4]; 1 is the identity; values above 1 extrapolate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Adjust {
    pub brightness: f32,
    pub contrast: f32,
    pub saturation: f32,
}

impl Default for Adjust {
    fn default() -> Self {
        Adjust {
            brightness: 1.0,
            contrast: 1.0,
            saturation: 1.0,
        }
    }
}

impl Adjust {
    pub const RANGE: (f32, f32) = (0.0, 4.0);
    pub fn is_identity(&self) -> bool {
        *self == Adjust::default()
    }
}

/// Step 6: the seed's single selective colour correction, done in CMYK.
///
/// Pixels near `color` (Euclidean distance in RGB under 1) get `cmyk` added to their CMYK
/// values, weighted by closeness. `color` in [0, 1]³, `cmyk` in [−1, 1]⁴; a zero `cmyk` is off.
/// Known artifact: the range is a sphere of radius 1 in RGB, so it is wide: a pure red target
/// also touches oranges, magentas and greys.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Selective {
    pub color: [f32; 3],
    pub cmyk: [f32; 4],
}

impl Default for Selective {
    fn default() -> Self {
        Selective {
            color: [1.0, 0.0, 0.0],
            cmyk: [0.0; 4],
        }
    }
}

impl Selective {
    pub fn is_identity(&self) -> bool {
        self.cmyk == [0.0; 4]
    }
}

/// Step 7: the seed's photo filter: blend toward a "mood colour" that follows the pixel's
/// luma (black in the shadows, the colour at mid grey, white in the highlights).
///
/// `color` in [0, 1]³; `density` in [0, 10], 0 is off (the seed's user ratio `fRatio`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PhotoFilter {
    pub color: [f32; 3],
    pub density: f32,
}

impl Default for PhotoFilter {
    fn default() -> Self {
        PhotoFilter {
            color: [1.0, 0.5, 0.2],
            density: 0.0,
        }
    }
}

impl PhotoFilter {
    pub const DENSITY: (f32, f32) = (0.0, 10.0);
    pub fn is_identity(&self) -> bool {
        self.density == 0.0
    }
}

/// Step 9: film grain.
///
/// Zero-mean triangular noise n in (−1, 1) (standard deviation 1/√6 ≈ 0.408), the same for
/// the three channels, from a PCG integer hash of pixel, frame and seed:
/// `c' = saturate(c + amount·n·(1 − luma_weight·lum(c)))`. `amount` in [0, 1], 0 is off;
/// `luma_weight` in [0, 1] makes grain show less in highlights.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Grain {
    pub amount: f32,
    pub seed: u32,
    pub luma_weight: f32,
}

impl Default for Grain {
    fn default() -> Self {
        Grain {
            amount: 0.0,
            seed: 0,
            luma_weight: 0.0,
        }
    }
}

impl Grain {
    pub const AMOUNT: (f32, f32) = (0.0, 1.0);
    pub fn is_identity(&self) -> bool {
        self.amount == 0.0
    }
}

/// Step 8: a `.cube` 3D LUT (or 1D LUT, or shaper + 3D) carried by the look, applied after
/// steps 1–7 with trilinear interpolation: `c' = lerp(c, lut(c), mix)`, `mix` in [0, 1].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LookLut {
    /// The `.cube` file, relative to the look file.
    pub file: PathBuf,
    #[serde(default = "one")]
    pub mix: f32,
    /// The parsed table (filled when the look is loaded, or by the caller).
    #[serde(skip)]
    pub cube: Option<Arc<Cube>>,
}

fn one() -> f32 {
    1.0
}

impl LookLut {
    /// A LUT from a parsed cube, applied fully.
    pub fn from_cube(cube: Cube) -> Self {
        LookLut {
            file: PathBuf::new(),
            mix: 1.0,
            cube: Some(Arc::new(cube)),
        }
    }
}

/// One colour grade. `Look::default()` is the identity.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Look {
    pub sharpen: Sharpen,
    pub levels: Levels,
    pub adjust: Adjust,
    pub selective: Selective,
    pub photo_filter: PhotoFilter,
    pub grain: Grain,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lut: Option<LookLut>,
}

/// A value out of range, found by [`Look::validate`]: the dotted key and what is wrong.
#[derive(Clone, Debug, PartialEq)]
pub struct LookIssue {
    /// e.g. `levels.gamma`.
    pub key: String,
    pub message: String,
}

impl fmt::Display for LookIssue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.key, self.message)
    }
}

fn check(key: &str, v: f32, (lo, hi): (f32, f32)) -> Result<(), LookIssue> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(LookIssue {
            key: key.to_string(),
            message: format!("{v} is out of range [{lo}, {hi}]"),
        })
    }
}

fn check_all(key: &str, v: &[f32], range: (f32, f32)) -> Result<(), LookIssue> {
    match v.iter().position(|&x| check(key, x, range).is_err()) {
        None => Ok(()),
        Some(i) => Err(LookIssue {
            key: key.to_string(),
            message: format!(
                "{v:?}: component {i} is out of range [{}, {}]",
                range.0, range.1
            ),
        }),
    }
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

    /// Check every range. The issue names the key.
    pub fn validate(&self) -> Result<(), LookIssue> {
        check("sharpen.amount", self.sharpen.amount, Sharpen::AMOUNT)?;
        let l = &self.levels;
        check("levels.in_black", l.in_black, (0.0, 1.0))?;
        check("levels.in_white", l.in_white, (0.0, 1.0))?;
        if l.in_white - l.in_black < Levels::MIN_INPUT_RANGE {
            return Err(LookIssue {
                key: "levels.in_white".into(),
                message: format!(
                    "{} must exceed in_black = {} by at least 1/255",
                    l.in_white, l.in_black
                ),
            });
        }
        check("levels.gamma", l.gamma, Levels::GAMMA)?;
        check("levels.out_black", l.out_black, (0.0, 1.0))?;
        check("levels.out_white", l.out_white, (0.0, 1.0))?;
        check("adjust.brightness", self.adjust.brightness, Adjust::RANGE)?;
        check("adjust.contrast", self.adjust.contrast, Adjust::RANGE)?;
        check("adjust.saturation", self.adjust.saturation, Adjust::RANGE)?;
        check_all("selective.color", &self.selective.color, (0.0, 1.0))?;
        check_all("selective.cmyk", &self.selective.cmyk, (-1.0, 1.0))?;
        check_all("photo_filter.color", &self.photo_filter.color, (0.0, 1.0))?;
        check(
            "photo_filter.density",
            self.photo_filter.density,
            PhotoFilter::DENSITY,
        )?;
        check("grain.amount", self.grain.amount, Grain::AMOUNT)?;
        check("grain.luma_weight", self.grain.luma_weight, (0.0, 1.0))?;
        if let Some(lut) = &self.lut {
            check("lut.mix", lut.mix, (0.0, 1.0))?;
            if let Some(cube) = &lut.cube {
                cube.validate().map_err(|message| LookIssue {
                    key: "lut.file".into(),
                    message,
                })?;
            }
        }
        Ok(())
    }

    /// Parse a look from TOML. A `[lut]` file is resolved against `base_dir` and loaded.
    /// Errors name the line.
    pub fn from_toml_str(src: &str, base_dir: &Path) -> Result<Look, GradeError> {
        let mut look: Look = toml::from_str(src).map_err(|e| toml_error(src, &e))?;
        look.validate().map_err(|i| issue_error(src, "", &i))?;
        look.load_lut(src, "", base_dir)?;
        Ok(look)
    }

    /// Read and parse a look file (see [`Look::from_toml_str`]).
    pub fn load(path: &Path) -> Result<Look, GradeError> {
        let src = read_text(path)?;
        let base = path.parent().unwrap_or(Path::new("."));
        Look::from_toml_str(&src, base).map_err(|e| e.with_file(path))
    }

    /// The look as TOML (the LUT is referred to by its file name).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    pub(super) fn load_lut(&mut self, src: &str, prefix: &str, base_dir: &Path) -> Result<(), GradeError> {
        if let Some(lut) = &mut self.lut
            && lut.cube.is_none()
        {
            let path = base_dir.join(&lut.file);
            let cube = Cube::load(&path).map_err(|e| match e {
                GradeError::Io { path, source } => GradeError::Look {
                    file: None,
                    line: line_of_key(src, &format!("{prefix}lut.file")),
                    message: format!("lut.file: cannot read '{}': {source}", path.display()),
                },
                e => e,
            })?;
            lut.cube = Some(Arc::new(cube));
        }
        Ok(())
    }

    /// Blend two looks: every number is interpolated linearly; the grain seed is the nearer
    /// look's. A LUT fades in or out through `mix` when only one look has it, and switches
    /// at t = 0.5 when the two carry different LUTs.
    pub fn lerp(a: &Look, b: &Look, t: f32) -> Look {
        let t = t.clamp(0.0, 1.0);
        // x(1 − t) + y·t is exact at both ends, so a schedule returns its keyframes exactly.
        let f = |x: f32, y: f32| x * (1.0 - t) + y * t;
        let f3 = |x: [f32; 3], y: [f32; 3]| [f(x[0], y[0]), f(x[1], y[1]), f(x[2], y[2])];
        let f4 =
            |x: [f32; 4], y: [f32; 4]| [f(x[0], y[0]), f(x[1], y[1]), f(x[2], y[2]), f(x[3], y[3])];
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
            sharpen: Sharpen {
                amount: f(a.sharpen.amount, b.sharpen.amount),
            },
            levels: Levels {
                in_black: f(a.levels.in_black, b.levels.in_black),
                in_white: f(a.levels.in_white, b.levels.in_white),
                gamma: f(a.levels.gamma, b.levels.gamma),
                out_black: f(a.levels.out_black, b.levels.out_black),
                out_white: f(a.levels.out_white, b.levels.out_white),
            },
            adjust: Adjust {
                brightness: f(a.adjust.brightness, b.adjust.brightness),
                contrast: f(a.adjust.contrast, b.adjust.contrast),
                saturation: f(a.adjust.saturation, b.adjust.saturation),
            },
            selective: Selective {
                color: f3(a.selective.color, b.selective.color),
                cmyk: f4(a.selective.cmyk, b.selective.cmyk),
            },
            photo_filter: PhotoFilter {
                color: f3(a.photo_filter.color, b.photo_filter.color),
                density: f(a.photo_filter.density, b.photo_filter.density),
            },
            grain: Grain {
                amount: f(a.grain.amount, b.grain.amount),
                seed: if t < 0.5 { a.grain.seed } else { b.grain.seed },
                luma_weight: f(a.grain.luma_weight, b.grain.luma_weight),
            },
            lut,
        }
    }
}
