//! `jaggies render`: render a scene with any sample pattern.

use crate::args::{parse_kind, ImageArgs, SeedArg};
use crate::error::{input, Result};
use crate::input::read_sample_set;
use crate::output::{print_json, println, OutputFile};
use crate::progress;
use jaggies::sampling::Kind;
use jaggies_render::image::Image;
use jaggies_render::reference::{analytic, errors};
use jaggies_render::render::{render, Settings};
use jaggies_render::scene::{Edge, Scene, NAMED};
use jaggies_studies::patterns::{PatternSpec, PerPixel, Sampling};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// How each pixel's samples are chosen (the studies crate's [`PerPixel`], for clap).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum PerPixelArg {
    /// The same set in every pixel (shows the pattern's structured error).
    Same,
    /// A pool of sets, assigned by a hash of the pixel.
    Pool,
    /// Re-randomised per pixel: a fresh set of a generator, or a symmetry of a fixed set.
    Scramble,
}

impl From<PerPixelArg> for PerPixel {
    fn from(a: PerPixelArg) -> PerPixel {
        match a {
            PerPixelArg::Same => PerPixel::Same,
            PerPixelArg::Pool => PerPixel::Pool,
            PerPixelArg::Scramble => PerPixel::Scramble,
        }
    }
}

/// A pattern as given on the command line: a generator's name, `best`, `optimised`, or otherwise a
/// file of samples (`file:` may prefix a path that is also a pattern's name).
#[derive(Clone, Debug, PartialEq)]
pub enum PatternArg {
    /// A generator.
    Kind(Kind),
    /// The best of K jittered sets.
    Best,
    /// An optimised set.
    Optimised,
    /// The atlas's best known set of `--spp` points (16 by default).
    Atlas,
    /// A file of samples.
    File(PathBuf),
}

pub fn parse_pattern(s: &str) -> std::result::Result<PatternArg, String> {
    match s {
        "best" => Ok(PatternArg::Best),
        "optimised" | "optimized" => Ok(PatternArg::Optimised),
        "atlas" => Ok(PatternArg::Atlas),
        _ => {
            if let Some(path) = s.strip_prefix("file:") {
                return Ok(PatternArg::File(PathBuf::from(path)));
            }
            match parse_kind(s) {
                Ok(kind) => Ok(PatternArg::Kind(kind)),
                Err(_) if s.is_empty() => Err("a pattern: a generator, best, optimised, atlas or a file".into()),
                Err(_) => Ok(PatternArg::File(PathBuf::from(s))),
            }
        }
    }
}

/// The pattern for the studies crate (a file is read here, its errors naming it).
fn pattern_spec(arg: &PatternArg) -> Result<PatternSpec> {
    Ok(match arg {
        PatternArg::Atlas => PatternSpec::Atlas,
        PatternArg::Kind(k) => PatternSpec::Kind(*k),
        PatternArg::Best => PatternSpec::Best,
        PatternArg::Optimised => PatternSpec::Optimised,
        PatternArg::File(path) => {
            PatternSpec::Given { points: read_sample_set(Some(path))?.into_points(), name: path.display().to_string() }
        }
    })
}

/// The scene named (`halfplane`, `checkerboard`, `spheres`) or read from a TOML file.
pub fn load_scene(name: &str, width: usize, height: usize, edge: Option<Edge>) -> Result<Scene> {
    if let Some(scene) = Scene::named(name, width, height, edge) {
        return Ok(scene);
    }
    let text = std::fs::read_to_string(name)
        .map_err(|e| input(format!("{name}: cannot read ({e}); scenes are {} or a .toml file", NAMED.join(", "))))?;
    Scene::from_toml(&text).map_err(|e| input(format!("{name}: {e}")))
}

pub fn parse_edge(s: &str) -> std::result::Result<Edge, String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|t| t.trim().parse::<f64>())
        .collect::<std::result::Result<_, _>>()
        .map_err(|_| format!("'{s}': expected a,b,c"))?;
    match v[..] {
        [a, b, c] if a.is_finite() && b.is_finite() && c.is_finite() && (a != 0.0 || b != 0.0) => Ok(Edge { a, b, c }),
        _ => Err(format!("'{s}': expected three finite numbers a,b,c with a, b not both 0")),
    }
}

fn parse_crop(s: &str) -> std::result::Result<[usize; 4], String> {
    let v: Vec<usize> = s
        .split(',')
        .map(|t| t.trim().parse::<usize>())
        .collect::<std::result::Result<_, _>>()
        .map_err(|_| format!("'{s}': expected x,y,w,h"))?;
    match v[..] {
        [x, y, w, h] if w > 0 && h > 0 => Ok([x, y, w, h]),
        _ => Err(format!("'{s}': expected four numbers x,y,w,h with w, h > 0")),
    }
}

#[derive(clap::Args, Debug)]
pub struct Args {
    /// halfplane, checkerboard, spheres, or a scene file (.toml).
    pub scene: String,
    /// The image: .png (8-bit sRGB) or .exr (linear float).
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub image: ImageArgs,
    /// A generator (grid, jittered, ...), best (best of --candidates jittered sets), optimised,
    /// atlas (the atlas's best known set of --spp points), or a file of samples (a path;
    /// file:PATH if the path is also a pattern's name).
    #[arg(long, value_parser = parse_pattern, default_value = "jittered")]
    pub pattern: PatternArg,
    /// How each pixel's samples are chosen.
    #[arg(long, value_enum, default_value_t = PerPixelArg::Same)]
    pub per_pixel: PerPixelArg,
    #[command(flatten)]
    pub seed: SeedArg,
    /// Exact evaluations for best and optimised patterns (at least 1).
    #[arg(long, default_value_t = 2048)]
    pub candidates: usize,
    /// The half-plane scene's edge a,b,c: white where a·x + b·y ≤ c, in pixels (halfplane only;
    /// default: 10° from vertical through the centre).
    #[arg(long, value_parser = parse_edge, allow_hyphen_values = true)]
    pub edge: Option<Edge>,
    /// Enlarge the crop by this factor, 1 to 64 (nearest neighbour).
    #[arg(long, default_value_t = 1)]
    pub zoom: usize,
    /// Write only the rectangle x,y,w,h of the image (with --zoom).
    #[arg(long, value_parser = parse_crop)]
    pub crop: Option<[usize; 4]>,
    /// Print a JSON object: rays, time, the pattern's exact discrepancy (computed only here: for
    /// thousands of samples per pixel it takes longer than the rays) and, for flat scenes under an
    /// orthographic camera, the error against the analytic reference.
    #[arg(long)]
    pub json: bool,
}

/// Encodes by the extension: PNG or EXR.
pub fn encode(path: &Path, image: &Image) -> Result<Vec<u8>> {
    match path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase()).as_deref() {
        Some("png") => Ok(image.to_png()),
        Some("exr") => Ok(image.to_exr()),
        _ => Err(input(format!("{}: the image's name must end in .png or .exr", path.display()))),
    }
}

/// The samples per pixel: as given, or a pattern file's number of points, or 16.
fn samples_per_pixel(args: &Args, spec: &PatternSpec) -> usize {
    match (args.image.spp, spec) {
        (Some(spp), _) => spp,
        (None, PatternSpec::Given { points, .. }) => points.len(),
        (None, _) => ImageArgs::DEFAULT_SPP,
    }
}

pub fn run(args: &Args) -> Result<()> {
    let (width, height) = (args.image.width, args.image.height);
    let spec = pattern_spec(&args.pattern)?;
    let spp = samples_per_pixel(args, &spec);
    jaggies_render::render::check_size(width, height, spp)?;
    if args.zoom == 0 || args.zoom > 64 {
        return Err(input("--zoom: 1 to 64"));
    }
    if args.edge.is_some() && args.scene != "halfplane" {
        return Err(input(format!("--edge: only the halfplane scene has an edge ({} has none)", args.scene)));
    }
    if let Some([x, y, w, h]) = args.crop {
        if x >= width || y >= height {
            return Err(input(format!("--crop {x},{y},{w},{h}: starts outside the {width}x{height} image")));
        }
    }
    // Check the output before any work.
    encode(&args.out, &Image::new(1, 1))?;
    let out = OutputFile::prepare(&args.out)?;
    let scene = load_scene(&args.scene, width, height, args.edge)?;
    let sampling = Sampling {
        pattern: spec,
        per_pixel: PerPixel::from(args.per_pixel),
        spp,
        seed: args.seed.seed,
        candidates: args.candidates,
    };
    let bar = progress::bar(sampling.units().max(1), "choosing the pattern");
    let resolved = sampling.resolve(&bar)?;
    bar.finish_and_clear();
    let settings = Settings { width, height, patterns: resolved.patterns.clone(), threads: None };
    let bar = progress::bar(height as u64, &format!("rendering {}", args.scene));
    let start = Instant::now();
    let image = render(&scene, &settings, &bar)?;
    let seconds = start.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let rays = (width * height * spp) as u64;
    let cropped = match args.crop {
        Some([x, y, w, h]) => image.crop_zoom(x, y, w, h, args.zoom),
        None if args.zoom > 1 => image.crop_zoom(0, 0, width, height, args.zoom),
        None => image.clone(),
    };
    out.write(&encode(&args.out, &cropped)?)?;
    let reference = analytic(&scene, width, height).map(|r| errors(&image, &r));
    if args.json {
        let bar = progress::bar(resolved.sets_to_evaluate() as u64, "the pattern's exact discrepancy");
        let discrepancy = resolved.discrepancy(&bar)?;
        bar.finish_and_clear();
        print_json(&json!({
            "scene": args.scene, "width": width, "height": height, "spp": spp,
            "pattern": resolved.label, "discrepancy": discrepancy,
            "rays": rays, "seconds": seconds, "rays_per_second": rays as f64 / seconds,
            "analytic_error": reference.map(|e| json!({ "rmse": e.rmse, "max": e.max })),
        }))
    } else {
        println(&format!("{rays} rays in {seconds:.3} s: {:.2} million rays per second", rays as f64 / seconds / 1e6))?;
        if let Some(e) = reference {
            println(&format!("against the analytic reference: RMSE {:.5}, max {:.5}", e.rmse, e.max))?;
        }
        Ok(())
    }
}
