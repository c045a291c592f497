//! Golden-image test of the DD Arm II scene at 320×240.
//!
//! Tolerance: at least 98 % of pixels must be within 12/255 on every channel of the committed
//! image (llvmpipe and lavapipe rasterise MSAA edges slightly differently). Regenerate the golden
//! with `FORCELAB_UPDATE_GOLDEN=1 cargo test -p forcelab-render --test golden`, then look at it.

mod common;

use forcelab_render::{write_png, RenderSettings};
use std::path::Path;

/// Maximum per-channel difference for a pixel to count as matching.
const CHANNEL_TOLERANCE: u8 = 12;
/// Fraction of pixels that must match.
const MIN_MATCHING: f64 = 0.98;

fn read_png(path: &Path) -> (u32, u32, Vec<u8>) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| {
        panic!(
            "{}: {e}; generate it with FORCELAB_UPDATE_GOLDEN=1",
            path.display()
        )
    });
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .expect("golden PNG header");
    let mut buf = vec![0; reader.output_buffer_size().expect("PNG size")];
    let info = reader.next_frame(&mut buf).expect("golden PNG data");
    assert_eq!(
        info.color_type,
        png::ColorType::Rgba,
        "golden must be RGBA8"
    );
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

/// Fraction of pixels whose channels all differ by at most `CHANNEL_TOLERANCE`.
fn matching_fraction(a: &[u8], b: &[u8]) -> f64 {
    let ok = a
        .chunks_exact(4)
        .zip(b.chunks_exact(4))
        .filter(|(p, q)| {
            p.iter()
                .zip(q.iter())
                .all(|(x, y)| x.abs_diff(*y) <= CHANNEL_TOLERANCE)
        })
        .count();
    ok as f64 / (a.len() / 4) as f64
}

#[test]
fn arm_matches_the_golden_image() {
    let mut arm = common::arm();
    let settings = RenderSettings {
        width: 320,
        height: 240,
        ..Default::default()
    };
    let Some(mut renderer) = common::renderer_or_skip(&arm.geometry, &settings) else {
        return;
    };
    let image = common::golden_frames(&mut arm, &mut renderer, 10);
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/arm_320x240.png");
    if std::env::var_os("FORCELAB_UPDATE_GOLDEN").is_some_and(|v| v == "1") {
        write_png(&golden, 320, 240, &image).expect("golden written");
        eprintln!("updated {}", golden.display());
        return;
    }
    let actual = Path::new(env!("CARGO_TARGET_TMPDIR")).join("arm_320x240_actual.png");
    write_png(&actual, 320, 240, &image).expect("actual written");
    let (w, h, expected) = read_png(&golden);
    assert_eq!((w, h), (320, 240));
    let fraction = matching_fraction(&image, &expected);
    eprintln!(
        "{:.3} % of pixels match ({})",
        fraction * 100.0,
        renderer.adapter_info()
    );
    assert!(
        fraction >= MIN_MATCHING,
        "only {:.2} % of pixels within {CHANNEL_TOLERANCE}/255 of the golden; actual image: {}",
        fraction * 100.0,
        actual.display()
    );
}

#[test]
fn image_is_not_blank_and_overlays_show() {
    let mut arm = common::arm();
    let settings = RenderSettings {
        width: 320,
        height: 240,
        ..Default::default()
    };
    let Some(mut renderer) = common::renderer_or_skip(&arm.geometry, &settings) else {
        return;
    };
    let image = common::golden_frames(&mut arm, &mut renderer, 3);
    let bg = settings.background.map(|c| (c * 255.0).round() as u8);
    let differs = image
        .chunks_exact(4)
        .filter(|p| p[..3].iter().zip(bg).any(|(a, b)| a.abs_diff(b) > 20))
        .count();
    assert!(
        differs > 320 * 240 / 10,
        "only {differs} non-background pixels"
    );
    // The arm's orange must appear somewhere.
    let orange = image
        .chunks_exact(4)
        .filter(|p| p[0] > 150 && p[1] > 50 && p[1] < 140 && p[2] < 60)
        .count();
    assert!(orange > 200, "only {orange} orange pixels");
    // Time text is white over a dark outline in the top-left corner.
    let white = (0..40)
        .flat_map(|y| (0..120).map(move |x| (y * 320 + x) * 4))
        .filter(|&i| image[i..i + 3].iter().all(|&c| c == 255))
        .count();
    assert!(white > 40, "time text missing ({white} white pixels)");
}

#[test]
fn wrong_pose_count_is_an_error_not_a_panic() {
    let mut arm = common::arm();
    let settings = RenderSettings {
        width: 64,
        height: 48,
        ..Default::default()
    };
    let Some(mut renderer) = common::renderer_or_skip(&arm.geometry, &settings) else {
        return;
    };
    let mut state = arm.frame(&common::Q, 0.0, 0.0);
    state.link_poses.pop();
    let err = renderer
        .render(&state)
        .expect_err("short pose list rejected");
    assert!(err.to_string().contains("link poses"), "{err}");
}
