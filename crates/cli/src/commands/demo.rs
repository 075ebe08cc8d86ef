//! `jaggies demo`: the main job. Renders the three built-in scenes with regular, random, jittered,
//! best-of-K and optimised patterns, measures each image's error, and writes the images, enlarged
//! crops, a labelled comparison and a report.

use crate::commands::render::{resolve, PatternSpec, PerPixel, Resolved};
use crate::error::{input, Result};
use crate::output::{println, write_new, OutputDirectory};
use crate::progress;
use jaggies::sampling::Kind;
use jaggies::text::{format_short, format_significant};
use jaggies_raster::{Canvas, Rgb};
use jaggies_render::image::Image;
use jaggies_render::reference::{analytic, edge_profile, errors, EdgeProfile, Errors};
use jaggies_render::render::{render, PixelPatterns, Settings};
use jaggies_render::scene::{Edge, Scene};
use serde_json::json;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Directory for the images and the report.
    #[arg(long, default_value = "demo")]
    pub out: PathBuf,
    #[arg(long, default_value_t = 320)]
    pub width: usize,
    #[arg(long, default_value_t = 240)]
    pub height: usize,
    /// Samples per pixel of the compared patterns.
    #[arg(long, default_value_t = 16)]
    pub spp: usize,
    /// Exact evaluations for the best-of-K and optimised patterns.
    #[arg(long, default_value_t = 4096)]
    pub candidates: usize,
    /// Samples per pixel of the high-sample references (Owen-scrambled Sobol', fresh per pixel).
    #[arg(long, default_value_t = 256)]
    pub reference_spp: usize,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}

struct Entry {
    slug: &'static str,
    spec: PatternSpec,
    mode: PerPixel,
}

fn entries() -> Vec<Entry> {
    let e = |slug, spec, mode| Entry { slug, spec, mode };
    vec![
        e("grid", PatternSpec::Kind(Kind::Grid), PerPixel::Same),
        e("random", PatternSpec::Kind(Kind::Random), PerPixel::Same),
        e("jittered", PatternSpec::Kind(Kind::Jittered), PerPixel::Same),
        e("best", PatternSpec::Best, PerPixel::Same),
        e("optimised", PatternSpec::Optimised, PerPixel::Same),
        e("random-per-pixel", PatternSpec::Kind(Kind::Random), PerPixel::Scramble),
        e("jittered-per-pixel", PatternSpec::Kind(Kind::Jittered), PerPixel::Scramble),
        e("best-pool", PatternSpec::Best, PerPixel::Pool),
        e("optimised-pool", PatternSpec::Optimised, PerPixel::Pool),
    ]
}

struct Result1 {
    slug: &'static str,
    label: String,
    discrepancy: f64,
    errors: Errors,
    edge: Option<EdgeProfile>,
    crop: Image,
}

/// The crop window of each scene (fractions of the image), where its edges are.
fn crop_window(scene: &str, width: usize, height: usize) -> (usize, usize, usize, usize) {
    let (fx, fy) = match scene {
        "halfplane" | "halfplane-45" => (0.44, 0.42),
        // Mid-distance squares, where the moiré starts; and the blue sphere's silhouette against the
        // red one and the floor.
        "checkerboard" => (0.40, 0.42),
        _ => (0.42, 0.52),
    };
    let (w, h) = ((width / 8).max(8), (height / 8).max(6));
    (((fx * width as f64) as usize).min(width - w), ((fy * height as f64) as usize).min(height - h), w, h)
}

pub fn run(args: &Args) -> Result<()> {
    if args.width < 16 || args.height < 16 || args.width > 8192 || args.height > 8192 {
        return Err(input("--width and --height: 16 to 8192 pixels"));
    }
    if args.spp == 0 || args.reference_spp == 0 || args.candidates == 0 {
        return Err(input("--spp, --reference-spp and --candidates must be positive"));
    }
    let started = Instant::now();
    // Written into a temporary directory, moved into place at the end: an interrupted demo leaves
    // nothing behind.
    let output = OutputDirectory::prepare(&args.out)?;
    let root = output.work().to_path_buf();
    let (w, h) = (args.width, args.height);
    // The 45° edge x + y = (w + h)/2 passes, in the pixels where i + j = (w + h)/2 − 1, exactly
    // through the anti-diagonal of a centred square grid: the grid's worst case, 1/(2√n).
    let diagonal = Edge { a: 1.0, b: 1.0, c: ((w + h) / 2) as f64 };
    let scenes: [(&str, Scene, Option<Edge>); 4] = [
        ("halfplane", Scene::halfplane(Edge::default_for(w, h)), Some(Edge::default_for(w, h))),
        ("halfplane-45", Scene::halfplane(diagonal), Some(diagonal)),
        ("checkerboard", Scene::checkerboard(), None),
        ("spheres", Scene::spheres(), None),
    ];
    let list = entries();
    let bar = progress::bar((scenes.len() * (list.len() + 1) * h) as u64, "demo");
    bar.set_message("choosing patterns");
    let resolved: Vec<Resolved> =
        list.iter().map(|e| resolve(&e.spec, e.mode, args.spp, args.seed, args.candidates)).collect::<Result<_>>()?;
    bar.set_message("the patterns' exact discrepancies");
    let discrepancies: Vec<f64> = resolved.iter().map(|r| r.discrepancy(&|_| ())).collect();
    let mut report = Vec::new();
    for (name, scene, edge) in &scenes {
        bar.set_message(format!("{name}: reference"));
        let reference = match analytic(scene, w, h) {
            Some(image) => {
                bar.inc(h as u64);
                image
            }
            None => {
                let settings = Settings {
                    width: w,
                    height: h,
                    patterns: PixelPatterns::Regenerate {
                        kind: Kind::Sobol,
                        n: args.reference_spp,
                        seed: args.seed ^ 0xbeef,
                    },
                };
                render(scene, &settings, &|r| bar.inc(r as u64))
            }
        };
        let directory = root.join(name);
        std::fs::create_dir_all(&directory)
            .map_err(|e| input(format!("{}: cannot create: {e}", directory.display())))?;
        write_new(&directory.join("reference.png"), &reference.to_png())?;
        let (cx, cy, cw, ch) = crop_window(name, w, h);
        write_new(&directory.join("reference-crop4x.png"), &reference.crop_zoom(cx, cy, cw, ch, 4).to_png())?;
        let mut results = Vec::new();
        for ((entry, r), &discrepancy) in list.iter().zip(&resolved).zip(&discrepancies) {
            bar.set_message(format!("{name}: {}", entry.slug));
            let settings = Settings { width: w, height: h, patterns: r.patterns.clone() };
            let image = render(scene, &settings, &|rows| bar.inc(rows as u64));
            write_new(&directory.join(format!("{}.png", entry.slug)), &image.to_png())?;
            let crop = image.crop_zoom(cx, cy, cw, ch, 4);
            write_new(&directory.join(format!("{}-crop4x.png", entry.slug)), &crop.to_png())?;
            let edge_stats = edge.map(|e| edge_profile(&image, &reference, e.a, e.b));
            results.push(Result1 {
                slug: entry.slug,
                label: r.label.clone(),
                discrepancy,
                errors: errors(&image, &reference),
                edge: edge_stats,
                crop,
            });
        }
        report.push((*name, scene.camera.clone(), results, reference.crop_zoom(cx, cy, cw, ch, 4)));
    }
    bar.finish_and_clear();

    // The comparison image: a row per scene, the reference and then a column per pattern. Columns
    // are as wide as their labels need (at small widths the crops are narrower than the labels).
    let label = |r: &Result1| format!("D={} e={}", format_short(r.discrepancy, 3), format_short(r.errors.max, 3));
    let (crop_w, cell_h) = (report[0].3.width, report[0].3.height);
    let widest = report
        .iter()
        .flat_map(|(_, _, results, _)| {
            results.iter().flat_map(|r| [Canvas::text_width(r.slug, 1), Canvas::text_width(&label(r), 1)])
        })
        .max()
        .unwrap_or(0);
    let cell_w = crop_w.max(widest + 4);
    let (label_h, gap, left) = (34usize, 6usize, 110usize);
    let columns = list.len() + 1;
    let title = format!(
        "{} samples per pixel, 4x crops; D = exact half-plane discrepancy of the pattern, e = max error",
        args.spp
    );
    let width = (left + columns * (cell_w + gap)).max(Canvas::text_width(&title, 1) + 12);
    let mut canvas = Canvas::new(width, 30 + report.len() * (cell_h + label_h + gap), Rgb::WHITE);
    canvas.text(6, 8, 1, Rgb::BLACK, &title);
    for (row, (name, _, results, reference_crop)) in report.iter().enumerate() {
        let y = 30 + row * (cell_h + label_h + gap);
        canvas.text(6, (y + cell_h / 2) as i64, 1, Rgb::BLACK, name);
        canvas.blit(&reference_crop.to_canvas(), left, y);
        canvas.text(left as i64, (y + cell_h + 6) as i64, 1, Rgb::BLACK, "reference");
        for (k, r) in results.iter().enumerate() {
            let x = left + (k + 1) * (cell_w + gap);
            canvas.blit(&r.crop.to_canvas(), x, y);
            canvas.text(x as i64, (y + cell_h + 6) as i64, 1, Rgb::BLACK, r.slug);
            canvas.text(x as i64, (y + cell_h + 18) as i64, 1, Rgb::GREY, &label(r));
        }
    }
    write_new(&root.join("comparison.png"), &canvas.to_png())?;

    // The report.
    let seconds = started.elapsed().as_secs_f64();
    let mut md = String::new();
    let _ = writeln!(md, "# Jaggies demo\n");
    let _ = writeln!(
        md,
        "Generated by `jaggies demo --out {} --width {w} --height {h} --spp {} --candidates {} --reference-spp {} --seed {}` in {seconds:.1} s. \
         Every image uses {} samples per pixel. *D* is the exact half-plane discrepancy of the pattern \
         (for patterns that change per pixel, the mean over a pool or over 64 pixels' sets). Errors are \
         of linear values in [0, 1], over all pixels and channels.\n",
        args.out.display(), args.spp, args.candidates, args.reference_spp, args.seed, args.spp
    );
    let _ = writeln!(md, "![comparison](comparison.png)\n");
    let mut json_scenes = Vec::new();
    for (name, _, results, _) in &report {
        let analytic_reference = name.starts_with("halfplane");
        let _ = writeln!(md, "## {name}\n");
        let _ = writeln!(
            md,
            "Reference: {}. Images in `{name}/`.\n",
            if analytic_reference {
                "the exact coverage of every pixel (analytic)".to_string()
            } else {
                format!("{} Owen-scrambled Sobol' samples per pixel, fresh in every pixel", args.reference_spp)
            }
        );
        if analytic_reference {
            let _ = writeln!(md, "| pattern | D | RMSE | max error | max error ≤ D | edge lag-1 correlation | strongest frequency | spectral flatness |");
            let _ = writeln!(md, "|---|---:|---:|---:|:---:|---:|---:|---:|");
        } else {
            let _ = writeln!(md, "| pattern | D | RMSE | max error |");
            let _ = writeln!(md, "|---|---:|---:|---:|");
        }
        let mut json_rows = Vec::new();
        for r in results {
            let (d, e) = (format_significant(r.discrepancy, 4), r.errors);
            if let Some(p) = &r.edge {
                let per_pixel_same = matches!(r.slug, "grid" | "random" | "jittered" | "best" | "optimised");
                let bound = if per_pixel_same {
                    if e.max <= r.discrepancy + 1e-6 {
                        "yes"
                    } else {
                        "**no**"
                    }
                } else {
                    "n/a"
                };
                let (rmse, max) = (format_significant(e.rmse, 3), format_significant(e.max, 3));
                if p.constant {
                    let _ = writeln!(
                        md,
                        "| {} | {d} | {rmse} | {max} | {bound} | the same error in every edge pixel | | |",
                        r.label
                    );
                } else {
                    let _ = writeln!(
                        md,
                        "| {} | {d} | {rmse} | {max} | {bound} | {:.3} | {:.1}% at {:.4}/px | {:.2} |",
                        r.label,
                        p.lag1_correlation,
                        100.0 * p.spectral_peak_share,
                        p.spectral_peak_frequency,
                        p.flatness
                    );
                }
            } else {
                let _ = writeln!(
                    md,
                    "| {} | {d} | {} | {} |",
                    r.label,
                    format_significant(e.rmse, 3),
                    format_significant(e.max, 3)
                );
            }
            json_rows.push(json!({
                "pattern": r.slug, "label": r.label, "discrepancy": r.discrepancy,
                "rmse": e.rmse, "max_error": e.max,
                "edge": r.edge.as_ref().map(|p| json!({
                    "pixels": p.errors.len(), "lag1_correlation": p.lag1_correlation,
                    "spectral_peak_share": p.spectral_peak_share, "spectral_peak_frequency": p.spectral_peak_frequency,
                    "top5_share": p.top5_share, "flatness": p.flatness, "constant": p.constant,
                })),
            }));
        }
        md.push('\n');
        json_scenes.push(json!({ "scene": name, "analytic_reference": analytic_reference, "patterns": json_rows }));
    }
    let find = |scene: &str, slug: &str| -> Option<&Result1> {
        report.iter().find(|(n, ..)| *n == scene).and_then(|(_, _, rs, _)| rs.iter().find(|r| r.slug == slug))
    };
    if let (Some(grid), Some(random), Some(best), Some(optimised), Some(pool), Some(diagonal_grid)) = (
        find("halfplane", "grid"),
        find("halfplane", "random"),
        find("halfplane", "best"),
        find("halfplane", "optimised"),
        find("halfplane", "optimised-pool"),
        find("halfplane-45", "grid"),
    ) {
        let fixed: Vec<&Result1> =
            ["grid", "random", "jittered", "best", "optimised"].iter().filter_map(|s| find("halfplane", s)).collect();
        let flatness = |r: &Result1| r.edge.as_ref().map_or(0.0, |p| p.flatness);
        let lag1 = |r: &Result1| r.edge.as_ref().map_or(0.0, |p| p.lag1_correlation);
        let (flat_lo, flat_hi) = fixed
            .iter()
            .map(|r| flatness(r))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), f| (a.min(f), b.max(f)));
        let grid_bound = 1.0 / (2.0 * (args.spp as f64).sqrt());
        let _ = writeln!(md, "## Reading the half-plane results\n");
        let _ = writeln!(
            md,
            "- **Discrepancy bounds the error.** With the same pattern in every pixel, a pixel the edge cuts holds the \
             fraction of the pattern in one closed half-plane of the pixel, so its error is at most the pattern's \
             discrepancy *D* (column *max error ≤ D*; tested for 24 patterns on 72 random edges, every pixel, \
             in `crates/render/tests`).\n\
             - **Choosing by discrepancy pays.** Best-of-{} and optimised against random: max error {} and {} against {}, \
             RMSE {} and {} against {}.\n\
             - **Where the grid stands.** On this edge (10° from vertical) the regular grid has the smallest max error, {}, \
             well below its discrepancy 1/(2√n) = {}: its worst half-planes lie along its rows, columns and diagonals. \
             On the 45° edge (`halfplane-45`), which cuts every pixel through the grid's anti-diagonal, its error is {} \
             in every edge pixel: there the same cut repeats exactly, and every fixed pattern makes one error all along. \
             Its error alternates from pixel to pixel along the edge: lag-1 correlation {:.2} (optimised: {:.2}).\n\
             - **Every fixed pattern repeats.** With the same set in every pixel the error depends only on where the \
             edge cuts the pixel, which drifts steadily along the edge: the errors are a few frequencies (spectral \
             flatness {:.2} to {:.2} for the grid, random, jittered, best and optimised sets; white noise is 0.56). That \
             repetition is what the eye sees as jaggies. Varying the set from pixel to pixel turns it into noise: the \
             pool of optimised sets has flatness {:.2} with max error {} (its sets' mean D is {}).\n",
            args.candidates,
            format_significant(best.errors.max, 3),
            format_significant(optimised.errors.max, 3),
            format_significant(random.errors.max, 3),
            format_significant(best.errors.rmse, 3),
            format_significant(optimised.errors.rmse, 3),
            format_significant(random.errors.rmse, 3),
            format_significant(grid.errors.max, 3),
            format_significant(grid_bound, 3),
            format_significant(diagonal_grid.errors.max, 3),
            lag1(grid),
            lag1(optimised),
            flat_lo,
            flat_hi,
            flatness(pool),
            format_significant(pool.errors.max, 3),
            format_significant(pool.discrepancy, 3),
        );
    }
    let document = json!({
        "width": w, "height": h, "spp": args.spp, "candidates": args.candidates,
        "reference_spp": args.reference_spp, "seed": args.seed, "seconds": seconds, "scenes": json_scenes,
    });
    write_new(&root.join("report.md"), md.as_bytes())?;
    write_new(&root.join("report.json"), serde_json::to_string_pretty(&document).expect("JSON").as_bytes())?;
    output.finish()?;
    println(&format!(
        "{}/report.md, report.json, comparison.png and the images of each scene, in {seconds:.1} s",
        args.out.display()
    ))?;
    Ok(())
}
