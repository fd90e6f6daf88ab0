//! Helpers the CLI test modules share.

use std::path::PathBuf;
use std::process::Command;

/// The `seafrost` binary under test.
pub fn seafrost() -> Command {
    Command::new(env!("CARGO_BIN_EXE_seafrost"))
}

/// A fresh folder for a test's outputs under Cargo's test temp dir.
pub fn out_dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Run `seafrost args`: it exits with `code`, its stderr holds every `stderr_has`, and it did
/// not panic.
pub fn assert_exit(args: &[&str], code: i32, stderr_has: &[&str]) {
    let o = seafrost().args(args).output().expect("run seafrost");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(
        o.status.code(),
        Some(code),
        "seafrost {args:?}: stderr:\n{err}"
    );
    for s in stderr_has {
        assert!(
            err.contains(s),
            "seafrost {args:?}: expected '{s}' in stderr:\n{err}"
        );
    }
    assert!(
        !err.contains("panicked"),
        "seafrost {args:?} panicked:\n{err}"
    );
}
