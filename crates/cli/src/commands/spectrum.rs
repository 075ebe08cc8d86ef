//! `jaggies spectrum`: the power spectrum of a sample set, or of a pattern averaged over
//! realisations, as a picture (periodogram, radial average, anisotropy) and as JSON.

use crate::args::{kind_parser, SeedArg};
use crate::error::{input, Result};
use crate::input::read_sample_set;
use crate::output::{print_json, OutputFile};
use crate::progress;
use jaggies::measures::spectrum::{default_radius, of_kind, spectrum, Spectrum};
use jaggies::sampling::Kind;
use jaggies_studies::figures::painter::draw_figure;
use jaggies_studies::figures::spectrum as figure;
use serde_json::json;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// A sample set (`-` for standard input); or give --kind and -n.
    #[arg(conflicts_with = "kind")]
    pub file: Option<PathBuf>,
    /// A pattern to draw the sets from.
    #[arg(long, value_parser = kind_parser(), requires = "n")]
    pub kind: Option<Kind>,
    /// Points per set, with --kind.
    #[arg(short, long)]
    pub n: Option<usize>,
    /// Sets of --kind to average (realisation r is drawn with the seed of candidate r).
    #[arg(long, default_value_t = 1)]
    pub realisations: usize,
    /// The largest |k_x| and |k_y| (default 4⌈√n⌉, at least 16).
    #[arg(long)]
    pub radius: Option<usize>,
    #[command(flatten)]
    pub seed: SeedArg,
    /// The picture: `.png` or `.svg`.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the numbers as JSON: the radial average, the anisotropy and the periodogram.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: &Args) -> Result<()> {
    if args.out.is_none() && !args.json {
        return Err(input("give --out spectrum.png (or .svg) for the picture, or --json for the numbers"));
    }
    let format = args.out.as_deref().map(super::plot::picture_format).transpose()?;
    let out = args.out.as_deref().map(OutputFile::prepare).transpose()?;
    let (s, title): (Spectrum, String) = match (&args.file, args.kind) {
        (_, Some(kind)) => {
            let n = args.n.expect("clap requires -n with --kind");
            let radius = args.radius.unwrap_or_else(|| default_radius(n));
            let bar = progress::bar(args.realisations as u64, &format!("spectrum of {kind}"));
            let s = of_kind(kind, n, args.realisations, args.seed.seed, radius, &bar)?;
            bar.finish_and_clear();
            (s, format!("power spectrum of {kind}, n = {n}"))
        }
        (file, None) => {
            if args.realisations != 1 {
                return Err(input("--realisations: a file is one realisation; use --kind to average several"));
            }
            let set = read_sample_set(file.as_deref())?;
            if let Some(n) = args.n.filter(|&n| n != set.len()) {
                return Err(input(format!("-n: the file has {} points, not {n}", set.len())));
            }
            let radius = args.radius.unwrap_or_else(|| default_radius(set.len()));
            let name = file.as_ref().map(|f| f.display().to_string()).unwrap_or_else(|| "standard input".into());
            (spectrum(&[set.into_points()], radius, &jaggies::Quiet)?, format!("power spectrum of {name}"))
        }
    };
    if let (Some(out), Some(format)) = (out, format) {
        out.write(&draw_figure(format, figure::WIDTH, figure::HEIGHT, |p| figure::draw(p, &s, &title)))?;
    }
    if args.json {
        let side = 2 * s.radius + 1;
        let rows: Vec<&[f64]> = s.power.chunks(side).collect();
        print_json(&json!({
            "n": s.n, "realisations": s.realisations, "radius": s.radius,
            "radial": s.radial, "anisotropy": s.anisotropy,
            "power": rows, "power_rows": "k_y from -radius to radius; columns k_x from -radius to radius",
        }))?;
    }
    Ok(())
}
