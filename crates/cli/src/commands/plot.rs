//! `jaggies plot`: a pattern in the pixel with its worst half-plane, as PNG or SVG.

use crate::error::{input, Result};
use crate::figures::{painter::Painter, pattern, svg::Svg};
use crate::input::read_sample_set;
use crate::output::OutputFile;
use jaggies::discrepancy::angular;
use jaggies_raster::{Canvas, Rgb};
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The sample set; `-` for standard input.
    pub file: PathBuf,
    /// The picture: `.png` or `.svg`.
    #[arg(long)]
    pub out: PathBuf,
    /// Draw the stratum grid (the most square r × c layout of n).
    #[arg(long)]
    pub strata: bool,
    /// A title (default: the file's name).
    #[arg(long)]
    pub title: Option<String>,
}

/// Renders a figure drawn through [`Painter`] to the format `path`'s extension names.
pub fn render(path: &Path, width: f64, height: f64, draw: impl Fn(&mut dyn Painter)) -> Result<Vec<u8>> {
    match path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase()).as_deref() {
        Some("svg") => {
            let mut svg = Svg::new(width, height);
            draw(&mut svg);
            Ok(svg.finish().into_bytes())
        }
        Some("png") => {
            let mut canvas = Canvas::new(width as usize, height as usize, Rgb::WHITE);
            draw(&mut canvas);
            Ok(canvas.to_png())
        }
        _ => Err(input(format!("{}: the picture's name must end in .png or .svg", path.display()))),
    }
}

/// Checks that a picture's name ends in `.png` or `.svg`.
pub fn check_picture_name(path: &Path) -> Result<()> {
    match path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase()).as_deref() {
        Some("png") | Some("svg") => Ok(()),
        _ => Err(input(format!("{}: the picture's name must end in .png or .svg", path.display()))),
    }
}

pub fn run(args: &Args) -> Result<()> {
    let set = read_sample_set(Some(&args.file))?;
    check_picture_name(&args.out)?;
    let out = OutputFile::prepare(&args.out)?;
    let d = angular::discrepancy(&set);
    let title = args.title.clone().unwrap_or_else(|| {
        format!(
            "{} ({} points)",
            args.file.file_name().map(|f| f.to_string_lossy().to_string()).unwrap_or_default(),
            set.len()
        )
    });
    let bytes = render(&args.out, pattern::WIDTH, pattern::HEIGHT, |p| {
        pattern::draw(p, set.points(), &d, args.strata, &title)
    })?;
    out.write(&bytes)
}
