//! Reproducibility: the same scene with the same seed, run twice into two directories, gives a
//! byte-identical `log.csv` (the recorder writes shortest round-trip decimals and the plant is
//! built with Rapier's `enhanced-determinism`). `arm_press` exercises the whole loop: the DD
//! Arm II, the compliant sensor, contact with the environment and the `joint_pd` plugin.

use forcelab_tests::{forcelab_run, repo_path, TempDir};

#[test]
fn arm_press_twice_gives_byte_identical_logs() {
    let dir = TempDir::new("determinism");
    let scene = repo_path("scenes/demo/arm_press.toml");
    let (a, b) = (dir.join("a"), dir.join("b"));
    // Both runs through the binary, at the same time: no shared state between processes.
    let (ra, rb) = std::thread::scope(|s| {
        let ha = s.spawn(|| forcelab_run(&scene, &a));
        let hb = s.spawn(|| forcelab_run(&scene, &b));
        (ha.join().expect("run a"), hb.join().expect("run b"))
    });
    for (name, (code, _, stderr)) in [("a", &ra), ("b", &rb)] {
        assert_eq!(*code, Some(0), "run {name} failed: {stderr}");
    }
    let la = std::fs::read(a.join("log.csv")).expect("log a");
    let lb = std::fs::read(b.join("log.csv")).expect("log b");
    assert!(
        la.len() > 10_000,
        "log.csv is suspiciously short: {} bytes",
        la.len()
    );
    if la != lb {
        let first = la
            .iter()
            .zip(&lb)
            .position(|(x, y)| x != y)
            .unwrap_or(la.len().min(lb.len()));
        let line = la[..first].iter().filter(|c| **c == b'\n').count() + 1;
        panic!("log.csv differs between two runs of the same scene, first at line {line} (byte {first})");
    }
    // The manifests name the same scene hash and seed.
    let ma = std::fs::read_to_string(a.join("manifest.json")).expect("manifest a");
    let mb = std::fs::read_to_string(b.join("manifest.json")).expect("manifest b");
    assert_eq!(ma, mb, "manifest.json differs");
}
