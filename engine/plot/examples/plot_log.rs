//! Renders a log: `cargo run -p forcelab-plot --example plot_log -- LOG.csv OUT.png|svg [a,b,c]`.

use forcelab_plot::{channels_figure, paper_figure, Log, PlotOptions};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let (Some(log), Some(out)) = (args.next(), args.next()) else {
        return Err("usage: plot_log LOG.csv OUT.png|svg [channel,channel,...]".into());
    };
    let log = Log::read(&log)?;
    let out = PathBuf::from(out);
    let opts = PlotOptions {
        title: Some(log.path().display().to_string()),
        ..PlotOptions::default()
    };
    let not_drawn = match args.next() {
        Some(list) => channels_figure(
            &log,
            &list.split(',').map(String::from).collect::<Vec<_>>(),
            &out,
            &opts,
        )?,
        None => paper_figure(&log, &out, &opts)?,
    };
    for n in not_drawn {
        eprintln!("warning: {}: {n}", log.path().display());
    }
    Ok(())
}
