//! `jaggies render`: render a scene with any sample pattern.

use crate::args::{parse_kind, SeedArg};
use crate::error::{input, Result};
use crate::input::read_sample_set;
use crate::output::{print_json, println, OutputFile};
use crate::progress;
use jaggies::discrepancy::angular;
use jaggies::predicates::Point;
use jaggies::sampling::{generate, Kind};
use jaggies::search::{best_of, optimize};
use jaggies::SampleSet;
use jaggies_render::image::Image;
use jaggies_render::reference::{analytic, errors};
use jaggies_render::render::{render, PixelPatterns, Settings};
use jaggies_render::scene::{Edge, Scene};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// How each pixel's samples are chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum PerPixel {
    /// The same set in every pixel (shows the pattern's structured error).
    Same,
    /// A pool of sets, assigned by a hash of the pixel.
    Pool,
    /// Re-randomised per pixel: a fresh set of a generator, or a symmetry of a fixed set.
    Scramble,
}

/// Which samples: a generator, the best of K, an optimised set, or a file.
#[derive(Clone, Debug, PartialEq)]
pub enum PatternSpec {
    Kind(Kind),
    Best,
    Optimised,
    File(PathBuf),
}

/// A pattern: a generator's name, `best`, `optimised`, or otherwise a file of samples (`file:` may
/// prefix a path that is also a pattern's name).
pub fn parse_pattern(s: &str) -> std::result::Result<PatternSpec, String> {
    match s {
        "best" => Ok(PatternSpec::Best),
        "optimised" | "optimized" => Ok(PatternSpec::Optimised),
        _ => {
            if let Some(path) = s.strip_prefix("file:") {
                return Ok(PatternSpec::File(PathBuf::from(path)));
            }
            match parse_kind(s) {
                Ok(kind) => Ok(PatternSpec::Kind(kind)),
                Err(_) if s.is_empty() => Err("a pattern: a generator, best, optimised or a file".into()),
                Err(_) => Ok(PatternSpec::File(PathBuf::from(s))),
            }
        }
    }
}

/// A resolved pattern: the per-pixel samples, what to call them, and the sets whose exact
/// discrepancy describes them (one set, a pool, or 64 pixels' sets when re-randomised).
pub struct Resolved {
    pub patterns: PixelPatterns,
    pub label: String,
    sets: Vec<Vec<Point>>,
}

impl Resolved {
    /// The mean exact discrepancy of the sets (computed when asked: for thousands of samples per
    /// pixel it takes longer than the rays).
    pub fn discrepancy(&self, progress: &dyn Fn(usize)) -> f64 {
        self.sets
            .iter()
            .map(|set| {
                let d = angular::discrepancy(&SampleSet::new(set.clone()).expect("generated sets are valid")).value;
                progress(1);
                d
            })
            .sum::<f64>()
            / self.sets.len() as f64
    }

    /// How many sets [`Resolved::discrepancy`] evaluates.
    pub fn sets_to_evaluate(&self) -> usize {
        self.sets.len()
    }
}

/// Sets in a pool.
pub const POOL: usize = 16;

/// The fixed set of a non-generator spec (best of K, optimised, a file) for seed `seed`.
fn fixed_set(spec: &PatternSpec, spp: usize, seed: u64, candidates: usize) -> Result<Vec<Point>> {
    let quiet = |_: usize| {};
    match spec {
        PatternSpec::Best => Ok(best_of(Kind::Jittered, spp, candidates, seed, &quiet).points),
        PatternSpec::Optimised => Ok(optimize(&generate(Kind::Jittered, spp, seed), candidates, seed, &quiet).points),
        PatternSpec::File(path) => {
            let set = read_sample_set(Some(path))?;
            if set.len() != spp {
                return Err(input(format!("{}: {} points, but --spp is {spp}", path.display(), set.len())));
            }
            Ok(set.into_points())
        }
        PatternSpec::Kind(kind) => Ok(generate(*kind, spp, seed)),
    }
}

/// Resolves a pattern and a per-pixel mode into samples. Best and optimised sets cost `candidates`
/// exact evaluations each (a pool of them, `POOL` times that).
pub fn resolve(spec: &PatternSpec, mode: PerPixel, spp: usize, seed: u64, candidates: usize) -> Result<Resolved> {
    if matches!(spec, PatternSpec::Best | PatternSpec::Optimised) && candidates == 0 {
        return Err(input("--candidates: best and optimised patterns need at least one exact evaluation"));
    }
    let name = match spec {
        PatternSpec::Kind(k) => k.name().to_string(),
        PatternSpec::Best => format!("best of {candidates} jittered"),
        PatternSpec::Optimised => format!("optimised ({candidates} evaluations)"),
        PatternSpec::File(p) => p.display().to_string(),
    };
    let (patterns, sets, suffix) = match mode {
        PerPixel::Same => {
            let set = fixed_set(spec, spp, seed, candidates)?;
            (PixelPatterns::Same(set.clone()), vec![set], "")
        }
        PerPixel::Pool => {
            if matches!(spec, PatternSpec::File(_)) {
                return Err(input("--per-pixel pool needs a generator, best or optimised: one file is one set"));
            }
            let sets: Vec<Vec<Point>> = (0..POOL as u64)
                .map(|k| fixed_set(spec, spp, seed.wrapping_add(k), candidates))
                .collect::<Result<_>>()?;
            (PixelPatterns::Pool { sets: sets.clone(), seed }, sets, ", pool per pixel")
        }
        PerPixel::Scramble => match spec {
            PatternSpec::Kind(kind) => {
                let p = PixelPatterns::Regenerate { kind: *kind, n: spp, seed };
                // The discrepancy varies per pixel: 64 pixels' sets describe it.
                let sets = (0..64)
                    .map(|k| {
                        let mut sample = Vec::new();
                        p.samples(k * 7 % 61, k * 13 % 59, &mut sample);
                        sample
                    })
                    .collect();
                (p, sets, ", re-randomised per pixel")
            }
            _ => {
                let set = fixed_set(spec, spp, seed, candidates)?;
                (PixelPatterns::Symmetries { set: set.clone(), seed }, vec![set], ", a symmetry per pixel")
            }
        },
    };
    Ok(Resolved { patterns, label: format!("{name}{suffix}"), sets })
}

/// The scene named (`halfplane`, `checkerboard`, `spheres`) or read from a TOML file.
pub fn load_scene(name: &str, width: usize, height: usize, edge: Option<Edge>) -> Result<Scene> {
    match name {
        "halfplane" => Ok(Scene::halfplane(edge.unwrap_or_else(|| Edge::default_for(width, height)))),
        "checkerboard" => Ok(Scene::checkerboard()),
        "spheres" => Ok(Scene::spheres()),
        path => {
            let text = std::fs::read_to_string(path).map_err(|e| {
                input(format!("{path}: cannot read ({e}); scenes are halfplane, checkerboard, spheres or a .toml file"))
            })?;
            Scene::from_toml(&text).map_err(|e| input(format!("{path}: {e}")))
        }
    }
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
    pub size: ImageArgs,
    /// Samples per pixel, 1 to 65536 (default: 16, or the number of points of a pattern file).
    #[arg(long)]
    pub spp: Option<usize>,
    /// A generator (grid, jittered, ...), best (best of --candidates jittered sets), optimised, or
    /// a file of samples (a path; file:PATH if the path is also a pattern's name).
    #[arg(long, value_parser = parse_pattern, default_value = "jittered")]
    pub pattern: PatternSpec,
    #[arg(long, value_enum, default_value_t = PerPixel::Same)]
    pub per_pixel: PerPixel,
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

/// The image size, shared by render and demo.
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct ImageArgs {
    /// Image width in pixels, 1 to 16384.
    #[arg(long, default_value_t = 320)]
    pub width: usize,
    /// Image height in pixels, 1 to 16384.
    #[arg(long, default_value_t = 240)]
    pub height: usize,
}

/// Encodes by the extension: PNG or EXR.
pub fn encode(path: &Path, image: &Image) -> Result<Vec<u8>> {
    match path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase()).as_deref() {
        Some("png") => Ok(image.to_png()),
        Some("exr") => Ok(image.to_exr()),
        _ => Err(input(format!("{}: the image's name must end in .png or .exr", path.display()))),
    }
}

pub fn check_size(width: usize, height: usize, spp: usize) -> Result<()> {
    if width == 0 || height == 0 || width > 16384 || height > 16384 {
        return Err(input("--width and --height: 1 to 16384 pixels"));
    }
    if spp == 0 || spp > 1 << 16 {
        return Err(input("--spp: 1 to 65536 samples per pixel"));
    }
    Ok(())
}

/// The samples per pixel: as given, or a pattern file's number of points, or 16.
fn samples_per_pixel(args: &Args) -> Result<usize> {
    match (args.spp, &args.pattern) {
        (Some(spp), _) => Ok(spp),
        (None, PatternSpec::File(path)) => Ok(read_sample_set(Some(path))?.len()),
        (None, _) => Ok(16),
    }
}

pub fn run(args: &Args) -> Result<()> {
    let (width, height) = (args.size.width, args.size.height);
    let spp = samples_per_pixel(args)?;
    check_size(width, height, spp)?;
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
    let resolved = resolve(&args.pattern, args.per_pixel, spp, args.seed.seed, args.candidates)?;
    let settings = Settings { width, height, patterns: resolved.patterns.clone() };
    let bar = progress::bar(height as u64, &format!("rendering {}", args.scene));
    let start = Instant::now();
    let image = render(&scene, &settings, &|rows| bar.inc(rows as u64));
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
        let discrepancy = resolved.discrepancy(&|k| bar.inc(k as u64));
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
