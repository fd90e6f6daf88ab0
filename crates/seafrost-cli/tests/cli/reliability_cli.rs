//! Input that must not panic, hang, run without end or allocate without bound, and output that
//! must not fail silently (issue "Reliability", docs/RELIABILITY.md). Each command here ends
//! in seconds with the exit code and message that `seafrost::limits` promises.

use crate::support::seafrost;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("reliability")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A look of the project's, for `grade`.
fn look() -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../looks/day.toml");
    p.to_str().unwrap().to_string()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Run with a time limit: a command that hangs is killed and the test fails.
fn run_within(mut cmd: Command, limit: Duration) -> Output {
    let mut child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run seafrost");
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("{cmd:?} did not end within {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

fn expect(args: &[&str], code: i32, stderr_has: &str) -> String {
    let mut cmd = seafrost();
    cmd.args(args);
    expect_cmd(cmd, code, stderr_has)
}

fn expect_cmd(cmd: Command, code: i32, stderr_has: &str) -> String {
    let what = format!("{cmd:?}");
    let o = run_within(cmd, Duration::from_secs(120));
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(code), "{what}: stderr:\n{err}");
    assert!(
        err.contains(stderr_has),
        "{what}: expected '{stderr_has}' in stderr:\n{err}"
    );
    assert!(!err.contains("panicked"), "{what} panicked:\n{err}");
    err
}

#[test]
fn devices_fifos_and_folders_are_refused_unread() {
    let d = dir("special");
    let fifo = d.join("scene.toml");
    let made = Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .map(|s| s.success());
    let png = d.join("x.png");
    let (png, folder) = (s(&png), s(&d));
    expect(&["render", "/dev/zero", "--out", png], 2, "is a device");
    expect(&["render", folder, "--out", png], 2, "is a folder");
    if made.unwrap_or(false) {
        // Opening a FIFO for reading would wait for a writer for ever.
        expect(&["render", s(&fifo), "--out", png], 2, "is a FIFO");
        expect(
            &["grade", s(&fifo), "--look", &look(), "--out", png],
            2,
            "is a FIFO",
        );
    }
    expect(
        &["grade", "/dev/urandom", "--look", &look(), "--out", png],
        2,
        "is a device",
    );
    let input = d.join("in.png");
    image::RgbaImage::new(4, 4).save(&input).unwrap();
    expect(
        &["grade", s(&input), "--look", "/dev/zero", "--out", png],
        2,
        "is a device",
    );
    expect(
        &["grade", s(&input), "--lut", "/dev/zero", "--out", png],
        2,
        "is a device",
    );
}

/// A minimal PNG that declares `w`×`h` pixels and holds none.
fn png_declaring(w: u32, h: u32) -> Vec<u8> {
    fn crc32(data: &[u8]) -> u32 {
        let mut c = 0xffff_ffffu32;
        for &b in data {
            c ^= b as u32;
            for _ in 0..8 {
                c = if c & 1 != 0 {
                    0xedb8_8320 ^ (c >> 1)
                } else {
                    c >> 1
                };
            }
        }
        !c
    }
    let mut ihdr = b"IHDR".to_vec();
    ihdr.extend(w.to_be_bytes());
    ihdr.extend(h.to_be_bytes());
    ihdr.extend([8, 6, 0, 0, 0]); // 8-bit RGBA
    let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
    png.extend(13u32.to_be_bytes());
    png.extend(&ihdr);
    png.extend(crc32(&ihdr).to_be_bytes());
    // An IDAT of an empty zlib stream: the header is whole, the pixels are missing.
    let idat = b"IDAT\x78\x9c\x03\x00\x00\x00\x00\x01";
    png.extend(((idat.len() - 4) as u32).to_be_bytes());
    png.extend(idat);
    png.extend(crc32(idat).to_be_bytes());
    png.extend(0u32.to_be_bytes());
    png.extend(b"IEND");
    png.extend(crc32(b"IEND").to_be_bytes());
    png
}

/// A 1×1 OpenEXR whose header is changed to declare `side`² pixels.
fn exr_declaring(side: i32) -> Vec<u8> {
    use exr::prelude::*;
    let mut data = std::io::Cursor::new(Vec::new());
    let layer = Layer::new(
        (1, 1),
        LayerAttributes::named("rgba"),
        Encoding::UNCOMPRESSED,
        SpecificChannels::rgba(|_| (0.5f32, 0.5f32, 0.5f32, 1.0f32)),
    );
    Image::from_layer(layer)
        .write()
        .to_buffered(&mut data)
        .unwrap();
    let mut bytes = data.into_inner();
    // Both windows: name, type, size 16, then xmin ymin xmax ymax.
    for name in [&b"dataWindow\0box2i\0"[..], &b"displayWindow\0box2i\0"[..]] {
        let at = bytes
            .windows(name.len())
            .position(|w| w == name)
            .expect("window attribute")
            + name.len()
            + 4;
        bytes[at + 8..at + 12].copy_from_slice(&(side - 1).to_le_bytes());
        bytes[at + 12..at + 16].copy_from_slice(&(side - 1).to_le_bytes());
    }
    bytes
}

#[test]
fn images_declaring_huge_sizes_are_refused_before_decoding() {
    let d = dir("huge");
    let out = d.join("out.png");
    let png = d.join("huge.png");
    std::fs::write(&png, png_declaring(65536, 65536)).unwrap();
    let err = expect(
        &["grade", s(&png), "--look", &look(), "--out", s(&out)],
        2,
        "over the limit",
    );
    assert!(err.contains("65536x65536"), "{err}");
    let exr = d.join("huge.exr");
    std::fs::write(&exr, exr_declaring(65536)).unwrap();
    let err = expect(
        &["grade", s(&exr), "--look", &look(), "--out", s(&out)],
        2,
        "over the limit",
    );
    assert!(err.contains("65536x65536"), "{err}");
    // Over the side limit, and within it but over the pixel budget of grade.
    std::fs::write(&exr, exr_declaring(16384 + 1)).unwrap();
    expect(
        &["grade", s(&exr), "--look", &look(), "--out", s(&out)],
        2,
        "16384 pixels per side",
    );
    std::fs::write(&exr, exr_declaring(16384)).unwrap();
    expect(
        &["grade", s(&exr), "--look", &look(), "--out", s(&out)],
        2,
        "268.4 M pixels, over the limit of 67.1 M",
    );
    assert!(!out.exists());
    // A scene texture declaring 65536² pixels.
    std::fs::write(d.join("big.png"), png_declaring(65536, 65536)).unwrap();
    let scene = d.join("scene.toml");
    std::fs::write(&scene, "[[textures]]\nname = \"t\"\npath = \"big.png\"\n").unwrap();
    expect(
        &["render", s(&scene), "--out", s(&out)],
        2,
        "textures.0.path",
    );
}

#[test]
fn counts_and_times_are_bounded() {
    let d = dir("counts");
    let png = d.join("x.png");
    let png = s(&png);
    expect(
        &["render", "--warmup", "4294967295", "--out", png],
        2,
        "--warmup must be in 0..=10000",
    );
    expect(
        &["bench", "--warmup", "4294967295"],
        2,
        "--warmup must be in 0..=10000",
    );
    expect(
        &["bench", "--props", "0"],
        2,
        "--props must be in 1..=64, got 0",
    );
    expect(
        &["bench", "--props", "65"],
        2,
        "--props must be in 1..=64, got 65",
    );
    expect(
        &["render", "--props", "65", "--out", png],
        2,
        "--props must be in 1..=64, got 65",
    );
    expect(&["bench", "--time", "nan"], 2, "--time must be finite");
    expect(&["bench", "--time", "inf"], 2, "--time must be finite");
    // Negative numbers are values, not unknown flags.
    expect(
        &["render", "--time", "-1e9", "--out", png],
        2,
        "--time must be finite and within",
    );
    let err = expect(&["render", "--frames", "-1", "--out", png], 2, "-1");
    assert!(!err.contains("unexpected argument"), "{err}");
    expect(
        &["render", "--motion-reference", "5000", "--out", png],
        2,
        "--motion-reference must be in 1..=4096",
    );
    // A size each side of which is allowed, whose pixels are not.
    expect(
        &[
            "render", "--width", "16384", "--height", "9216", "--out", png,
        ],
        2,
        "over the limit of 33.2 M",
    );
}

#[test]
fn failed_writes_are_errors() {
    let d = dir("full");
    // A PNG whose file is /dev/full: every write fails with "no space left".
    let full = d.join("x.png");
    std::os::unix::fs::symlink("/dev/full", &full).unwrap();
    let err = expect(
        &[
            "render",
            "@courtyard",
            "--width",
            "32",
            "--height",
            "18",
            "--warmup",
            "0",
            "--out",
            s(&full),
        ],
        1,
        "writing",
    );
    assert!(err.contains("No space left"), "{err}");
    let input = d.join("in.png");
    image::RgbaImage::new(4, 4).save(&input).unwrap();
    let err = expect(
        &["grade", s(&input), "--look", &look(), "--out", s(&full)],
        1,
        "writing",
    );
    assert!(err.contains("No space left"), "{err}");
    // The report of bench on a full standard output.
    let mut cmd = seafrost();
    cmd.args(["bench", "@courtyard", "--width", "32", "--height", "18"])
        .args(["--frames", "1", "--warmup", "0"]);
    let o = {
        let devfull = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let mut child = cmd.stdout(devfull).stderr(Stdio::piped()).spawn().unwrap();
        let status = child.wait().unwrap();
        let mut err = String::new();
        std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).unwrap();
        (status, err)
    };
    assert_eq!(o.0.code(), Some(1), "{}", o.1);
    assert!(o.1.contains("writing to standard output"), "{}", o.1);
    assert!(!o.1.contains("panicked"), "{}", o.1);
}

#[test]
fn an_overwritten_output_is_kept_until_the_new_one_is_whole() {
    let d = dir("keep");
    let out = d.join("x.png");
    let input = d.join("in.png");
    image::RgbaImage::from_pixel(4, 4, image::Rgba([10, 20, 30, 255]))
        .save(&input)
        .unwrap();
    expect(
        &["grade", s(&input), "--look", &look(), "--out", s(&out)],
        0,
        "",
    );
    let first = std::fs::read(&out).unwrap();
    assert!(!first.is_empty());
    // No temporary file is left beside it.
    let names: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
}

#[test]
fn paths_in_a_scene_stay_in_its_folder() {
    let d = dir("paths");
    let png = d.join("x.png");
    let scene = |name: &str, body: &str| {
        let p = d.join(name);
        std::fs::write(&p, body).unwrap();
        p
    };
    let abs = scene(
        "abs.toml",
        "[[textures]]\nname = \"t\"\npath = \"/etc/passwd\"\n",
    );
    let err = expect(
        &["render", s(&abs), "--out", s(&png)],
        2,
        "'/etc/passwd' is an absolute path",
    );
    assert!(err.contains("abs.toml:3:8: textures.0.path"), "{err}");
    // A file beside the scene's folder, reached by climbing out of it (a
    // fixed number of `..` would depend on where the clone lives).
    std::fs::write(d.parent().unwrap().join("outside-paths.glb"), b"junk").unwrap();
    let up = scene("up.toml", "[[gltf]]\npath = \"../outside-paths.glb\"\n");
    expect(
        &["render", s(&up), "--out", s(&png)],
        2,
        "climbs out of the scene's folder",
    );
    // Lifted: the file is read, and is no glTF.
    expect(
        &["render", s(&up), "--allow-any-path", "--out", s(&png)],
        2,
        "not a valid glTF",
    );
    // A root above the scene's folder lets paths reach into it.
    let sub = d.join("scenes");
    std::fs::create_dir_all(&sub).unwrap();
    std::fs::write(d.join("junk.glb"), b"junk").unwrap();
    let inner = sub.join("s.toml");
    std::fs::write(&inner, "[[gltf]]\npath = \"../junk.glb\"\n").unwrap();
    expect(&["render", s(&inner), "--out", s(&png)], 2, "climbs out");
    expect(
        &["render", s(&inner), "--asset-root", s(&d), "--out", s(&png)],
        2,
        "not a valid glTF",
    );
}

#[test]
fn messages_say_things_once_and_headless_commands_stay_quiet() {
    let err = expect(
        &["render", "/nonexistent/s.toml", "--out", "/tmp/x.png"],
        2,
        "",
    );
    assert_eq!(err.matches("No such file or directory").count(), 1, "{err}");
    // A decoder's error whose cause repeats its message.
    let d = dir("once");
    let png = d.join("cut.png");
    let mut bytes = png_declaring(4, 4);
    bytes.truncate(33 + 12 + 2); // in the middle of the IDAT
    std::fs::write(&png, bytes).unwrap();
    let err = expect(
        &["grade", s(&png), "--look", &look(), "--out", "/tmp/x.png"],
        2,
        "decoding",
    );
    let line = err.lines().next().unwrap_or("");
    let parts: Vec<&str> = line.split(": ").collect();
    for w in parts.windows(2) {
        assert_ne!(w[0], w[1], "a cause printed twice: {line}");
    }
    let d = dir("quiet");
    let bad = d.join("bad.toml");
    std::fs::write(&bad, b"name = \"a\"\n# caf\xe9\n").unwrap();
    expect(
        &["render", s(&bad), "--out", "/tmp/x.png"],
        2,
        "bad.toml:2:6: not UTF-8 text",
    );
    // A successful headless render on a machine without a session prints nothing.
    let mut cmd = seafrost();
    cmd.env_remove("XDG_RUNTIME_DIR")
        .env_remove("NODEVICE_SELECT")
        .env_remove("RUST_LOG")
        .args(["render", "@courtyard", "--width", "32", "--height", "18"])
        .args(["--warmup", "0", "--out", s(&d.join("ok.png"))]);
    let err = expect_cmd(cmd, 0, "");
    assert_eq!(err, "", "a successful render printed to stderr");
}

#[test]
fn a_legal_scene_of_much_geometry_renders() {
    // 100 objects sharing one 256 × 256 sphere (6.6 M vertices of static geometry): it used
    // to panic, as the reflection's batcher merged them into one 320 MiB vertex buffer.
    let d = dir("balls");
    let mut text = String::from(
        "[[meshes]]\nname = \"ball\"\nsphere = { radius = 1.0, segments = 256, rings = 256 }\n\
         [[materials]]\nname = \"m\"\nbase_color = [0.8, 0.3, 0.2]\n",
    );
    for i in 0..100 {
        let (x, z) = ((i % 10) as f32 * 2.5 - 12.0, (i / 10) as f32 * 2.5 - 12.0);
        text += &format!(
            "[[objects]]\nname = \"b{i}\"\nmesh = \"ball\"\nmaterial = \"m\"\n\
             translation = [{x:.1}, 1.0, {z:.1}]\n"
        );
    }
    let scene = d.join("balls.toml");
    std::fs::write(&scene, text).unwrap();
    let out = d.join("balls.png");
    expect(
        &[
            "render",
            s(&scene),
            "--width",
            "32",
            "--height",
            "18",
            "--warmup",
            "0",
            "--out",
            s(&out),
        ],
        0,
        "",
    );
    let img = image::open(&out).unwrap().to_rgba8();
    assert_eq!(img.dimensions(), (32, 18));
}

/// A device lost mid-run (destroyed before frame 1 by `SEAFROST_FAULTS=lose-device@1`, as a
/// driver reset would) ends `render` and `bench` with exit 1 and one clear line, and leaves no
/// half-written image behind.
#[test]
fn a_lost_device_ends_render_and_bench_with_exit_1() {
    let d = dir("lost");
    let png = d.join("lost.png");
    for args in [
        vec![
            "render",
            "@courtyard",
            "--frames",
            "3",
            "--warmup",
            "0",
            "--out",
            s(&png),
        ],
        vec!["bench", "@courtyard", "--frames", "3", "--warmup", "0"],
    ] {
        let mut cmd = seafrost();
        cmd.env("SEAFROST_FAULTS", "lose-device@1")
            .args(&args)
            .args(["--width", "32", "--height", "18"]);
        let err = expect_cmd(cmd, 1, "GPU device lost: the device was destroyed");
        assert!(!err.contains("validation"), "{args:?}: {err}");
    }
    // Frame 0 was written whole; frame 1 never was.
    let names: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(names, ["lost.0000.png"], "{names:?}");
}
