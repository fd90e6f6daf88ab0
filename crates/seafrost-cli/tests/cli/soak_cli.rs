//! `seafrost bench --soak` from the outside: a short soak passes; bad soak flags are bad input.
//! (The growth check itself is unit-tested in `src/cmd/soak.rs` on synthetic samples.)

use crate::support::seafrost;

/// The island (every effect), 300 frames at 16×9: twelve cycles of six phases of settings and
/// sizes. No validation error, and neither the RSS
/// nor wgpu's allocator report grows more than 5 % after the warm-up.
#[test]
fn short_soak_passes() {
    let o = seafrost()
        .args([
            "bench", "--soak", "--frames", "300", "--width", "16", "--height", "9",
        ])
        .output()
        .expect("run seafrost");
    let out = String::from_utf8_lossy(&o.stdout);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.success(),
        "soak failed:\nstdout:\n{out}\nstderr:\n{err}"
    );
    assert!(out.contains("soak: pass"), "{out}");
    // One sample per cycle, each with the RSS.
    assert_eq!(
        out.lines().filter(|l| l.starts_with("frame ")).count(),
        12,
        "{out}"
    );
    assert!(out.contains("baseline"), "{out}");
}

/// A leak of 3 MB a frame (the soak's test hook) fails the shortest soak (3 cycles of 12
/// frames), through the live heap and the resident set.
#[test]
fn a_leak_fails_the_soak() {
    let o = seafrost()
        .args([
            "bench", "--soak", "--frames", "36", "--width", "16", "--height", "9",
        ])
        .env("SEAFROST_SOAK_TEST_LEAK", "3000000")
        .output()
        .expect("run seafrost");
    let out = String::from_utf8_lossy(&o.stdout);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "stdout:\n{out}\nstderr:\n{err}");
    assert!(err.contains("heap in use (floor) grew"), "{err}");
    assert!(err.contains("rss anon (floor) grew"), "{err}");
    let o = seafrost()
        .args(["bench", "--soak", "--frames", "36"])
        .env("SEAFROST_SOAK_TEST_LEAK", "lots")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("SEAFROST_SOAK_TEST_LEAK"));
}

#[test]
fn soak_flags_are_checked() {
    let o = seafrost()
        .args(["bench", "--soak", "--frames", "10"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--soak needs --frames"));
    let o = seafrost()
        .args(["bench", "--soak", "--json"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "--soak with --json");
}
