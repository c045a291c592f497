//! Frames per second of the DD Arm II scene at 640×480 and 1280×720: render + read-back, and
//! render + read-back + H.264 encode. Criterion's "thrpt" (elem/s) is frames per second.
//! Pick the backend with `WGPU_BACKEND=vulkan|gl`.

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use forcelab_render::{Mp4Writer, RenderSettings, Renderer};
use std::time::{Duration, Instant};

/// Renders frame `k` of a slow joint sweep.
fn frame(arm: &mut common::Arm, renderer: &mut Renderer, k: u64) -> Vec<u8> {
    let mut q = common::Q;
    q[0] = 0.3 * (k as f64 * 0.05).sin();
    let state = arm.frame(&q, k as f64 / 60.0, 10.0 + (k % 20) as f64);
    renderer
        .render(&state)
        .map(<[u8]>::to_vec)
        .unwrap_or_default()
}

fn bench_size(c: &mut Criterion, width: u32, height: u32) {
    let mut arm = common::arm();
    let settings = RenderSettings {
        width,
        height,
        ..Default::default()
    };
    let Some(mut renderer) = common::renderer_or_skip(&arm.geometry, &settings) else {
        return;
    };
    let mut group = c.benchmark_group(format!("{width}x{height}"));
    group.throughput(Throughput::Elements(1));
    group.sample_size(20);
    group.measurement_time(Duration::from_secs(5));
    let mut k = 0;
    group.bench_function("render+readback", |b| {
        b.iter(|| {
            k += 1;
            frame(&mut arm, &mut renderer, k)
        })
    });
    let path = std::env::temp_dir().join(format!("forcelab_bench_{width}x{height}.mp4"));
    group.bench_function("render+readback+h264", |b| {
        b.iter_custom(|iters| {
            let Ok(mut writer) = Mp4Writer::create(&path, width, height, 60.0) else {
                return Duration::ZERO;
            };
            let start = Instant::now();
            for _ in 0..iters {
                k += 1;
                let rgba = frame(&mut arm, &mut renderer, k);
                let _ = writer.push(&rgba);
            }
            let elapsed = start.elapsed();
            let _ = writer.finish();
            elapsed
        })
    });
    group.finish();
}

fn frames(c: &mut Criterion) {
    bench_size(c, 640, 480);
    bench_size(c, 1280, 720);
}

// criterion_group! defines an undocumented `pub fn benches`.
#[allow(missing_docs)]
mod group {
    use super::*;
    criterion_group!(benches, frames);
}
criterion_main!(group::benches);
