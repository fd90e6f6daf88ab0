//! `.cube` LUTs: what the parser accepts (as Adobe and Resolve write them), what it rejects
//! with the line number, and the export-then-apply round trip against the direct grade.

use glam::Vec3;
use seafrost::post::grade::{Cube, Look, Lut3d, cpu};
use std::fmt::Write;
use std::path::Path;

fn identity_entries(n: usize) -> String {
    let mut s = String::new();
    let d = (n - 1) as f32;
    for b in 0..n {
        for g in 0..n {
            for r in 0..n {
                let _ = writeln!(s, "{} {} {}", r as f32 / d, g as f32 / d, b as f32 / d);
            }
        }
    }
    s
}

fn bad(src: &str) -> (usize, String) {
    match Cube::parse(src) {
        Ok(c) => panic!("accepted a bad cube:\n{src}\n=> {c:?}"),
        Err(e) => (e.line, e.message),
    }
}

#[test]
fn accepts_adobe_style() {
    let src = format!(
        "# Created by hand\r\nTITLE \"Identity 3\"\r\n\r\nLUT_3D_SIZE 3\r\nDOMAIN_MIN 0.0 0.0 0.0\r\nDOMAIN_MAX 1.0 1.0 1.0\r\n{}",
        identity_entries(3).replace('\n', "\r\n")
    );
    let c = Cube::parse(&src).unwrap();
    assert_eq!(c.title.as_deref(), Some("Identity 3"));
    let t = c.lut3d.as_ref().unwrap();
    assert_eq!(t.size, 3);
    for v in [[0.1, 0.5, 0.9], [0.0, 1.0, 0.33]] {
        let o = c.apply(v);
        assert!((0..3).all(|i| (o[i] - v[i]).abs() < 1e-6), "{v:?} -> {o:?}");
    }
    // A byte-order mark, comments between entries and after numbers, no trailing newline.
    let src = format!(
        "\u{feff}LUT_3D_SIZE 2\n# data\n{}",
        identity_entries(2).replace("1 1 1\n", "1 1 1 # white")
    );
    Cube::parse(&src).unwrap();
}

#[test]
fn domain_maps_the_input() {
    // Domain [0, 2]: an input of 1 lands in the middle of a 2-entry table.
    let src = format!(
        "LUT_3D_SIZE 2\nDOMAIN_MIN 0 0 0\nDOMAIN_MAX 2 2 2\n{}",
        identity_entries(2)
    );
    let c = Cube::parse(&src).unwrap();
    let o = c.apply([1.0, 2.0, 4.0]);
    assert_eq!(o, [0.5, 1.0, 1.0], "inputs outside the domain clamp");
}

#[test]
fn accepts_1d_luts_and_resolve_shapers() {
    // A 1D LUT alone: per-channel curves.
    let src = "TITLE \"gamma\"\nLUT_1D_SIZE 3\nDOMAIN_MIN 0 0 0\nDOMAIN_MAX 1 1 1\n0 0 0\n0.25 0.5 0.75\n1 1 1\n";
    let c = Cube::parse(src).unwrap();
    assert!(c.lut3d.is_none());
    let o = c.apply([0.5, 0.5, 0.25]);
    assert_eq!(o, [0.25, 0.5, 0.375]);
    // Resolve: a 1D shaper and a 3D table in one file, the 1D entries first.
    let src = format!(
        "# Resolve-style\nTITLE \"shaped\"\nLUT_1D_SIZE 2\nLUT_1D_INPUT_RANGE 0.0 4.0\nLUT_3D_SIZE 2\nLUT_3D_INPUT_RANGE 0.0 1.0\n\
         0 0 0\n1 1 1\n{}",
        identity_entries(2)
    );
    let c = Cube::parse(&src).unwrap();
    let s = c.shaper.as_ref().unwrap();
    assert_eq!((s.size, s.domain_max), (2, [4.0; 3]));
    assert_eq!(c.lut3d.as_ref().unwrap().size, 2);
    assert_eq!(c.apply([2.0, 4.0, 1.0]), [0.5, 1.0, 0.25]);
    // And it writes back the same way.
    let back = Cube::parse(&c.to_cube_string().unwrap()).unwrap();
    assert_eq!(back, c);
}

#[test]
fn rejects_bad_sizes() {
    for (src, line) in [
        ("LUT_3D_SIZE 0\n", 1),
        ("TITLE \"x\"\nLUT_3D_SIZE 257\n", 2),
        ("LUT_3D_SIZE 1\n0 0 0\n", 1),
        ("LUT_3D_SIZE -3\n", 1),
        ("LUT_3D_SIZE 2.5\n", 1),
        ("LUT_3D_SIZE thirty\n", 1),
        ("LUT_3D_SIZE\n", 1),
        ("LUT_3D_SIZE 2 2\n", 1),
        ("LUT_1D_SIZE 70000\n", 1),
        ("LUT_3D_SIZE 2\nLUT_3D_SIZE 2\n", 2),
    ] {
        let (got, msg) = bad(src);
        assert_eq!(got, line, "{src:?}: {msg}");
    }
}

#[test]
fn rejects_wrong_entry_counts() {
    // Truncated: 7 of 8 entries.
    let mut src = format!("LUT_3D_SIZE 2\n{}", identity_entries(2));
    src.truncate(src.trim_end().rfind('\n').unwrap() + 1);
    let (line, msg) = bad(&src);
    assert!(
        msg.contains("truncated") && msg.contains("expected 8") && msg.contains("found 7"),
        "{msg}"
    );
    assert_eq!(line, 8, "{msg}");
    // Too many: a ninth entry.
    let src = format!("LUT_3D_SIZE 2\n{}0.5 0.5 0.5\n", identity_entries(2));
    let (line, msg) = bad(&src);
    assert_eq!(line, 10, "{msg}");
    assert!(msg.contains("too many"), "{msg}");
    // A header and no data at all.
    let (_, msg) = bad("TITLE \"empty\"\nLUT_3D_SIZE 33\n");
    assert!(msg.contains("found 0"), "{msg}");
    // Nothing at all.
    let (line, msg) = bad("");
    assert_eq!(line, 1, "{msg}");
    let (_, msg) = bad("# only a comment\n");
    assert!(msg.contains("LUT_3D_SIZE"), "{msg}");
    // Shaper + 3D with the 3D part short by one.
    let src = format!(
        "LUT_1D_SIZE 2\nLUT_3D_SIZE 2\n0 0 0\n1 1 1\n{}",
        identity_entries(2).replacen("0 0 0\n", "", 1)
    );
    let (_, msg) = bad(&src);
    assert!(msg.contains("expected 10"), "{msg}");
}

#[test]
fn rejects_non_numbers_with_the_line() {
    let base = identity_entries(2);
    for (replace, with, line) in [
        ("1 0 0\n", "1 0 red\n", 3),
        ("0 1 0\n", "0 1\n", 4),
        ("1 1 0\n", "1 1 0 1\n", 5),
        ("0 0 1\n", "0,0,1\n", 6),
        ("1 0 1\n", "nan 0 1\n", 7),
        ("0 1 1\n", "0 inf 1\n", 8),
        ("0 1 1\n", "0 1e999 1\n", 8),
    ] {
        let src = format!("LUT_3D_SIZE 2\n{}", base.replacen(replace, with, 1));
        let (got, msg) = bad(&src);
        assert_eq!(got, line, "{with:?}: {msg}");
    }
}

#[test]
fn rejects_unsupported_keywords_and_order() {
    for (src, line) in [
        ("LUT_3D_SIZE 2\nLUT_IN_VIDEO_RANGE\n", 2),
        ("LUT_3D_SIZE 2\n0 0 0\nDOMAIN_MIN 0 0 0\n", 3),
        ("0 0 0\nLUT_3D_SIZE 2\n", 1),
        ("LUT_3D_SIZE 2\nDOMAIN_MIN 0 0\n", 2),
        ("LUT_3D_SIZE 2\nDOMAIN_MAX 1 1 one\n", 2),
        ("TITLE \"a\"\nTITLE \"b\"\n", 2),
        ("LUT_3D_SIZE 2\nLUT_3D_INPUT_RANGE 0 1 2\n", 2),
    ] {
        let (got, msg) = bad(src);
        assert_eq!(got, line, "{src:?}: {msg}");
    }
    // An empty domain names the keyword's line.
    let src = format!(
        "LUT_3D_SIZE 2\nDOMAIN_MIN 0 0.5 0\nDOMAIN_MAX 1 0.5 1\n{}",
        identity_entries(2)
    );
    let (line, msg) = bad(&src);
    assert_eq!(line, 3, "{msg}");
}

#[test]
fn load_reports_file_and_non_utf8() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("grade_cube");
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("binary.cube");
    std::fs::write(&p, b"LUT_3D_SIZE 2\n\xff\xfe\x00\n").unwrap();
    let e = Cube::load(&p).unwrap_err();
    assert_eq!(e.line(), Some(2), "{e}");
    assert!(e.to_string().contains("binary.cube"), "{e}");
    assert!(Cube::load(&dir.join("missing.cube")).is_err());
}

/// The grade's interpolation error at a LUT size: max and mean over a dense sample of the
/// cube, exported to text, parsed back and applied, against the direct CPU grade.
fn round_trip_error(look: &Look, size: usize) -> (f32, f32) {
    let cube = cpu::bake_cube(look, size, Some("test".into()));
    let text = cube.to_cube_string().unwrap();
    let back = Cube::parse(&text).unwrap();
    // Text keeps 6 decimals: entries agree to 5e-7.
    for (a, b) in back
        .lut3d
        .as_ref()
        .unwrap()
        .table
        .iter()
        .zip(&cube.lut3d.as_ref().unwrap().table)
    {
        assert!((0..3).all(|i| (a[i] - b[i]).abs() <= 6e-7));
    }
    let n = 23; // off-lattice samples
    let (mut max, mut sum, mut count) = (0.0f32, 0.0f32, 0);
    for b in 0..n {
        for g in 0..n {
            for r in 0..n {
                let c = Vec3::new(r as f32, g as f32, b as f32) / (n - 1) as f32 * 0.999
                    + Vec3::splat(0.0003);
                let direct = cpu::grade_point(c, look);
                let via = Vec3::from_array(back.apply(c.to_array()));
                let e = (direct - via).abs().max_element();
                max = max.max(e);
                sum += e;
                count += 1;
            }
        }
    }
    (max, sum / count as f32)
}

#[test]
fn export_then_apply_matches_the_direct_grade() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../looks");
    for name in ["day", "night", "sunset", "crysis"] {
        let look = Look::load(&root.join(format!("{name}.toml"))).unwrap();
        let (max33, mean33) = round_trip_error(&look, 33);
        let (max65, mean65) = round_trip_error(&look, 65);
        eprintln!(
            "{name}: 33³ max {:.3}/255 mean {:.4}/255; 65³ max {:.3}/255 mean {:.4}/255",
            max33 * 255.0,
            mean33 * 255.0,
            max65 * 255.0,
            mean65 * 255.0
        );
        // Trilinear interpolation error: under an 8-bit step on average, and it shrinks
        // with the lattice spacing h (as h² where the grade is smooth, as h at its kinks).
        assert!(
            mean33 < 0.5 / 255.0,
            "{name}: mean error {}/255 at 33",
            mean33 * 255.0
        );
        assert!(
            max33 < 3.0 / 255.0,
            "{name}: max error {}/255 at 33",
            max33 * 255.0
        );
        assert!(
            mean65 < mean33 * 0.6,
            "{name}: the error does not shrink with size"
        );
    }
    // A smooth look (x² per channel, then a desaturation that never clips) converges as h²:
    // a quarter of the error at twice the lattice density.
    let mut smooth = Look::default();
    smooth.levels.gamma = 0.5;
    smooth.levels.out_black = 0.1;
    smooth.levels.out_white = 0.9;
    smooth.adjust.saturation = 0.9;
    let (m17, _) = round_trip_error(&smooth, 17);
    let (m33, _) = round_trip_error(&smooth, 33);
    eprintln!(
        "smooth: 17³ max {:.4}/255, 33³ max {:.4}/255",
        m17 * 255.0,
        m33 * 255.0
    );
    assert!(m33 < m17 * 0.3, "{m33} vs {m17}: not second order");
}

#[test]
fn lattice_points_are_exact() {
    // At the lattice points a baked cube returns the grade itself.
    let look =
        Look::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../looks/sunset.toml")).unwrap();
    let cube = cpu::bake_cube(&look, 9, None);
    for (r, g, b) in [(0, 0, 0), (8, 8, 8), (3, 5, 7), (8, 0, 4)] {
        let c = Vec3::new(r as f32, g as f32, b as f32) / 8.0;
        let via = Vec3::from_array(cube.apply(c.to_array()));
        assert!((via - cpu::grade_point(c, &look)).abs().max_element() < 1e-6);
    }
    // The identity cube is the identity everywhere.
    let id = Cube::from_3d(None, Lut3d::identity(5));
    let v = [0.123, 0.456, 0.789];
    let o = id.apply(v);
    assert!((0..3).all(|i| (o[i] - v[i]).abs() < 1e-6));
}
