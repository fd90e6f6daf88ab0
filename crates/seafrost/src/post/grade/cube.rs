//! Adobe/Resolve `.cube` LUTs: parse, write, and apply with (tri)linear interpolation.
//!
//! The format is plain text: keyword lines, then one line of three numbers per table entry.
//! In a 3D table the red index varies fastest, then green, then blue.
//!
//! Supported:
//! - `TITLE "text"`, comments (`#` at the start of a line or after the numbers), blank lines;
//! - `LUT_3D_SIZE N` (2 ..= 256) and `LUT_1D_SIZE N` (2 ..= 65536);
//! - `DOMAIN_MIN r g b` / `DOMAIN_MAX r g b` (Adobe): the input range of the table (of the
//!   first table, when a file has two);
//! - `LUT_1D_INPUT_RANGE lo hi` / `LUT_3D_INPUT_RANGE lo hi` (Resolve);
//! - a 1D LUT alone (applied per channel), a 3D LUT alone, or a 1D *shaper* followed by a 3D
//!   table in the same file, as DaVinci Resolve writes them: both sizes in the header, the 1D
//!   entries first, then the 3D entries; the shaper is applied first.
//!
//! Anything else (other keywords, keywords after the table, a wrong number of entries,
//! non-numbers, sizes out of range) is rejected with the line number.
//!
//! Inputs outside the domain are clamped to it. Outputs are not clamped here.

use super::GradeError;
use std::fmt;
use std::path::Path;

/// The largest 3D size accepted.
pub const MAX_3D_SIZE: usize = 256;
/// The largest 1D size accepted.
pub const MAX_1D_SIZE: usize = 65536;

/// A malformed or unsupported `.cube` file: the 1-based line and what is wrong.
#[derive(Clone, Debug, PartialEq)]
pub struct CubeError {
    pub line: usize,
    pub message: String,
}

impl fmt::Display for CubeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}: {}", self.line, self.message)
    }
}

impl std::error::Error for CubeError {}

/// A 1D LUT: `size` entries per channel, mapping [domain_min, domain_max] per channel.
#[derive(Clone, Debug, PartialEq)]
pub struct Lut1d {
    pub size: usize,
    pub domain_min: [f32; 3],
    pub domain_max: [f32; 3],
    pub table: Vec<[f32; 3]>,
}

/// A 3D LUT of `size³` entries, index `r + size·(g + size·b)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Lut3d {
    pub size: usize,
    pub domain_min: [f32; 3],
    pub domain_max: [f32; 3],
    pub table: Vec<[f32; 3]>,
}

/// A parsed `.cube` file: a 1D table, a 3D table, or a 1D shaper followed by a 3D table.
#[derive(Clone, Debug, PartialEq)]
pub struct Cube {
    pub title: Option<String>,
    /// Applied first, per channel.
    pub shaper: Option<Lut1d>,
    pub lut3d: Option<Lut3d>,
}

/// The normalised lattice coordinate of `v` in a table of `n` entries over [lo, hi]: the
/// lower index and the fraction toward the next one. Shared by the CPU path and mirrored in
/// grade.wgsl.
#[inline]
pub(crate) fn lattice(v: f32, lo: f32, hi: f32, n: usize) -> (usize, f32) {
    let x = ((v - lo) / (hi - lo)).clamp(0.0, 1.0) * (n - 1) as f32;
    let i = (x.floor() as usize).min(n - 2);
    (i, x - i as f32)
}

impl Lut1d {
    /// Apply per channel with linear interpolation. (A malformed table — under 2 entries, or
    /// fewer than `size` — returns the input.)
    pub fn apply(&self, c: [f32; 3]) -> [f32; 3] {
        if self.size < 2 || self.table.len() < self.size {
            return c;
        }
        let mut out = [0.0; 3];
        for ch in 0..3 {
            let (i, f) = lattice(c[ch], self.domain_min[ch], self.domain_max[ch], self.size);
            let a = self.table[i][ch];
            let b = self.table[i + 1][ch];
            out[ch] = a + (b - a) * f;
        }
        out
    }
}

impl Lut3d {
    /// The identity table of the given size over [0, 1].
    pub fn identity(size: usize) -> Lut3d {
        Lut3d::bake(size, |c| c)
    }

    /// Sample `f` at the lattice points of [0, 1]³.
    pub fn bake(size: usize, f: impl Fn([f32; 3]) -> [f32; 3]) -> Lut3d {
        let size = size.clamp(2, MAX_3D_SIZE);
        let s = (size - 1) as f32;
        let mut table = Vec::with_capacity(size * size * size);
        for b in 0..size {
            for g in 0..size {
                for r in 0..size {
                    table.push(f([r as f32 / s, g as f32 / s, b as f32 / s]));
                }
            }
        }
        Lut3d {
            size,
            domain_min: [0.0; 3],
            domain_max: [1.0; 3],
            table,
        }
    }

    pub fn at(&self, r: usize, g: usize, b: usize) -> [f32; 3] {
        self.table[r + self.size * (g + self.size * b)]
    }

    /// Apply with trilinear interpolation. (A malformed table returns the input.)
    pub fn apply(&self, c: [f32; 3]) -> [f32; 3] {
        let n = self.size;
        if n < 2 || self.table.len() < n * n * n {
            return c;
        }
        let (r, fr) = lattice(c[0], self.domain_min[0], self.domain_max[0], n);
        let (g, fg) = lattice(c[1], self.domain_min[1], self.domain_max[1], n);
        let (b, fb) = lattice(c[2], self.domain_min[2], self.domain_max[2], n);
        let l = |a: [f32; 3], b: [f32; 3], t: f32| {
            [
                a[0] + (b[0] - a[0]) * t,
                a[1] + (b[1] - a[1]) * t,
                a[2] + (b[2] - a[2]) * t,
            ]
        };
        let c00 = l(self.at(r, g, b), self.at(r + 1, g, b), fr);
        let c10 = l(self.at(r, g + 1, b), self.at(r + 1, g + 1, b), fr);
        let c01 = l(self.at(r, g, b + 1), self.at(r + 1, g, b + 1), fr);
        let c11 = l(self.at(r, g + 1, b + 1), self.at(r + 1, g + 1, b + 1), fr);
        l(l(c00, c10, fg), l(c01, c11, fg), fb)
    }
}

fn err(line: usize, message: impl Into<String>) -> CubeError {
    CubeError {
        line,
        message: message.into(),
    }
}

fn parse_floats<const N: usize>(
    line: usize,
    what: &str,
    args: &[&str],
) -> Result<[f32; N], CubeError> {
    if args.len() != N {
        return Err(err(
            line,
            format!("{what} takes {N} numbers, found {}", args.len()),
        ));
    }
    let mut out = [0.0; N];
    for (o, a) in out.iter_mut().zip(args) {
        *o = a
            .parse::<f32>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| err(line, format!("{what}: `{a}` is not a finite number")))?;
    }
    Ok(out)
}

fn parse_size(line: usize, what: &str, args: &[&str], max: usize) -> Result<usize, CubeError> {
    let [a] = args else {
        return Err(err(
            line,
            format!("{what} takes one integer, found {} values", args.len()),
        ));
    };
    let n: usize = a
        .parse()
        .map_err(|_| err(line, format!("{what}: `{a}` is not a whole number")))?;
    if !(2..=max).contains(&n) {
        return Err(err(line, format!("{what} = {n} is out of range 2..={max}")));
    }
    Ok(n)
}

impl Cube {
    /// Check what the parser guarantees, for cubes built in code: at least one table, sizes
    /// in range, the right number of entries, finite values and non-empty domains.
    pub fn validate(&self) -> Result<(), String> {
        let domain = |lo: [f32; 3], hi: [f32; 3]| {
            (0..3).all(|i| lo[i].is_finite() && hi[i].is_finite() && lo[i] < hi[i])
        };
        let finite = |t: &[[f32; 3]]| t.iter().flatten().all(|v| v.is_finite());
        if self.shaper.is_none() && self.lut3d.is_none() {
            return Err("the cube has no table".into());
        }
        if let Some(s) = &self.shaper {
            if !(2..=MAX_1D_SIZE).contains(&s.size) || s.table.len() != s.size {
                return Err(format!(
                    "1D table: size {} with {} entries",
                    s.size,
                    s.table.len()
                ));
            }
            if !domain(s.domain_min, s.domain_max) || !finite(&s.table) {
                return Err("1D table: bad domain or non-finite entries".into());
            }
        }
        if let Some(t) = &self.lut3d {
            if !(2..=MAX_3D_SIZE).contains(&t.size) || t.table.len() != t.size.pow(3) {
                return Err(format!(
                    "3D table: size {} with {} entries",
                    t.size,
                    t.table.len()
                ));
            }
            if !domain(t.domain_min, t.domain_max) || !finite(&t.table) {
                return Err("3D table: bad domain or non-finite entries".into());
            }
        }
        Ok(())
    }

    /// A cube holding only a 3D table.
    pub fn from_3d(title: Option<String>, lut: Lut3d) -> Cube {
        Cube {
            title,
            shaper: None,
            lut3d: Some(lut),
        }
    }

    /// Parse `.cube` text (see the module documentation for what is supported).
    pub fn parse(src: &str) -> Result<Cube, CubeError> {
        let src = src.strip_prefix('\u{feff}').unwrap_or(src);
        let mut title = None;
        let mut size1 = None;
        let mut size3 = None;
        // Each with the line it was given on.
        let mut domain_min: Option<([f32; 3], usize)> = None;
        let mut domain_max: Option<([f32; 3], usize)> = None;
        let mut range1: Option<([f32; 2], usize)> = None;
        let mut range3: Option<([f32; 2], usize)> = None;
        let mut data: Vec<[f32; 3]> = Vec::new();
        let mut expected = 0usize;
        let mut last_line = 0usize;
        for (i, raw) in src.lines().enumerate() {
            let line = i + 1;
            last_line = line;
            let text = raw.trim();
            if text.is_empty() || text.starts_with('#') {
                continue;
            }
            let first = text.split_whitespace().next().unwrap_or("");
            let is_keyword = first
                .chars()
                .next()
                .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
                && first.parse::<f32>().is_err();
            if is_keyword {
                if !data.is_empty() {
                    return Err(err(line, format!("keyword `{first}` after the table data")));
                }
                if first == "TITLE" {
                    if title.is_some() {
                        return Err(err(line, "TITLE given twice"));
                    }
                    let rest = text["TITLE".len()..].trim();
                    let t = rest
                        .strip_prefix('"')
                        .and_then(|r| r.strip_suffix('"'))
                        .unwrap_or(rest);
                    title = Some(t.to_string());
                    continue;
                }
                let body = text.split('#').next().unwrap_or("");
                let args: Vec<&str> = body.split_whitespace().skip(1).collect();
                macro_rules! once {
                    ($slot:ident, $v:expr) => {{
                        if $slot.is_some() {
                            return Err(err(line, format!("{first} given twice")));
                        }
                        $slot = Some($v);
                    }};
                }
                match first {
                    "LUT_3D_SIZE" => once!(size3, parse_size(line, first, &args, MAX_3D_SIZE)?),
                    "LUT_1D_SIZE" => once!(size1, parse_size(line, first, &args, MAX_1D_SIZE)?),
                    "DOMAIN_MIN" => {
                        once!(domain_min, (parse_floats::<3>(line, first, &args)?, line))
                    }
                    "DOMAIN_MAX" => {
                        once!(domain_max, (parse_floats::<3>(line, first, &args)?, line))
                    }
                    "LUT_1D_INPUT_RANGE" => {
                        once!(range1, (parse_floats::<2>(line, first, &args)?, line))
                    }
                    "LUT_3D_INPUT_RANGE" => {
                        once!(range3, (parse_floats::<2>(line, first, &args)?, line))
                    }
                    _ => return Err(err(line, format!("unsupported keyword `{first}`"))),
                }
                continue;
            }
            // A table entry.
            if data.is_empty() {
                if size1.is_none() && size3.is_none() {
                    return Err(err(line, "table data before LUT_3D_SIZE or LUT_1D_SIZE"));
                }
                expected = size1.unwrap_or(0) + size3.map_or(0, |n| n * n * n);
                data.reserve(expected);
            }
            if data.len() == expected {
                return Err(err(line, format!("too many entries: expected {expected}")));
            }
            let body = text.split('#').next().unwrap_or("");
            let args: Vec<&str> = body.split_whitespace().collect();
            let v = parse_floats::<3>(line, "a table entry", &args)?;
            data.push(v);
        }
        if size1.is_none() && size3.is_none() {
            return Err(err(last_line.max(1), "no LUT_3D_SIZE or LUT_1D_SIZE"));
        }
        if data.len() != expected || expected == 0 {
            let expected = size1.unwrap_or(0) + size3.map_or(0, |n| n * n * n);
            return Err(err(
                last_line.max(1),
                format!(
                    "truncated: expected {expected} entries, found {}",
                    data.len()
                ),
            ));
        }
        // Domains. DOMAIN_MIN/MAX apply to the first table; the Resolve ranges to their own.
        let domain = |range: Option<([f32; 2], usize)>,
                      use_domain: bool|
         -> Result<([f32; 3], [f32; 3]), CubeError> {
            let mut lo = [0.0f32; 3];
            let mut hi = [1.0f32; 3];
            let mut at = 1;
            if let Some(([a, b], l)) = range {
                lo = [a; 3];
                hi = [b; 3];
                at = l;
            }
            if use_domain {
                if let (Some((_, l)), Some(_)) = (domain_min.or(domain_max), range) {
                    return Err(err(
                        l,
                        "DOMAIN_MIN/MAX and LUT_xD_INPUT_RANGE both set the same table's domain",
                    ));
                }
                if let Some((v, l)) = domain_min {
                    lo = v;
                    at = l;
                }
                if let Some((v, l)) = domain_max {
                    hi = v;
                    at = at.max(l);
                }
            }
            if (0..3).any(|i| lo[i] >= hi[i]) {
                return Err(err(
                    at,
                    format!("the domain minimum {lo:?} must be below the maximum {hi:?}"),
                ));
            }
            Ok((lo, hi))
        };
        let mut cube = Cube {
            title,
            shaper: None,
            lut3d: None,
        };
        let mut rest = &data[..];
        if let Some(n) = size1 {
            let (lo, hi) = domain(range1, true)?;
            cube.shaper = Some(Lut1d {
                size: n,
                domain_min: lo,
                domain_max: hi,
                table: rest[..n].to_vec(),
            });
            rest = &rest[n..];
        }
        if let Some(n) = size3 {
            let (lo, hi) = domain(range3, size1.is_none())?;
            cube.lut3d = Some(Lut3d {
                size: n,
                domain_min: lo,
                domain_max: hi,
                table: rest.to_vec(),
            });
        }
        Ok(cube)
    }

    /// Read and parse a `.cube` file.
    pub fn load(path: &Path) -> Result<Cube, GradeError> {
        let bytes = crate::limits::read_file(path, crate::limits::FileKind::Cube).map_err(|e| {
            GradeError::Io {
                path: path.to_path_buf(),
                source: e.into(),
            }
        })?;
        let src = String::from_utf8(bytes).map_err(|e| GradeError::Cube {
            file: Some(path.to_path_buf()),
            error: err(
                super::line_at(
                    std::str::from_utf8(&e.as_bytes()[..e.utf8_error().valid_up_to()])
                        .unwrap_or(""),
                    usize::MAX,
                ),
                "not UTF-8 text",
            ),
        })?;
        Cube::parse(&src).map_err(|error| GradeError::Cube {
            file: Some(path.to_path_buf()),
            error,
        })
    }

    /// Apply the shaper (if any), then the 3D table (if any).
    pub fn apply(&self, c: [f32; 3]) -> [f32; 3] {
        let mut c = c;
        if let Some(s) = &self.shaper {
            c = s.apply(c);
        }
        if let Some(l) = &self.lut3d {
            c = l.apply(c);
        }
        c
    }

    /// The file's text. A 3D or 1D table alone uses `DOMAIN_MIN`/`DOMAIN_MAX`; a shaper with a
    /// 3D table is written as Resolve does, and then the 3D domain must be the same on all
    /// three channels (`LUT_3D_INPUT_RANGE`) — otherwise the error says so.
    pub fn to_cube_string(&self) -> Result<String, String> {
        use std::fmt::Write;
        let mut s = String::new();
        let _ = writeln!(s, "# Written by seafrost grade");
        if let Some(t) = &self.title {
            let _ = writeln!(s, "TITLE \"{}\"", t.replace('"', "'"));
        }
        let v3 = |s: &mut String, v: [f32; 3]| {
            let _ = writeln!(s, "{:.6} {:.6} {:.6}", v[0], v[1], v[2]);
        };
        match (&self.shaper, &self.lut3d) {
            (None, None) => return Err("an empty cube".into()),
            (Some(one), None) => {
                let _ = writeln!(s, "LUT_1D_SIZE {}", one.size);
                write_domain(&mut s, one.domain_min, one.domain_max);
            }
            (None, Some(three)) => {
                let _ = writeln!(s, "LUT_3D_SIZE {}", three.size);
                write_domain(&mut s, three.domain_min, three.domain_max);
            }
            (Some(one), Some(three)) => {
                let uniform = |lo: [f32; 3], hi: [f32; 3]| {
                    lo.iter().all(|&v| v == lo[0]) && hi.iter().all(|&v| v == hi[0])
                };
                if !uniform(three.domain_min, three.domain_max) {
                    return Err(
                        "a 3D table after a shaper needs the same domain on all channels".into(),
                    );
                }
                let _ = writeln!(s, "LUT_1D_SIZE {}", one.size);
                if uniform(one.domain_min, one.domain_max) {
                    let _ = writeln!(
                        s,
                        "LUT_1D_INPUT_RANGE {:.6} {:.6}",
                        one.domain_min[0], one.domain_max[0]
                    );
                } else {
                    write_domain(&mut s, one.domain_min, one.domain_max);
                }
                let _ = writeln!(s, "LUT_3D_SIZE {}", three.size);
                let _ = writeln!(
                    s,
                    "LUT_3D_INPUT_RANGE {:.6} {:.6}",
                    three.domain_min[0], three.domain_max[0]
                );
            }
        }
        s.push('\n');
        for t in self
            .shaper
            .iter()
            .map(|l| &l.table)
            .chain(self.lut3d.iter().map(|l| &l.table))
        {
            for &v in t {
                v3(&mut s, v);
            }
        }
        Ok(s)
    }

    /// Write the file (see [`Cube::to_cube_string`]).
    pub fn save(&self, path: &Path) -> Result<(), GradeError> {
        let text = self.to_cube_string().map_err(|message| GradeError::Cube {
            file: Some(path.to_path_buf()),
            error: CubeError { line: 0, message },
        })?;
        std::fs::write(path, text).map_err(|source| GradeError::Io {
            path: path.to_path_buf(),
            source,
        })
    }
}

fn write_domain(s: &mut String, lo: [f32; 3], hi: [f32; 3]) {
    use std::fmt::Write;
    let _ = writeln!(s, "DOMAIN_MIN {:.6} {:.6} {:.6}", lo[0], lo[1], lo[2]);
    let _ = writeln!(s, "DOMAIN_MAX {:.6} {:.6} {:.6}", hi[0], hi[1], hi[2]);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn red_varies_fastest() {
        let src = "LUT_3D_SIZE 2\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n";
        let c = Cube::parse(src).unwrap();
        assert_eq!(c.apply([0.25, 0.5, 0.75]), [0.25, 0.5, 0.75]);
        assert_eq!(c.lut3d.unwrap().at(1, 0, 0), [1.0, 0.0, 0.0]);
    }

    #[test]
    fn round_trip_text() {
        let lut = Lut3d::bake(5, |c| [c[0] * c[0], c[1], 1.0 - c[2]]);
        let cube = Cube::from_3d(Some("t".into()), lut);
        let back = Cube::parse(&cube.to_cube_string().unwrap()).unwrap();
        assert_eq!(back.title.as_deref(), Some("t"));
        for (a, b) in back
            .lut3d
            .unwrap()
            .table
            .iter()
            .zip(&cube.lut3d.unwrap().table)
        {
            for i in 0..3 {
                assert!((a[i] - b[i]).abs() < 1e-6);
            }
        }
    }
}
