//! `wecstudy figures [--out results/figures] [--only 2.6,4.5] [--quick]`: the thesis's figures
//! reproduced on the built-in buoy.
//!
//! ```text
//! wecstudy figures                         # every figure into results/figures/
//! wecstudy figures --out results/gallery   # the README gallery
//! wecstudy figures --only 2.6 --quick      # one figure from a short record
//! ```
//!
//! Each figure is computed by [`crate::reproduce`] and drawn by [`crate::figures::thesis`]; each is written as PNG, SVG and the CSV of its data, and its
//! headline number is printed. `--quick` shortens the records (the figures keep their layout;
//! the numbers are then less converged) — the tests use it.

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::figures::thesis;
use crate::reproduce::{self, Context, Options};
use crate::{Error, Result};

/// Arguments of `wecstudy figures`.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// Folder the figures are written to.
    #[arg(long, default_value = "results/figures")]
    pub out: PathBuf,
    /// Only these figures, by thesis number (e.g. `2.6,4.5`); all by default.
    #[arg(long, value_delimiter = ',')]
    pub only: Vec<String>,
    /// Short records and coarse sweeps, for tests and previews.
    #[arg(long)]
    pub quick: bool,
}

/// One figure written.
#[derive(Debug, Clone)]
pub struct Made {
    /// Thesis number, e.g. `2.6`.
    pub id: &'static str,
    /// The headline number(s) of the figure, one line.
    pub headline: String,
    /// The files written (PNG, SVG, CSV).
    pub files: Vec<PathBuf>,
}

/// The figures this build can draw, by thesis number (the catalogue is the experiments').
pub use crate::reproduce::FIGURES;

type Maker = fn(&Args, &Context) -> Result<Made>;

/// Runs the experiment of figure `id` and draws its record into `args.out`.
macro_rules! figure {
    ($id:literal, $experiment:path, $draw:path) => {
        |args: &Args, ctx: &Context| -> Result<Made> {
            let r = $experiment(&Options { quick: args.quick }, ctx)?;
            Ok(Made {
                id: $id,
                headline: r.headline,
                files: $draw(&r.record, &args.out)?,
            })
        }
    };
}

fn maker(id: &str) -> Option<Maker> {
    match id {
        "2.6" => Some(figure!("2.6", reproduce::waves::fig_2_6, thesis::fig_2_6)),
        "4.1" => Some(figure!("4.1", reproduce::heave::fig_4_1, thesis::fig_4_1)),
        "4.2" => Some(figure!("4.2", reproduce::heave::fig_4_2, thesis::fig_4_2)),
        "4.3" => Some(figure!("4.3", reproduce::heave::fig_4_3, thesis::fig_4_3)),
        "4.3L" => Some(figure!(
            "4.3L",
            reproduce::heave::fig_4_3_large,
            thesis::fig_4_3_large
        )),
        "4.4" => Some(figure!(
            "4.4",
            reproduce::tolerance::fig_4_4,
            thesis::fig_4_4
        )),
        "4.5" => Some(figure!(
            "4.5",
            reproduce::radiation::fig_4_5,
            thesis::fig_4_5
        )),
        "4.6" => Some(figure!("4.6", reproduce::heave::fig_4_6, thesis::fig_4_6)),
        "4.7" => Some(figure!("4.7", reproduce::power::fig_4_7, thesis::fig_4_7)),
        "4.6P" => Some(figure!(
            "4.6P",
            reproduce::prediction::fig_4_6_predictive,
            crate::figures::prediction::fig_4_6_predictive
        )),
        "pred" => Some(figure!(
            "pred",
            reproduce::prediction::horizon,
            crate::figures::prediction::horizon
        )),
        "nl" => Some(figure!(
            "nl",
            reproduce::large_motions::hydrostatics,
            crate::figures::large_motions::draw
        )),
        _ => None,
    }
}

/// Draws the selected figures (all when `args.only` is empty) and returns what was written;
/// with all figures, also writes the gallery index `README.md` beside them.
pub fn make(args: &Args) -> Result<Vec<Made>> {
    let ids: Vec<&str> = if args.only.is_empty() {
        FIGURES.iter().map(|f| f.0).collect()
    } else {
        args.only
            .iter()
            .map(|s| s.trim().trim_start_matches("fig").trim_start_matches('.'))
            .collect()
    };
    let mut makers = Vec::new();
    for id in &ids {
        let m = maker(id).ok_or_else(|| {
            let known: Vec<&str> = FIGURES.iter().map(|f| f.0).collect();
            Error::invalid(
                "--only",
                format!("no figure `{id}` (this build draws {})", known.join(", ")),
            )
        })?;
        makers.push(m);
    }
    let ctx = Context::default();
    let made = makers
        .iter()
        .map(|m| m(args, &ctx))
        .collect::<Result<Vec<_>>>()?;
    if args.only.is_empty() {
        write_index(args, &made)?;
    }
    Ok(made)
}

/// Runs `wecstudy figures`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let start = Instant::now();
    let made = make(args)?;
    for m in &made {
        println!("fig {}: {}", m.id, m.headline);
    }
    let n: usize = made.iter().map(|m| m.files.len()).sum();
    println!(
        "wrote {n} files to {} in {:.1} s",
        args.out.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// Writes `README.md` in the output folder: each figure with its headline, image and data.
fn write_index(args: &Args, made: &[Made]) -> Result<PathBuf> {
    let mut md = String::from(
        "# The thesis's figures, reproduced on the built-in buoy\n\n\
         Generated by `wecstudy figures",
    );
    if args.out != Path::new("results/figures") {
        md.push_str(&format!(" --out {}", args.out.display()));
    }
    if args.quick {
        md.push_str(" --quick");
    }
    md.push_str(
        "` (from a checkout: `cargo run --release -- figures ...`); do not edit by hand.\n\
         Each figure is a PNG, an SVG and the CSV of the data drawn. The headline numbers are\n\
         those printed by the command. Device: `DeviceConfig::default()` (built-in buoy, heave,\n\
         ideal PTO); latching uses the thesis's threshold rule [2.60].\n",
    );
    if args.out.join("north_sea").is_dir() {
        md.push_str(
            "\nPower matrices, capture widths, the latching / damping ratio and the AEP contributions\n\
             of the `studies/north_sea.toml` sweep are in [north_sea/](north_sea/README.md).\n",
        );
    }
    if args.out.join("north_sea_thesis_pto").is_dir() {
        md.push_str(
            "The same study on the thesis's PTO (`studies/north_sea_thesis_pto.toml`) is in\n\
             [north_sea_thesis_pto/](north_sea_thesis_pto/README.md).\n",
        );
    }
    for m in made {
        let title = FIGURES.iter().find(|f| f.0 == m.id).map_or("", |f| f.1);
        md.push_str(&format!(
            "\n## Figure {}: {title}\n\n{}\n\n",
            m.id, m.headline
        ));
        let name = |ext: &str| {
            m.files
                .iter()
                .find(|f| f.extension().is_some_and(|e| e == ext))
                .and_then(|f| f.file_name())
                .map(|n| n.to_string_lossy().into_owned())
        };
        if let (Some(png), Some(svg), Some(csv)) = (name("png"), name("svg"), name("csv")) {
            md.push_str(&format!(
                "![Figure {}]({png})\n\n[SVG]({svg}) · [data (CSV)]({csv})\n",
                m.id
            ));
        }
    }
    let path = args.out.join("README.md");
    crate::atomic::write_atomic(&path, md.as_bytes())?;
    Ok(path)
}
