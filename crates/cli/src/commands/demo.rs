//! `jaggies demo`: the main job (the studies crate's [`Demo`]). Renders the built-in scenes with
//! regular, random, jittered, best-of-K and optimised patterns, measures each image's error, and
//! writes the images, enlarged crops, a labelled comparison and a report.

use crate::args::{ImageArgs, SeedArg};
use crate::error::Result;
use crate::output::{println, write_new, OutputDirectory};
use crate::progress;
use jaggies_studies::demo::Demo;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Directory for the images and the report.
    #[arg(long, default_value = "demo")]
    pub out: PathBuf,
    /// Width, height, and samples per pixel of the compared patterns.
    #[command(flatten)]
    pub image: ImageArgs,
    /// Exact evaluations for the best-of-K and optimised patterns.
    #[arg(long, default_value_t = 4096)]
    pub candidates: usize,
    /// Samples per pixel of the high-sample references (Owen-scrambled Sobol', fresh per pixel).
    #[arg(long, default_value_t = 256)]
    pub reference_spp: usize,
    #[command(flatten)]
    pub seed: SeedArg,
}

pub fn run(args: &Args) -> Result<()> {
    let demo = Demo {
        width: args.image.width,
        height: args.image.height,
        spp: args.image.spp.unwrap_or(ImageArgs::DEFAULT_SPP),
        candidates: args.candidates,
        reference_spp: args.reference_spp,
        seed: args.seed.seed,
        // The whole command already runs on `--threads`.
        threads: None,
    };
    // Written into a temporary directory, moved into place at the end: an interrupted demo leaves
    // nothing behind.
    let output = OutputDirectory::prepare(&args.out)?;
    let bar = progress::bar(demo.units(), "demo");
    let report = demo.run(&bar)?;
    bar.finish_and_clear();
    let root = output.work().to_path_buf();
    for (path, bytes) in report.files() {
        let path = root.join(path);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent)
                .map_err(|e| crate::error::internal(format!("{}: cannot create: {e}", parent.display())))?;
        }
        write_new(&path, &bytes)?;
    }
    let command = format!(
        "jaggies demo --out {} --width {} --height {} --spp {} --candidates {} --reference-spp {} --seed {}",
        args.out.display(),
        demo.width,
        demo.height,
        demo.spp,
        demo.candidates,
        args.reference_spp,
        args.seed.seed
    );
    write_new(&root.join("report.md"), report.markdown(&command).as_bytes())?;
    write_new(&root.join("report.json"), serde_json::to_string_pretty(&report.json()).expect("JSON").as_bytes())?;
    output.finish()?;
    println(&format!(
        "{}/report.md, report.json, comparison.png and the images of each scene, in {:.1} s",
        args.out.display(),
        report.seconds
    ))
}
