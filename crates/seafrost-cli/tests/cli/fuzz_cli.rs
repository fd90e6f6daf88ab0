//! The crashes fuzzing found (fuzz/corpus/*/crash-*, docs/RELIABILITY.md "Fuzzing"), through
//! the command: bad input, exit 2, with the file and what is wrong, never a panic (exit 101).

use std::path::{Path, PathBuf};
use std::process::Command;

fn corpus(target: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../fuzz/corpus/{target}"))
}

/// Every glTF crash reproducer, named by a scene that `render` loads (the scene is refused
/// before any device is made).
#[test]
fn gltf_crash_reproducers_are_bad_input() {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fuzz_cli");
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let mut found = 0;
    for f in std::fs::read_dir(corpus("gltf")).unwrap() {
        let f = f.unwrap().path();
        let name = f.file_name().unwrap().to_str().unwrap().to_string();
        if !name.starts_with("crash-") {
            continue;
        }
        found += 1;
        std::fs::copy(&f, d.join(&name)).unwrap();
        let scene = d.join("s.toml");
        std::fs::write(&scene, format!("[[gltf]]\npath = \"{name}\"\n")).unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_seafrost"))
            .args(["render", scene.to_str().unwrap(), "--out"])
            .arg(d.join("out.png"))
            .args(["--width", "32", "--height", "18"])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{name}: {err}");
        assert!(
            err.contains("s.toml:2:8: gltf.0.path: glTF import failed: ")
                && err.contains(&format!("{name}: not a valid glTF file: ")),
            "{name}: {err}"
        );
    }
    assert!(found >= 3, "{found} glTF reproducers");
}
