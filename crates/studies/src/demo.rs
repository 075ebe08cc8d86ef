//! The demo: the built-in scenes rendered with regular, random, jittered, best-of-K and optimised
//! patterns, each image's error against a reference, and the report that reads them.
//!
//! [`Demo::run`] returns a [`Report`]: every image and its 4× crop, the errors, the structure of the
//! error along the edges, and the comparison picture; [`Report::markdown`] and [`Report::json`]
//! write it up. Every claim in the write-up is computed from the report's own numbers.

use crate::figures::canvas::{Canvas, Rgb};
use crate::patterns::{PatternSpec, PerPixel, Resolved, Sampling};
use jaggies::progress::Progress;
use jaggies::sampling::Kind;
use jaggies::text::{format_short, format_significant};
use jaggies::Error;
use jaggies_render::image::Image;
use jaggies_render::reference::{analytic, edge_profile, errors, EdgeProfile, Errors};
use jaggies_render::render::{render, PixelPatterns, Settings};
use jaggies_render::scene::{Edge, Scene};
use serde_json::json;
use std::fmt::Write as _;

/// The demo's settings.
///
/// ```
/// use jaggies_studies::demo::Demo;
///
/// let demo = Demo { width: 32, height: 16, spp: 4, candidates: 8, reference_spp: 16, ..Demo::default() };
/// let report = demo.run(&jaggies::Quiet).unwrap();
/// assert_eq!(report.scenes.len(), 4);
/// let (name, png) = &report.files()[0];
/// assert!(name.ends_with(".png") && png.starts_with(b"\x89PNG"));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Demo {
    /// Image width in pixels (16 to 8192).
    pub width: usize,
    /// Image height in pixels (16 to 8192).
    pub height: usize,
    /// Samples per pixel of the compared patterns.
    pub spp: usize,
    /// Exact evaluations for the best-of-K and optimised patterns.
    pub candidates: usize,
    /// Samples per pixel of the high-sample references (Owen-scrambled Sobol', fresh per pixel).
    pub reference_spp: usize,
    /// Seed of every random choice.
    pub seed: u64,
    /// Threads to run on (`None`: the current rayon pool). The report does not depend on it, but
    /// for its timings.
    pub threads: Option<usize>,
}

impl Default for Demo {
    fn default() -> Demo {
        Demo { width: 320, height: 240, spp: 16, candidates: 4096, reference_spp: 256, seed: 0, threads: None }
    }
}

/// One compared pattern: a short name for files, what it is, how pixels use it.
struct Entry {
    slug: &'static str,
    spec: PatternSpec,
    mode: PerPixel,
}

impl Entry {
    fn sampling(&self, demo: &Demo) -> Sampling {
        Sampling {
            pattern: self.spec.clone(),
            per_pixel: self.mode,
            spp: demo.spp,
            seed: demo.seed,
            candidates: demo.candidates,
        }
    }
}

/// The demo's patterns; the atlas's set and pool when the atlas has both for `spp` samples.
fn entries(spp: usize) -> Vec<Entry> {
    let e = |slug, spec, mode| Entry { slug, spec, mode };
    let mut list = vec![
        e("grid", PatternSpec::Kind(Kind::Grid), PerPixel::Same),
        e("random", PatternSpec::Kind(Kind::Random), PerPixel::Same),
        e("jittered", PatternSpec::Kind(Kind::Jittered), PerPixel::Same),
        e("best", PatternSpec::Best, PerPixel::Same),
        e("optimised", PatternSpec::Optimised, PerPixel::Same),
        e("random-per-pixel", PatternSpec::Kind(Kind::Random), PerPixel::Scramble),
        e("jittered-per-pixel", PatternSpec::Kind(Kind::Jittered), PerPixel::Scramble),
        e("best-pool", PatternSpec::Best, PerPixel::Pool),
        e("optimised-pool", PatternSpec::Optimised, PerPixel::Pool),
        e("sobol-per-pixel", PatternSpec::Kind(Kind::Sobol), PerPixel::Scramble),
    ];
    let measure = jaggies::Measure::HalfPlane;
    if crate::atlas::embedded(measure, spp).is_some() && crate::atlas::embedded_pool(measure, spp).is_some() {
        list.push(e("atlas", PatternSpec::Atlas, PerPixel::Same));
        list.push(e("atlas-pool", PatternSpec::Atlas, PerPixel::Pool));
    }
    list
}

/// The patterns that use the same set in every pixel (whose error is bounded by their D).
const FIXED: [&str; 6] = ["grid", "random", "jittered", "best", "optimised", "atlas"];

/// One pattern in one scene.
pub struct PatternResult {
    /// Short name (file names).
    pub slug: &'static str,
    /// What the pattern is.
    pub label: String,
    /// Its exact discrepancy (the mean over a pool, or over 64 pixels' sets when re-randomised).
    pub discrepancy: f64,
    /// The image's error against the reference.
    pub errors: Errors,
    /// The error along the scene's edge, for the half-plane scenes.
    pub edge: Option<EdgeProfile>,
    /// The image.
    pub image: Image,
    /// Its 4× crop around the scene's edges.
    pub crop: Image,
}

/// One scene of the demo.
pub struct SceneResult {
    /// The scene's name.
    pub name: &'static str,
    /// Whether the reference is the exact coverage (the half-plane scenes) rather than many samples.
    pub analytic_reference: bool,
    /// The reference image and its crop.
    pub reference: Image,
    /// The reference's 4× crop.
    pub reference_crop: Image,
    /// Every pattern's result, in the demo's order.
    pub patterns: Vec<PatternResult>,
}

/// What [`Demo::run`] measured.
pub struct Report {
    /// The settings it ran with.
    pub settings: Demo,
    /// Every scene.
    pub scenes: Vec<SceneResult>,
    /// Seconds it took.
    pub seconds: f64,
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

impl Demo {
    /// The units of work [`Demo::run`] reports: exact evaluations for the patterns, then rows.
    pub fn units(&self) -> u64 {
        let choosing: u64 = entries(self.spp).iter().map(|e| e.sampling(self).units()).sum();
        choosing + 4 * (entries(self.spp).len() as u64 + 1) * self.height as u64
    }

    /// Chooses the patterns, renders the scenes and measures the errors, reporting to `progress`.
    pub fn run(&self, progress: &dyn Progress) -> Result<Report, Error> {
        jaggies::parallel::with_threads(self.threads, || self.run_here(progress))?
    }

    fn run_here(&self, progress: &dyn Progress) -> Result<Report, Error> {
        let invalid = |name, message: &str| Err(Error::InvalidArgument { name, message: message.into() });
        if !(16..=8192).contains(&self.width) || !(16..=8192).contains(&self.height) {
            return invalid("width and height", "16 to 8192 pixels");
        }
        if self.spp == 0 || self.reference_spp == 0 || self.candidates == 0 {
            return invalid("spp, reference_spp and candidates", "must be positive");
        }
        let started = std::time::Instant::now();
        let (w, h) = (self.width, self.height);
        // The 45° edge x + y = (w + h)/2 passes, in the pixels where i + j = (w + h)/2 − 1, exactly
        // through the anti-diagonal of a centred square grid: the grid's worst case, 1/(2√n).
        let diagonal = Edge { a: 1.0, b: 1.0, c: ((w + h) / 2) as f64 };
        let scenes: [(&'static str, Scene, Option<Edge>); 4] = [
            ("halfplane", Scene::halfplane(Edge::default_for(w, h)), Some(Edge::default_for(w, h))),
            ("halfplane-45", Scene::halfplane(diagonal), Some(diagonal)),
            ("checkerboard", Scene::checkerboard(), None),
            ("spheres", Scene::spheres(), None),
        ];
        let list = entries(self.spp);
        let resolved: Vec<Resolved> =
            list.iter().map(|e| e.sampling(self).resolve(progress)).collect::<Result<_, _>>()?;
        let quiet = jaggies::Quiet;
        let discrepancies: Vec<f64> = resolved.iter().map(|r| r.discrepancy(&quiet)).collect::<Result<_, _>>()?;
        let mut results = Vec::new();
        for (name, scene, edge) in scenes {
            let reference = match analytic(&scene, w, h) {
                Some(image) => {
                    if !progress.advance(h as u64) {
                        return Err(Error::Cancelled);
                    }
                    image
                }
                None => {
                    let patterns = PixelPatterns::Regenerate {
                        kind: Kind::Sobol,
                        n: self.reference_spp,
                        seed: self.seed ^ 0xbeef,
                    };
                    render(&scene, &Settings { width: w, height: h, patterns, threads: None }, progress)?
                }
            };
            let (cx, cy, cw, ch) = crop_window(name, w, h);
            let mut patterns = Vec::new();
            for ((entry, r), &discrepancy) in list.iter().zip(&resolved).zip(&discrepancies) {
                let settings = Settings { width: w, height: h, patterns: r.patterns.clone(), threads: None };
                let image = render(&scene, &settings, progress)?;
                patterns.push(PatternResult {
                    slug: entry.slug,
                    label: r.label.clone(),
                    discrepancy,
                    errors: errors(&image, &reference),
                    edge: edge.map(|e| edge_profile(&image, &reference, e.a, e.b)),
                    crop: image.crop_zoom(cx, cy, cw, ch, 4),
                    image,
                });
            }
            let reference_crop = reference.crop_zoom(cx, cy, cw, ch, 4);
            results.push(SceneResult { name, analytic_reference: edge.is_some(), reference, reference_crop, patterns });
        }
        Ok(Report { settings: *self, scenes: results, seconds: started.elapsed().as_secs_f64() })
    }
}

impl Report {
    fn find(&self, scene: &str, slug: &str) -> Option<&PatternResult> {
        self.scenes.iter().find(|s| s.name == scene)?.patterns.iter().find(|p| p.slug == slug)
    }

    /// Every image to write, as `(path relative to the output directory, PNG bytes)`: per scene the
    /// reference, each pattern's image and their 4× crops, and the comparison picture.
    pub fn files(&self) -> Vec<(String, Vec<u8>)> {
        let mut files = Vec::new();
        for s in &self.scenes {
            files.push((format!("{}/reference.png", s.name), s.reference.to_png()));
            files.push((format!("{}/reference-crop4x.png", s.name), s.reference_crop.to_png()));
            for p in &s.patterns {
                files.push((format!("{}/{}.png", s.name, p.slug), p.image.to_png()));
                files.push((format!("{}/{}-crop4x.png", s.name, p.slug), p.crop.to_png()));
            }
        }
        files.push(("comparison.png".into(), self.comparison_png()));
        files
    }

    /// The comparison picture: a row per scene, the reference and then a column per pattern, each a
    /// 4× crop with its D and max error. Columns are as wide as their labels need (at small widths
    /// the crops are narrower than the labels).
    pub fn comparison_png(&self) -> Vec<u8> {
        let label =
            |r: &PatternResult| format!("D={} e={}", format_short(r.discrepancy, 3), format_short(r.errors.max, 3));
        let first = &self.scenes[0];
        let (crop_w, cell_h) = (first.reference_crop.width, first.reference_crop.height);
        let widest = self
            .scenes
            .iter()
            .flat_map(|s| {
                s.patterns.iter().flat_map(|r| [Canvas::text_width(r.slug, 1), Canvas::text_width(&label(r), 1)])
            })
            .max()
            .unwrap_or(0);
        let cell_w = crop_w.max(widest + 4);
        let (label_h, gap, left) = (34usize, 6usize, 110usize);
        let columns = first.patterns.len() + 1;
        let title = format!(
            "{} samples per pixel, 4x crops; D = exact half-plane discrepancy of the pattern, e = max error",
            self.settings.spp
        );
        let width = (left + columns * (cell_w + gap)).max(Canvas::text_width(&title, 1) + 12);
        let mut canvas = Canvas::new(width, 30 + self.scenes.len() * (cell_h + label_h + gap), Rgb::WHITE);
        canvas.text(6, 8, 1, Rgb::BLACK, &title);
        let blit = |canvas: &mut Canvas, image: &Image, x: usize, y: usize| {
            canvas.blit_rgb(image.width, image.height, &image.to_srgb8(), x, y)
        };
        for (row, s) in self.scenes.iter().enumerate() {
            let y = 30 + row * (cell_h + label_h + gap);
            canvas.text(6, (y + cell_h / 2) as i64, 1, Rgb::BLACK, s.name);
            blit(&mut canvas, &s.reference_crop, left, y);
            canvas.text(left as i64, (y + cell_h + 6) as i64, 1, Rgb::BLACK, "reference");
            for (k, r) in s.patterns.iter().enumerate() {
                let x = left + (k + 1) * (cell_w + gap);
                blit(&mut canvas, &r.crop, x, y);
                canvas.text(x as i64, (y + cell_h + 6) as i64, 1, Rgb::BLACK, r.slug);
                canvas.text(x as i64, (y + cell_h + 18) as i64, 1, Rgb::GREY, &label(r));
            }
        }
        canvas.to_png()
    }

    /// The report in Markdown; `command` is how it was made (for the first line).
    pub fn markdown(&self, command: &str) -> String {
        let d = &self.settings;
        let mut md = String::new();
        let _ = writeln!(md, "# Jaggies demo\n");
        let _ = writeln!(
            md,
            "Generated by `{command}` in {:.1} s on {} threads. Every image uses {} samples per pixel. *D* is the \
             exact half-plane discrepancy of the pattern (for patterns that change per pixel, the mean over a pool or \
             over 64 pixels' sets). Errors are of linear values in [0, 1], over all pixels and channels.\n",
            self.seconds,
            rayon::current_num_threads(),
            d.spp
        );
        let _ = writeln!(md, "![comparison](comparison.png)\n");
        for s in &self.scenes {
            let _ = writeln!(md, "## {}\n", s.name);
            let _ = writeln!(
                md,
                "Reference: {}. Images in `{}/`.\n",
                if s.analytic_reference {
                    "the exact coverage of every pixel (analytic)".to_string()
                } else {
                    format!("{} Owen-scrambled Sobol' samples per pixel, fresh in every pixel", d.reference_spp)
                },
                s.name
            );
            if s.analytic_reference {
                let _ = writeln!(md, "| pattern | D | RMSE | max error | max error ≤ D | edge lag-1 correlation | strongest frequency | spectral flatness |");
                let _ = writeln!(md, "|---|---:|---:|---:|:---:|---:|---:|---:|");
            } else {
                let _ = writeln!(md, "| pattern | D | RMSE | max error |");
                let _ = writeln!(md, "|---|---:|---:|---:|");
            }
            for r in &s.patterns {
                let (dv, e) = (format_significant(r.discrepancy, 4), r.errors);
                let (rmse, max) = (format_significant(e.rmse, 3), format_significant(e.max, 3));
                match &r.edge {
                    Some(p) => {
                        let bound = if FIXED.contains(&r.slug) {
                            if e.max <= r.discrepancy + 1e-6 {
                                "yes"
                            } else {
                                "**no**"
                            }
                        } else {
                            "n/a"
                        };
                        if p.constant {
                            let _ = writeln!(
                                md,
                                "| {} | {dv} | {rmse} | {max} | {bound} | the same error in every edge pixel | | |",
                                r.label
                            );
                        } else {
                            let _ = writeln!(
                                md,
                                "| {} | {dv} | {rmse} | {max} | {bound} | {:.3} | {:.1}% at {:.4}/px | {:.2} |",
                                r.label,
                                p.lag1_correlation,
                                100.0 * p.spectral_peak_share,
                                p.spectral_peak_frequency,
                                p.flatness
                            );
                        }
                    }
                    None => {
                        let _ = writeln!(md, "| {} | {dv} | {rmse} | {max} |", r.label);
                    }
                }
            }
            md.push('\n');
        }
        md.push_str(&self.reading());
        md
    }

    /// What the half-plane results say, each statement computed from them.
    fn reading(&self) -> String {
        let (Some(grid), Some(random), Some(best), Some(optimised), Some(pool), Some(diagonal_grid)) = (
            self.find("halfplane", "grid"),
            self.find("halfplane", "random"),
            self.find("halfplane", "best"),
            self.find("halfplane", "optimised"),
            self.find("halfplane", "optimised-pool"),
            self.find("halfplane-45", "grid"),
        ) else {
            return String::new();
        };
        let fixed: Vec<&PatternResult> = FIXED.iter().filter_map(|s| self.find("halfplane", s)).collect();
        let flatness = |r: &PatternResult| r.edge.as_ref().map_or(0.0, |p| p.flatness);
        let lag1 = |r: &PatternResult| r.edge.as_ref().map_or(0.0, |p| p.lag1_correlation);
        let (flat_lo, flat_hi) = fixed
            .iter()
            .map(|r| flatness(r))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), f| (a.min(f), b.max(f)));
        let grid_bound = 1.0 / (2.0 * (self.settings.spp as f64).sqrt());
        let all_bounded = fixed.iter().all(|r| r.errors.max <= r.discrepancy + 1e-6);
        // Which fixed pattern has the smallest max error on this edge: computed, not assumed.
        let smallest = fixed.iter().min_by(|a, b| a.errors.max.total_cmp(&b.errors.max)).expect("the fixed patterns");
        let grid_place = if smallest.slug == "grid" {
            format!("has the smallest max error of the fixed patterns, {}", format_significant(grid.errors.max, 3))
        } else {
            format!(
                "has a max error of {} (the smallest is {}'s, {})",
                format_significant(grid.errors.max, 3),
                smallest.slug,
                format_significant(smallest.errors.max, 3)
            )
        };
        let relation = if grid.errors.max < grid_bound { "well below" } else { "at" };
        let alternation = match lag1(grid) {
            c if c < -0.2 => "alternates from pixel to pixel",
            c if c > 0.2 => "drifts slowly from pixel to pixel",
            _ => "is nearly uncorrelated from pixel to pixel",
        };
        let mut md = String::new();
        let _ = writeln!(md, "## Reading the half-plane results\n");
        let _ = writeln!(
            md,
            "- **Discrepancy bounds the error.** With the same pattern in every pixel, a pixel the edge cuts holds the \
             fraction of the pattern in one closed half-plane of the pixel, so its error is at most the pattern's \
             discrepancy *D* (column *max error ≤ D*: {}; tested for 24 patterns on 72 random edges, every pixel, \
             in `crates/render/tests`).\n\
             - **Choosing by discrepancy pays.** Best-of-{} and optimised against random: max error {} and {} against {}, \
             RMSE {} and {} against {}.\n\
             - **Where the grid stands.** On this edge (10° from vertical) the regular grid {grid_place}, {relation} \
             its discrepancy 1/(2√n) = {}: its worst half-planes lie along its rows, columns and diagonals. \
             On the 45° edge (`halfplane-45`), which cuts every pixel through the grid's anti-diagonal, its error is {} \
             in every edge pixel: there the same cut repeats exactly, and every fixed pattern makes one error all along. \
             Along the 10° edge the grid's error {alternation}: lag-1 correlation {:.2} (optimised: {:.2}).\n\
             - **Every fixed pattern repeats.** With the same set in every pixel the error depends only on where the \
             edge cuts the pixel, which drifts steadily along the edge: the errors are a few frequencies (spectral \
             flatness {:.2} to {:.2} for the grid, random, jittered, best and optimised sets; white noise is 0.56). That \
             repetition is what the eye sees as jaggies. Varying the set from pixel to pixel turns it into noise: the \
             pool of optimised sets has flatness {:.2} with max error {} (its sets' mean D is {}).\n",
            if all_bounded { "yes for every fixed pattern" } else { "**not** for every fixed pattern" },
            self.settings.candidates,
            format_significant(best.errors.max, 3),
            format_significant(optimised.errors.max, 3),
            format_significant(random.errors.max, 3),
            format_significant(best.errors.rmse, 3),
            format_significant(optimised.errors.rmse, 3),
            format_significant(random.errors.rmse, 3),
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
        // The atlas's pool per pixel against the re-randomised patterns, on both edges.
        for scene in ["halfplane", "halfplane-45"] {
            let (Some(atlas_pool), Some(jittered), Some(sobol)) = (
                self.find(scene, "atlas-pool"),
                self.find(scene, "jittered-per-pixel"),
                self.find(scene, "sobol-per-pixel"),
            ) else {
                continue;
            };
            let beats = |a: f64, b: f64, c: f64| if a < b && a < c { "beats both" } else { "does **not** beat both" };
            let _ = writeln!(
                md,
                "- **Near-optimal pools per pixel** (`{scene}`). The atlas's pool of {} sets within 5% of the best \
                 known {}-point set, one per pixel: max error {} against {} (jittered per pixel) and {} (Owen-scrambled \
                 Sobol' per pixel): it {} on max error; RMSE {} against {} and {}: it {} on RMSE.",
                crate::atlas::embedded_pool(jaggies::Measure::HalfPlane, self.settings.spp)
                    .and_then(Result::ok)
                    .map_or(0, |p| p.members.len()),
                self.settings.spp,
                format_significant(atlas_pool.errors.max, 3),
                format_significant(jittered.errors.max, 3),
                format_significant(sobol.errors.max, 3),
                beats(atlas_pool.errors.max, jittered.errors.max, sobol.errors.max),
                format_significant(atlas_pool.errors.rmse, 3),
                format_significant(jittered.errors.rmse, 3),
                format_significant(sobol.errors.rmse, 3),
                beats(atlas_pool.errors.rmse, jittered.errors.rmse, sobol.errors.rmse),
            );
        }
        md
    }

    /// The report as JSON (the numbers of [`Report::markdown`]).
    pub fn json(&self) -> serde_json::Value {
        let d = &self.settings;
        let scenes: Vec<_> = self
            .scenes
            .iter()
            .map(|s| {
                let rows: Vec<_> = s
                    .patterns
                    .iter()
                    .map(|r| {
                        json!({
                            "pattern": r.slug, "label": r.label, "discrepancy": r.discrepancy,
                            "rmse": r.errors.rmse, "max_error": r.errors.max,
                            "edge": r.edge.as_ref().map(|p| json!({
                                "pixels": p.errors.len(), "lag1_correlation": p.lag1_correlation,
                                "spectral_peak_share": p.spectral_peak_share, "spectral_peak_frequency": p.spectral_peak_frequency,
                                "top5_share": p.top5_share, "flatness": p.flatness, "constant": p.constant,
                            })),
                        })
                    })
                    .collect();
                json!({ "scene": s.name, "analytic_reference": s.analytic_reference, "patterns": rows })
            })
            .collect();
        json!({
            "width": d.width, "height": d.height, "spp": d.spp, "candidates": d.candidates,
            "reference_spp": d.reference_spp, "seed": d.seed, "seconds": self.seconds, "scenes": scenes,
        })
    }
}
