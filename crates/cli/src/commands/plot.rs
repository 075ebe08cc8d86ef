//! `jaggies plot`: a pattern in the pixel with its worst half-plane, as PNG or SVG (the studies
//! crate's figure).

use crate::error::{input, Result};
use crate::input::read_sample_set;
use crate::output::OutputFile;
use jaggies_studies::figures::painter::{draw_figure, Format};
use jaggies_studies::figures::pattern;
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

/// The picture's format from its name: `.png` or `.svg`.
pub fn picture_format(path: &Path) -> Result<Format> {
    Format::of_path(path)
        .ok_or_else(|| input(format!("{}: the picture's name must end in .png or .svg", path.display())))
}

pub fn run(args: &Args) -> Result<()> {
    let set = read_sample_set(Some(&args.file))?;
    let format = picture_format(&args.out)?;
    let out = OutputFile::prepare(&args.out)?;
    let d = jaggies::discrepancy(&set);
    let title = args.title.clone().unwrap_or_else(|| {
        let name = args.file.file_name().map(|f| f.to_string_lossy().to_string()).unwrap_or_default();
        format!("{name} ({} points)", set.len())
    });
    let bytes = draw_figure(format, pattern::WIDTH, pattern::HEIGHT, |p| {
        pattern::draw(p, set.points(), &d, args.strata, &title)
    });
    out.write(&bytes)
}
