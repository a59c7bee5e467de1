//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

/// The third-party BEM files (`../shared/data` beside the checkout, or `$WECSTUDY_SHARED_DATA`).
///
/// Returns `None`, after printing a visible `SKIPPED` line, when they are absent — as in a
/// user's clone. With `WECSTUDY_REQUIRE_SHARED=1` (set by `.ci/run`) their absence is a failure.
pub fn shared_data() -> Option<PathBuf> {
    let dir = std::env::var_os("WECSTUDY_SHARED_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/data"));
    if dir.join("wamit/sphere_r5_h50/sphere.1").is_file() {
        return Some(dir);
    }
    if std::env::var("WECSTUDY_REQUIRE_SHARED").is_ok_and(|v| v == "1") {
        panic!(
            "shared BEM data not found at {} but WECSTUDY_REQUIRE_SHARED=1",
            dir.display()
        );
    }
    eprintln!(
        "SKIPPED: shared BEM data not found at {} (set WECSTUDY_SHARED_DATA)",
        dir.display()
    );
    None
}

/// A fresh temporary directory under the target dir, unique per test.
pub fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wecstudy-test-{}-{}", name, std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create temp dir");
    dir
}
