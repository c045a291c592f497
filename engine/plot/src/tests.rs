//! Rendering tests: real PNG/SVG files, checked by their pixels and text.

use crate::figure::{render, Geometry, STRIP_FRACTION};
use crate::select::{self, CONTACT};
use crate::{channels_figure, paper_figure, Log, PlotError, PlotOptions};
use image::{Rgb, RgbImage};
use std::collections::HashSet;
use std::path::PathBuf;

/// A 1 s run at 1 kHz: contact for 0.4 ≤ t < 0.6, regime 0 then 1 from t = 0.5, a NaN gap in the force.
fn synthetic_log() -> Log {
    let mut text = String::from(
        "time_s,q_j1_rad,ref_q_j1,true_qd_j1_rad_s,force_measured_n,ref_force_n,ctl_force_filtered_n,\
         true_contact_force_n,true_in_contact,ctl_regime\n",
    );
    for i in 0..=1000 {
        let t = i as f64 / 1000.0;
        let contact = (0.4..0.6).contains(&t);
        let f = if contact {
            20.0 * (1.0 + (30.0 * t).sin() * 0.2)
        } else {
            0.0
        };
        let measured = if (0.7..0.72).contains(&t) {
            "NaN".to_string()
        } else {
            format!("{}", f + 0.5)
        };
        let row = [
            t,
            t.sin(),
            (t * 1.1).sin(),
            t.cos(),
            0.0,
            if t >= 0.4 { 20.0 } else { 0.0 },
            f * 0.95,
            f,
            if contact { 1.0 } else { 0.0 },
            if t >= 0.5 { 1.0 } else { 0.0 },
        ]
        .map(|v| v.to_string());
        let mut row = row.to_vec();
        row[4] = measured;
        text += &row.join(",");
        text.push('\n');
    }
    Log::parse(&text, "synthetic/log.csv").unwrap()
}

/// A unique output path in the temp dir (removed by the caller).
fn out_path(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("forcelab-plot-{}-{name}", std::process::id()))
}

fn load_png(path: &PathBuf) -> RgbImage {
    image::open(path).unwrap().to_rgb8()
}

const WHITE: Rgb<u8> = Rgb([255, 255, 255]);

fn close(a: Rgb<u8>, b: [u8; 3]) -> bool {
    a.0.iter().zip(b).all(|(x, y)| x.abs_diff(y) <= 3)
}

/// The contact band colour over a white background.
fn band_on_white() -> [u8; 3] {
    let blend = |c: u8| (255.0 * (1.0 - CONTACT.3) + c as f64 * CONTACT.3).round() as u8;
    [blend(CONTACT.0), blend(CONTACT.1), blend(CONTACT.2)]
}

/// Share of the pixels of column `x`, rows `ys`, that satisfy `pred`.
fn column_share(
    img: &RgbImage,
    x: u32,
    ys: std::ops::Range<i32>,
    pred: impl Fn(Rgb<u8>) -> bool,
) -> f64 {
    let n = ys.len() as f64;
    ys.filter(|&y| pred(*img.get_pixel(x, y as u32))).count() as f64 / n
}

fn x_of(g: &Geometry, t: f64) -> u32 {
    let share = (t - g.t.start) / (g.t.end - g.t.start);
    (g.x.start as f64 + share * (g.x.end - g.x.start) as f64).round() as u32
}

#[test]
fn png_has_the_size_and_is_not_blank() {
    let out = out_path("paper.png");
    paper_figure(&synthetic_log(), &out, &PlotOptions::default()).unwrap();
    let img = load_png(&out);
    assert_eq!(img.dimensions(), (1200, 800));
    let inked = img.pixels().filter(|p| **p != WHITE).count() as f64 / (1200.0 * 800.0);
    let colours: HashSet<[u8; 3]> = img.pixels().map(|p| p.0).collect();
    assert!(inked > 0.05 && inked < 0.8, "non-white share {inked}");
    assert!(colours.len() > 20, "{} colours", colours.len());
    std::fs::remove_file(out).unwrap();
}

#[test]
fn custom_size_and_title() {
    let out = out_path("small.png");
    let opts = PlotOptions {
        width_px: 640,
        height_px: 400,
        title: Some("beam tap".into()),
        ..PlotOptions::default()
    };
    paper_figure(&synthetic_log(), &out, &opts).unwrap();
    assert_eq!(load_png(&out).dimensions(), (640, 400));
    std::fs::remove_file(out).unwrap();
}

#[test]
fn contact_bands_and_regime_strips_are_drawn_where_flagged() {
    let log = synthetic_log();
    let out = out_path("bands.png");
    let geometry = render(
        &select::paper(&log, &select::PluginPanels::Default).unwrap(),
        &out,
        &PlotOptions::default(),
    )
    .unwrap();
    let img = load_png(&out);
    assert_eq!(geometry.len(), 3);
    for g in &geometry {
        let strip = ((g.y.end - g.y.start) as f64 * STRIP_FRACTION) as i32;
        let body = g.y.start + strip + 2..g.y.end - 2;
        let band = column_share(&img, x_of(g, 0.45), body.clone(), |p| {
            close(p, band_on_white())
        });
        let outside_band = column_share(&img, x_of(g, 0.2), body.clone(), |p| {
            close(p, band_on_white())
        });
        let outside_white = column_share(&img, x_of(g, 0.2), body, |p| p == WHITE);
        assert!(band > 0.6, "band share {band} in {g:?}");
        assert!(
            outside_band == 0.0 && outside_white > 0.6,
            "{outside_band} {outside_white}"
        );
        let top = g.y.start + 1..g.y.start + strip - 1;
        let regime0 = column_share(&img, x_of(g, 0.25), top.clone(), |p| {
            close(p, [255, 187, 120])
        });
        let regime1 = column_share(&img, x_of(g, 0.8), top, |p| close(p, [152, 223, 138]));
        assert!(regime0 > 0.8 && regime1 > 0.8, "{regime0} {regime1}");
    }
    std::fs::remove_file(out).unwrap();
}

#[test]
fn panels_share_the_time_axis() {
    let log = synthetic_log();
    let out = out_path("axes.png");
    let geometry = render(
        &select::paper(&log, &select::PluginPanels::Default).unwrap(),
        &out,
        &PlotOptions::default(),
    )
    .unwrap();
    assert!(geometry
        .windows(2)
        .all(|w| w[0].x == w[1].x && w[0].t == w[1].t && w[0].y.end <= w[1].y.start));
    std::fs::remove_file(out).unwrap();
}

#[test]
fn svg_has_paths_and_channel_names() {
    let out = out_path("channels.svg");
    let names = ["force_measured_n", "true_qd_j1_rad_s", "ctl_regime"].map(String::from);
    channels_figure(&synthetic_log(), &names, &out, &PlotOptions::default()).unwrap();
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(
        svg.starts_with("<svg") && svg.contains("width=\"1200\"") && svg.contains("height=\"800\"")
    );
    assert!(svg.matches("<polyline").count() >= 3, "no lines in the SVG");
    for text in names.iter().map(String::as_str).chain([
        "force [N]",
        "angular velocity [rad/s]",
        "time [s]",
    ]) {
        assert!(svg.contains(text), "`{text}` missing from the SVG");
    }
    std::fs::remove_file(out).unwrap();
}

#[test]
fn missing_column_is_an_error_naming_it() {
    let out = out_path("missing.png");
    let err = channels_figure(
        &synthetic_log(),
        &["no_such_n".into()],
        &out,
        &PlotOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(&err, PlotError::MissingColumn { column, .. } if column == "no_such_n"));
    assert!(err.to_string().contains("synthetic/log.csv"));
    assert!(!out.exists());
    let no_time = Log::parse("t,force_measured_n\n0,1\n", "no_time.csv").unwrap();
    let err = paper_figure(&no_time, &out, &PlotOptions::default()).unwrap_err();
    assert!(matches!(err, PlotError::MissingColumn { column, .. } if column == "time_s"));
}

#[test]
fn malformed_csv_file_is_an_error_naming_the_file() {
    let path = out_path("bad.csv");
    std::fs::write(&path, "time_s,force_measured_n\n0,1\n0.001,oops\n").unwrap();
    let err = Log::read(&path).unwrap_err();
    assert!(
        matches!(err, PlotError::Malformed { line: 3, .. }),
        "{err:?}"
    );
    assert!(err.to_string().contains(&*path.to_string_lossy()) && err.to_string().contains("oops"));
    std::fs::remove_file(path).unwrap();
}

#[test]
fn bad_outputs_are_errors_not_panics() {
    let log = synthetic_log();
    let opts = PlotOptions::default();
    let err = paper_figure(&log, &out_path("plot.jpg"), &opts).unwrap_err();
    assert!(matches!(err, PlotError::UnsupportedFormat { .. }));
    let tiny = PlotOptions {
        width_px: 10,
        ..opts.clone()
    };
    assert!(matches!(
        paper_figure(&log, &out_path("t.png"), &tiny),
        Err(PlotError::BadSize { .. })
    ));
    for ext in ["png", "svg"] {
        let out = PathBuf::from(format!("/nonexistent/forcelab/plot.{ext}"));
        let err = paper_figure(&log, &out, &opts).unwrap_err();
        assert!(matches!(err, PlotError::Write { .. }), "{ext}: {err:?}");
        // The operating system's message, once, and no Rust debug text.
        assert_eq!(
            err.to_string(),
            format!(
                "cannot write {}: No such file or directory (os error 2)",
                out.display()
            )
        );
    }
}

#[test]
fn non_finite_cells_are_not_drawn_and_reported_by_column() {
    let text =
        "time_s,force_measured_n,q_a_rad,x_n\n0,1,0,NaN\n1,inf,0.1,1\n2,-inf,NaN,2\n3,,0.2,3\n";
    let log = Log::parse(text, "nan.csv").unwrap();
    let out = out_path("nan.png");
    let not_drawn = paper_figure(&log, &out, &PlotOptions::default()).unwrap();
    let counts: Vec<(&str, usize, usize)> = not_drawn
        .iter()
        .map(|n| (n.column.as_str(), n.count, n.rows))
        .collect();
    assert_eq!(counts, [("force_measured_n", 3, 4), ("q_a_rad", 1, 4)]);
    assert_eq!(
        not_drawn[0].to_string(),
        "column `force_measured_n`: 3 of 4 values are NaN, empty or infinite; those points are not drawn"
    );
    let names = ["x_n".to_string()];
    let only_x = channels_figure(&log, &names, &out, &PlotOptions::default()).unwrap();
    assert_eq!(only_x.len(), 1);
    assert_eq!((only_x[0].column.as_str(), only_x[0].count), ("x_n", 1));
    std::fs::remove_file(out).unwrap();
}

#[test]
fn a_huge_bad_cell_gives_a_short_message() {
    let cell = "x".repeat(1 << 20);
    let err = Log::parse(&format!("time_s,a_n\n0,{cell}\n"), "big.csv").unwrap_err();
    let message = err.to_string();
    assert!(message.len() < 300, "{} bytes", message.len());
    assert!(
        message.contains("(1048576 bytes)` in column `a_n` is not a number"),
        "{message}"
    );
}

#[cfg(unix)]
#[test]
fn logs_that_are_not_regular_files_are_refused_without_reading() {
    let err = Log::read("/dev/zero").unwrap_err();
    assert_eq!(
        err.to_string(),
        "cannot read /dev/zero: it is a character device, not a regular file"
    );
    let dir = std::env::temp_dir();
    let err = Log::read(&dir).unwrap_err();
    assert!(
        err.to_string()
            .ends_with(": it is a directory, not a regular file"),
        "{err}"
    );
}

#[test]
fn degenerate_logs_still_render() {
    let opts = PlotOptions::default();
    for (name, text) in [
        ("one_row.png", "time_s,force_measured_n\n0,3\n"),
        (
            "all_nan.png",
            "time_s,force_measured_n,q_a_rad\n0,NaN,NaN\n1,NaN,NaN\n",
        ),
        (
            "no_contact.svg",
            "time_s,force_measured_n,true_in_contact\n0,1,0\n1,2,0\n",
        ),
    ] {
        let out = out_path(name);
        paper_figure(&Log::parse(text, name).unwrap(), &out, &opts).unwrap();
        assert!(std::fs::metadata(&out).unwrap().len() > 0, "{name}");
        std::fs::remove_file(out).unwrap();
    }
    let header_only = Log::parse("time_s,force_measured_n\n", "h.csv").unwrap();
    assert!(matches!(
        paper_figure(&header_only, &out_path("h.png"), &opts),
        Err(PlotError::NoData { .. })
    ));
    let nothing = Log::parse("time_s,foo\n0,1\n", "n.csv").unwrap();
    assert!(matches!(
        paper_figure(&nothing, &out_path("n.png"), &opts),
        Err(PlotError::NoData { .. })
    ));
}
