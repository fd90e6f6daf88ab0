//! Look and schedule files: the example looks parse, defaults are the identity, and every bad
//! key or value is an error that names its line (never a silent default, never a panic).

use seafrost::post::grade::{GradeError, Look, LookSchedule};
use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn tmp(name: &str, text: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("grade_look");
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn parse(src: &str) -> Result<Look, GradeError> {
    Look::from_toml_str(src, Path::new("."))
}

/// The error's line and message, for a source that must fail.
fn bad(src: &str) -> (Option<usize>, String) {
    match parse(src) {
        Ok(l) => panic!("accepted a bad look:\n{src}\n=> {l:?}"),
        Err(e) => (e.line(), e.to_string()),
    }
}

#[test]
fn example_looks_parse_and_validate() {
    let dir = repo().join("looks");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).expect("looks/ exists") {
        let p = entry.unwrap().path();
        if p.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        if p.file_stem().and_then(|s| s.to_str()) == Some("day-cycle") {
            let s = LookSchedule::load(&p).unwrap_or_else(|e| panic!("{e}"));
            assert!(s.keys().len() >= 4);
        } else {
            let look = Look::load(&p).unwrap_or_else(|e| panic!("{e}"));
            assert!(!look.is_identity(), "{} is the identity", p.display());
            n += 1;
        }
    }
    assert!(n >= 4, "expected at least 4 example looks, found {n}");
}

#[test]
fn empty_look_is_identity_and_round_trips() {
    let l = parse("").unwrap();
    assert!(l.is_identity());
    assert_eq!(l, Look::default());
    let full = Look::load(&repo().join("looks/crysis.toml")).unwrap();
    let back = parse(&full.to_toml()).unwrap();
    assert_eq!(back, full);
}

#[test]
fn unknown_keys_name_the_line() {
    let (line, msg) = bad("[adjust]\ncontrast = 1.1\nbrighness = 1.2\n");
    assert_eq!(line, Some(3), "{msg}");
    assert!(msg.contains("brighness"), "{msg}");
    let (line, msg) = bad("[sharpen]\namount = 0.5\n\n[vignette]\namount = 1\n");
    assert_eq!(line, Some(4), "{msg}");
    assert!(msg.contains("vignette"), "{msg}");
    let (line, msg) = bad("gamma = 2.0\n");
    assert_eq!(line, Some(1), "{msg}");
    let (line, msg) = bad("[lut]\nfile = \"x.cube\"\nstrength = 1\n");
    assert_eq!(line, Some(3), "{msg}");
}

#[test]
fn wrong_types_name_the_line() {
    for (src, line) in [
        ("[levels]\ngamma = \"high\"\n", 2),
        ("[selective]\ncolor = [1.0, 0.0]\n", 2),
        ("[selective]\ncmyk = [0.1, 0.2, 0.3]\n", 2),
        ("[grain]\nseed = -1\n", 2),
        ("[grain]\nseed = 1.5\n", 2),
        ("[adjust]\n\nsaturation = true\n", 3),
        ("adjust = 3\n", 1),
        ("[lut]\nmix = 0.5\n", 1),
    ] {
        let (got, msg) = bad(src);
        assert_eq!(got, Some(line), "{src:?}: {msg}");
    }
}

#[test]
fn toml_syntax_errors_name_the_line() {
    let (line, msg) = bad("[adjust]\ncontrast = 1.1\nsaturation = = 2\n");
    assert_eq!(line, Some(3), "{msg}");
    let (line, msg) = bad("[adjust\ncontrast = 1.1\n");
    assert_eq!(line, Some(1), "{msg}");
}

#[test]
fn values_out_of_range_name_the_line() {
    for (src, line, key) in [
        ("[sharpen]\namount = 5.0\n", 2, "sharpen.amount"),
        ("[sharpen]\namount = -2\n", 2, "sharpen.amount"),
        ("[levels]\nin_black = -0.1\n", 2, "levels.in_black"),
        ("[levels]\nin_white = 1.5\n", 2, "levels.in_white"),
        (
            "[levels]\nin_black = 0.6\nin_white = 0.4\n",
            3,
            "levels.in_white",
        ),
        ("[levels]\ngamma = 0.0\n", 2, "levels.gamma"),
        ("[levels]\ngamma = nan\n", 2, "levels.gamma"),
        ("[levels]\nout_white = inf\n", 2, "levels.out_white"),
        ("[adjust]\nbrightness = -1\n", 2, "adjust.brightness"),
        ("[adjust]\ncontrast = 10\n", 2, "adjust.contrast"),
        ("[adjust]\nsaturation = 4.5\n", 2, "adjust.saturation"),
        (
            "[selective]\ncolor = [1.0, 2.0, 0.0]\n",
            2,
            "selective.color",
        ),
        (
            "[selective]\ncmyk = [0.0, 0.0, 1.5, 0.0]\n",
            2,
            "selective.cmyk",
        ),
        (
            "[photo_filter]\ncolor = [1.0, 0.5, -0.2]\n",
            2,
            "photo_filter.color",
        ),
        ("[photo_filter]\ndensity = 11\n", 2, "photo_filter.density"),
        ("[grain]\namount = 2\n", 2, "grain.amount"),
        ("[grain]\nluma_weight = 1.5\n", 2, "grain.luma_weight"),
    ] {
        let (got, msg) = bad(src);
        assert_eq!(got, Some(line), "{src:?}: {msg}");
        assert!(msg.contains(key), "{src:?}: {msg} should name {key}");
    }
    // in_black = 0.5 with the default in_white = 1.0 is valid.
    parse("[levels]\nin_black = 0.5\n").unwrap();
    // The in_white check falls back to the section's line when in_white is not written.
    let (got, msg) = bad("\n[levels]\nin_black = 1.0\n");
    assert!(got == Some(2) || got == Some(3), "{msg}");
}

#[test]
fn lut_files_are_loaded_relative_to_the_look() {
    let cube = tmp(
        "warm.cube",
        "TITLE \"warm\"\nLUT_3D_SIZE 2\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n",
    );
    let look = tmp(
        "with_lut.toml",
        "[adjust]\ncontrast = 1.1\n\n[lut]\nfile = \"warm.cube\"\nmix = 0.5\n",
    );
    let l = Look::load(&look).unwrap_or_else(|e| panic!("{e}"));
    let (c, mix) = l.lut_cube().expect("the LUT is loaded");
    assert_eq!(mix, 0.5);
    assert_eq!(c.title.as_deref(), Some("warm"));
    let _ = cube;
    // A missing file names the look's line of `file`.
    let look = tmp("missing_lut.toml", "[lut]\n\nfile = \"nope.cube\"\n");
    let e = Look::load(&look).unwrap_err();
    assert_eq!(e.line(), Some(3), "{e}");
    assert!(e.to_string().contains("missing_lut.toml"), "{e}");
    // A broken cube names the cube's file and line.
    tmp("broken.cube", "LUT_3D_SIZE 2\n0 0 0\n1 0 zero\n");
    let look = tmp("broken_lut.toml", "[lut]\nfile = \"broken.cube\"\n");
    let e = Look::load(&look).unwrap_err();
    let s = e.to_string();
    assert!(s.contains("broken.cube") && s.contains("line 3"), "{s}");
    // mix out of range.
    let look = tmp("mix.toml", "[lut]\nfile = \"warm.cube\"\nmix = 2\n");
    let e = Look::load(&look).unwrap_err();
    assert_eq!(e.line(), Some(3), "{e}");
}

#[test]
fn a_missing_look_file_is_an_io_error() {
    let e = Look::load(Path::new("/nonexistent/look.toml")).unwrap_err();
    assert!(matches!(e, GradeError::Io { .. }), "{e}");
}

#[test]
fn schedules_interpolate_and_wrap() {
    let src = "[[keyframe]]\nhour = 20\n[keyframe.look.adjust]\nsaturation = 0.5\n\n\
               [[keyframe]]\nhour = 8\n[keyframe.look.adjust]\nsaturation = 1.5\n";
    let s = LookSchedule::from_toml_str(src, Path::new(".")).unwrap();
    assert_eq!(s.keys()[0].0, 8.0, "sorted by hour");
    let sat = |h: f32| s.sample(h).adjust.saturation;
    assert_eq!(sat(8.0), 1.5);
    assert_eq!(sat(20.0), 0.5);
    assert!((sat(14.0) - 1.0).abs() < 1e-6);
    assert!(
        (sat(2.0) - 1.0).abs() < 1e-6,
        "20:00 → 08:00 passes midnight; 02:00 is half way"
    );
    assert!((sat(23.0) - (0.5 + 3.0 / 12.0)).abs() < 1e-6);
    assert!((sat(-1.0) - sat(23.0)).abs() < 1e-6);
    // The example day cycle: night at midnight, day at noon.
    let cycle = LookSchedule::load(&repo().join("looks/day-cycle.toml")).unwrap();
    let night = Look::load(&repo().join("looks/night.toml")).unwrap();
    let day = Look::load(&repo().join("looks/day.toml")).unwrap();
    assert_eq!(cycle.sample(0.0), night);
    assert_eq!(cycle.sample(12.0), day);
    let mid = cycle.sample(9.25);
    assert!(mid.validate().is_ok());
}

#[test]
fn bad_schedules_name_the_line() {
    let cases = [
        ("[[keyframe]]\nhour = 25\n[keyframe.look]\n", Some(2)),
        (
            "[[keyframe]]\nhour = 3\nfile = \"a.toml\"\n[keyframe.look]\n",
            Some(2),
        ),
        ("[[keyframe]]\nhour = 3\n", Some(2)),
        ("[[keyframe]]\nhour = 3\ncolour = 1\n", Some(3)),
        (
            "[[keyframe]]\nhour = 1\n[keyframe.look.adjust]\ncontrast = 1.1\n[[keyframe]]\nhour = 2\n[keyframe.look.levels]\ngamma = 99\n",
            Some(8),
        ),
        (
            "[[keyframe]]\nhour = 3\nfile = \"does-not-exist.toml\"\n",
            Some(3),
        ),
    ];
    for (src, line) in cases {
        match LookSchedule::from_toml_str(src, Path::new("/nonexistent")) {
            Ok(_) => panic!("accepted {src:?}"),
            Err(e) => assert_eq!(e.line(), line, "{src:?}: {e}"),
        }
    }
    for src in [
        "",
        "[[keyframe]]\nhour = 3\n[keyframe.look]\n[[keyframe]]\nhour = 3\n[keyframe.look]\n",
    ] {
        assert!(
            LookSchedule::from_toml_str(src, Path::new(".")).is_err(),
            "{src:?}"
        );
    }
}

#[test]
fn lerp_of_looks() {
    let a = Look::load(&repo().join("looks/night.toml")).unwrap();
    let b = Look::load(&repo().join("looks/day.toml")).unwrap();
    assert_eq!(Look::lerp(&a, &b, 0.0), a);
    assert_eq!(Look::lerp(&a, &b, 1.0), b);
    let m = Look::lerp(&a, &b, 0.5);
    assert!((m.adjust.saturation - (a.adjust.saturation + b.adjust.saturation) / 2.0).abs() < 1e-6);
    assert!(m.validate().is_ok());
}

/// Every declared range of every part of the look (its `settings_struct!`), tried from a file:
/// a value past either end is an error at the value's line and column that names the key; the
/// ends themselves load.
#[test]
fn schema_ranges_are_errors_at_their_place_in_the_file() {
    use seafrost::post::grade::{Adjust, Grain, Levels, LookLut, PhotoFilter, Selective, Sharpen};
    use seafrost::schema::{Kind, Settings};

    fn each_field<S: Settings>(tried: &mut usize) {
        for f in S::FIELDS {
            let n = match f.kind {
                Kind::Float => 1,
                Kind::Floats(n) => n,
                _ => continue,
            };
            let lut = if S::PATH == "lut" {
                "file = \"x.cube\"\n"
            } else {
                ""
            };
            let src = |v: f32| {
                let value = if n == 1 {
                    format!("{v:?}")
                } else {
                    let mut e = vec![format!("{:?}", f.min.max(0.0).min(f.max)); n];
                    e[n - 1] = format!("{v:?}");
                    format!("[{}]", e.join(", "))
                };
                format!("# a look\n[{}]\n{lut}\n  {} = {value}\n", S::PATH, f.key)
            };
            for bad in [f.min - 0.5, f.max + 0.5] {
                if !bad.is_finite() {
                    continue;
                }
                let text = src(bad);
                let e = Look::from_toml_str(&text, Path::new("/nonexistent")).unwrap_err();
                let key = format!("{}.{}", S::PATH, f.key);
                let line = 4 + lut.lines().count();
                let column = 3 + f.key.chars().count() + 3;
                assert_eq!(
                    (e.line(), e.column()),
                    (Some(line), Some(column)),
                    "{text}{e}"
                );
                let msg = e.to_string();
                assert!(msg.contains(&key) && msg.contains("out of range"), "{msg}");
                *tried += 1;
            }
            // The ends load, but for `in_black`'s top and `in_white`'s bottom, which the rule
            // in_white − in_black ≥ 1/255 keeps out of reach, and the LUT (no such file).
            for good in [f.min, f.max] {
                let held_back = matches!(
                    (S::PATH, f.key, good == f.max),
                    ("levels", "in_black", true) | ("levels", "in_white", false) | ("lut", _, _)
                );
                if !held_back {
                    let text = src(good);
                    Look::from_toml_str(&text, Path::new("."))
                        .unwrap_or_else(|e| panic!("{text}{e}"));
                }
            }
        }
    }

    let mut tried = 0;
    each_field::<Sharpen>(&mut tried);
    each_field::<Levels>(&mut tried);
    each_field::<Adjust>(&mut tried);
    each_field::<Selective>(&mut tried);
    each_field::<PhotoFilter>(&mut tried);
    each_field::<Grain>(&mut tried);
    each_field::<LookLut>(&mut tried);
    // 16 ranged values, two ends each.
    assert_eq!(tried, 32);

    // Inline in a schedule, the key carries the keyframe's path.
    let src = "[[keyframe]]\nhour = 3\n[keyframe.look.photo_filter]\ndensity = 10.5\n";
    let e = LookSchedule::from_toml_str(src, Path::new(".")).unwrap_err();
    assert_eq!((e.line(), e.column()), (Some(4), Some(11)), "{e}");
    assert!(
        e.to_string()
            .contains("keyframe[0].look.photo_filter.density = 10.5 is out of range [0, 10]"),
        "{e}"
    );
}

/// The look made of every part's declared defaults is `Look::default()`, the identity; every
/// default lies in its declared range; a file that writes every declared key at its default
/// loads as that look; and moving any key that acts on the image (all but the target and
/// filter colours, the grain's seed and luma weight, which only matter once their step is on)
/// away from its default leaves the identity.
#[test]
fn schema_defaults_are_the_identity_look() {
    use seafrost::post::grade::{Adjust, Grain, Levels, LookLut, PhotoFilter, Selective, Sharpen};
    use seafrost::schema::{self, Mut, Settings};

    let look = Look {
        sharpen: Sharpen::default(),
        levels: Levels::default(),
        adjust: Adjust::default(),
        selective: Selective::default(),
        photo_filter: PhotoFilter::default(),
        grain: Grain::default(),
        lut: None,
    };
    assert_eq!(look, Look::default());
    assert!(look.is_identity());
    look.validate().unwrap();
    schema::check(&LookLut::default()).unwrap();

    fn table<S: Settings>(out: &mut String) {
        schema::check(&S::default()).unwrap();
        let o = schema::Overrides::from_settings(&S::default());
        assert!(S::FIELDS.iter().all(|f| o.get(f.key).is_some()));
        out.push_str(&format!(
            "[{}]\n{}\n",
            S::PATH,
            toml::to_string(&o).unwrap()
        ));
    }
    let mut text = String::new();
    table::<Sharpen>(&mut text);
    table::<Levels>(&mut text);
    table::<Adjust>(&mut text);
    table::<Selective>(&mut text);
    table::<PhotoFilter>(&mut text);
    table::<Grain>(&mut text);
    assert!(text.contains("gamma = 1.0") && text.contains("cmyk = [0.0, 0.0, 0.0, 0.0]"));
    assert_eq!(parse(&text).unwrap_or_else(|e| panic!("{text}{e}")), look);

    let inert = [
        "selective.color",
        "photo_filter.color",
        "grain.seed",
        "grain.luma_weight",
    ];
    fn moved<S: Settings + Clone>(
        inert: &[&str],
        part: impl Fn(&mut Look) -> &mut S,
    ) -> Vec<String> {
        let mut acting = Vec::new();
        for f in S::FIELDS {
            let key = format!("{}.{}", S::PATH, f.key);
            let mut l = Look::default();
            // Another value in range: halfway to the nearer end that differs.
            let step = |v: f32| {
                if v < f.max {
                    (v + f.max.min(v + 1.0)) / 2.0
                } else {
                    (v + f.min) / 2.0
                }
            };
            match (f.get_mut)(part(&mut l)) {
                Mut::Float(v) => *v = step(*v),
                Mut::Floats(v) => v.iter_mut().for_each(|x| *x = step(*x)),
                Mut::Int(v) => *v += 1,
                _ => continue,
            }
            l.validate().unwrap_or_else(|e| panic!("{key}: {e}"));
            assert_eq!(
                l.is_identity(),
                inert.contains(&key.as_str()),
                "{key} moved from its default: {l:?}"
            );
            acting.push(key);
        }
        acting
    }
    let mut keys = Vec::new();
    keys.extend(moved(&inert, |l| &mut l.sharpen));
    keys.extend(moved(&inert, |l| &mut l.levels));
    keys.extend(moved(&inert, |l| &mut l.adjust));
    keys.extend(moved(&inert, |l| &mut l.selective));
    keys.extend(moved(&inert, |l| &mut l.photo_filter));
    keys.extend(moved(&inert, |l| &mut l.grain));
    assert_eq!(keys.len(), 16, "{keys:?}");
}

/// The example looks load exactly the values they write: every key of the file has that value
/// in the loaded look (written back by `to_toml`), and every other key its declared default.
#[test]
fn example_looks_load_the_values_they_write() {
    let default = toml::from_str::<toml::Table>(&Look::default().to_toml()).unwrap();
    for name in ["crysis", "day", "night", "sunset"] {
        let path = repo().join(format!("looks/{name}.toml"));
        let written: toml::Table =
            toml::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let loaded: toml::Table = toml::from_str(&Look::load(&path).unwrap().to_toml()).unwrap();
        let as_f32 = |v: &toml::Value| -> Vec<f32> {
            match v {
                toml::Value::Float(x) => vec![*x as f32],
                toml::Value::Integer(i) => vec![*i as f32],
                toml::Value::Array(a) => a
                    .iter()
                    .map(|x| x.as_float().or(x.as_integer().map(|i| i as f64)).unwrap() as f32)
                    .collect(),
                _ => panic!("{v:?}"),
            }
        };
        for (part, keys) in &default {
            for (key, d) in keys.as_table().unwrap() {
                let w = written.get(part).and_then(|t| t.get(key)).unwrap_or(d);
                let l = &loaded[part][key];
                assert_eq!(as_f32(l), as_f32(w), "{name}: {part}.{key}");
            }
        }
        assert!(written.keys().all(|k| default.contains_key(k)), "{name}");
    }
}

/// `docs/GRADING.md`'s table of look keys agrees with the declarations: each declared key has a
/// row with its default and its range's ends.
#[test]
fn the_documented_table_is_the_schema() {
    use seafrost::post::grade::{Adjust, Grain, Levels, LookLut, PhotoFilter, Selective, Sharpen};
    use seafrost::schema::{Settings, Value};

    let doc = std::fs::read_to_string(repo().join("docs/GRADING.md")).unwrap();
    // (part, keys, defaults, range) of each row `| `[part] a`, `b` | d, e | range |`.
    let rows: Vec<(String, Vec<String>, String, String)> = doc
        .lines()
        .filter_map(|l| {
            let cells: Vec<&str> = l.split('|').map(str::trim).collect();
            let head = cells.get(1)?.strip_prefix("`[")?;
            let (part, keys) = head.split_once("] ")?;
            let keys = keys
                .split(", ")
                .map(|k| k.trim_matches('`').to_string())
                .collect();
            Some((
                part.to_string(),
                keys,
                cells[2].to_string(),
                cells[3].to_string(),
            ))
        })
        .collect();
    let numbers = |s: &str| -> Vec<f32> {
        s.replace('−', "-")
            .split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-'))
            .filter_map(|t| t.trim_end_matches('.').parse().ok())
            .collect()
    };

    fn each<S: Settings>(
        rows: &[(String, Vec<String>, String, String)],
        numbers: &dyn Fn(&str) -> Vec<f32>,
    ) {
        let d = S::default();
        for f in S::FIELDS {
            let (_, keys, defaults, range) = rows
                .iter()
                .find(|r| r.0 == S::PATH && r.1.iter().any(|k| k == f.key))
                .unwrap_or_else(|| panic!("docs/GRADING.md has no row for {}.{}", S::PATH, f.key));
            let i = keys.iter().position(|k| k == f.key).unwrap();
            let want: Vec<f32> = match Value::of(f, &d) {
                Value::Float(v) => vec![v],
                Value::Int(v) => vec![v as f32],
                Value::Floats(v) => v,
                _ => continue,
            };
            let given = numbers(defaults);
            let given = if given.len() == keys.len() * want.len() {
                given[i * want.len()..(i + 1) * want.len()].to_vec()
            } else {
                given
            };
            assert_eq!(given, want, "{}.{}: default {defaults:?}", S::PATH, f.key);
            let ends = numbers(range);
            if f.min.is_finite() {
                assert_eq!(
                    &ends[..2],
                    &[f.min, f.max],
                    "{}.{}: {range:?}",
                    S::PATH,
                    f.key
                );
            } else {
                assert!(
                    ends.is_empty() || range.contains("u32"),
                    "{}.{}: {range:?}",
                    S::PATH,
                    f.key
                );
            }
        }
    }
    each::<Sharpen>(&rows, &numbers);
    each::<Levels>(&rows, &numbers);
    each::<Adjust>(&rows, &numbers);
    each::<Selective>(&rows, &numbers);
    each::<PhotoFilter>(&rows, &numbers);
    each::<Grain>(&rows, &numbers);
    each::<LookLut>(&rows, &numbers);
}

/// A look's `[lut]` file and a schedule's keyframe `file`s stay inside the folder of the file
/// that names them (or the root a scene gives), like every path inside a scene: absolute paths
/// and `..` out are refused at their line, and `PathPolicy::Anywhere` (`--allow-any-path`)
/// lifts that.
#[test]
fn look_and_schedule_paths_stay_in_their_folder() {
    use seafrost::limits::{AssetDir, PathPolicy};
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("grade_look_paths");
    let inner = dir.join("looks");
    std::fs::create_dir_all(&inner).unwrap();
    let cube = "LUT_3D_SIZE 2\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n";
    std::fs::write(dir.join("outside.cube"), cube).unwrap();
    std::fs::write(dir.join("outside.toml"), "[adjust]\ncontrast = 1.2\n").unwrap();
    let write = |name: &str, text: &str| {
        let p = inner.join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let abs = write("abs.toml", "\n[lut]\nfile = \"/etc/passwd\"\n");
    let e = Look::load(&abs).unwrap_err();
    assert_eq!(e.line(), Some(3), "{e}");
    assert!(e.to_string().contains("is an absolute path"), "{e}");
    let up = write("up.toml", "[lut]\nfile = \"../outside.cube\"\n");
    let e = Look::load(&up).unwrap_err();
    assert_eq!(e.line(), Some(2), "{e}");
    assert!(e.to_string().contains("climbs out"), "{e}");
    // Allowed anywhere, the file is read.
    let any = AssetDir::new(&inner, PathPolicy::Anywhere);
    let l = Look::load_in(&up, &any).unwrap_or_else(|e| panic!("{e}"));
    assert!(l.lut_cube().is_some());
    // A root above (a scene's folder that holds looks/) lets the look reach into it.
    let scene_root = AssetDir::new(&dir, PathPolicy::Confined);
    Look::load_in(&up, &scene_root).unwrap_or_else(|e| panic!("{e}"));
    // Schedules: keyframe files and inline looks' LUTs.
    let sched = write(
        "sched.toml",
        "[[keyframe]]\nhour = 1\nfile = \"../outside.toml\"\n",
    );
    let e = LookSchedule::load(&sched).unwrap_err();
    assert_eq!(e.line(), Some(3), "{e}");
    assert!(e.to_string().contains("keyframe[0].file"), "{e}");
    LookSchedule::load_in(&sched, &scene_root).unwrap_or_else(|e| panic!("{e}"));
    let inline = write(
        "inline.toml",
        "[[keyframe]]\nhour = 1\n[keyframe.look.lut]\nfile = \"/etc/passwd\"\n",
    );
    let e = LookSchedule::load(&inline).unwrap_err();
    assert_eq!(e.line(), Some(4), "{e}");
}
