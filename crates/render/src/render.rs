//! Rendering: one ray per sample per pixel, linear radiance averaged (a box filter), in parallel
//! over tiles.
//!
//! # Design note
//!
//! *Samples.* Pixel `(i, j)` covers `[i, i+1] × [j, j+1]` in pixel units (`y` down); a sample
//! `(u, v) ∈ [0,1]²` of the pixel's pattern lands at `(i + u, j + v)`, and the pixel's value is the
//! mean radiance of its samples' rays. Which pattern a pixel uses is [`PixelPatterns`]: the same set
//! everywhere (which shows the structure of a pattern's error), a pool of sets picked by a hash of
//! the pixel, or a set re-randomised per pixel.
//!
//! *Shading.* The nearest hit along the ray ([`Scene`]'s objects, linear scan: scenes are small);
//! constant materials give their texture's colour; Lambert materials sum, over the lights that the
//! point sees (a shadow ray each, hard shadows), albedo × intensity × cos θ (÷ distance² for point
//! lights), plus `ambient` × albedo. A ray that hits nothing sees the background. Radiance is linear;
//! encoding to sRGB happens on output ([`crate::image`]).
//!
//! *Parallelism.* Rows of tiles are rendered in parallel; each pixel's samples depend only on the
//! pixel, so the image does not depend on the number of threads.

use crate::image::Image;
use crate::material::{Light, Material};
use crate::math::{Ray, Vec3};
use crate::scene::Scene;
use crate::shape::Hit;
use jaggies::predicates::Point;
use jaggies::progress::Progress;
use jaggies::sampling::rng::hash;
use jaggies::sampling::{check_points, generate_into, Kind};
use jaggies::Error;
use rayon::prelude::*;

/// Which sample set each pixel uses.
#[derive(Clone, Debug)]
pub enum PixelPatterns {
    /// One set for every pixel.
    Same(Vec<Point>),
    /// A pool of sets; pixel `(i, j)` takes set `hash(seed, i, j) mod len`.
    Pool {
        /// The sets, all of the same size.
        sets: Vec<Vec<Point>>,
        /// Seed of the assignment of sets to pixels.
        seed: u64,
    },
    /// A fresh set of `kind` per pixel, from the seed `hash(seed, i, j)`.
    Regenerate {
        /// The generator.
        kind: Kind,
        /// Points per set.
        n: usize,
        /// Seed of the per-pixel seeds.
        seed: u64,
    },
    /// One set, transformed per pixel by one of the 8 symmetries of the square chosen by
    /// `hash(seed, i, j)` (which leaves its discrepancy unchanged, up to the rounding of `1 − x`).
    Symmetries {
        /// The set.
        set: Vec<Point>,
        /// Seed of the choice of symmetry per pixel.
        seed: u64,
    },
}

impl PixelPatterns {
    /// The samples of pixel `(i, j)`, written into `out`.
    pub fn samples(&self, i: usize, j: usize, out: &mut Vec<Point>) {
        out.clear();
        match self {
            PixelPatterns::Same(set) => out.extend_from_slice(set),
            PixelPatterns::Pool { sets, seed } => {
                out.extend_from_slice(&sets[(hash(*seed, &[i as u64, j as u64]) % sets.len() as u64) as usize])
            }
            PixelPatterns::Regenerate { kind, n, seed } => {
                generate_into(*kind, *n, hash(*seed, &[i as u64, j as u64]), out)
                    .expect("the number of samples was checked when rendering began")
            }
            PixelPatterns::Symmetries { set, seed } => {
                let s = hash(*seed, &[i as u64, j as u64]) % 8;
                out.extend(set.iter().map(|&p| symmetry(s, p)));
            }
        }
    }

    /// Samples per pixel.
    pub fn samples_per_pixel(&self) -> usize {
        match self {
            PixelPatterns::Same(set) | PixelPatterns::Symmetries { set, .. } => set.len(),
            PixelPatterns::Pool { sets, .. } => sets[0].len(),
            PixelPatterns::Regenerate { n, .. } => *n,
        }
    }
}

/// Symmetry `s` (0..8) of the square (the library's, [`jaggies::atlas::symmetry`]).
fn symmetry(s: u64, p: Point) -> Point {
    jaggies::atlas::symmetry(s as u8, p)
}

/// The nearest hit of the scene's objects, with the object's index.
#[inline]
fn nearest(scene: &Scene, ray: &Ray, t_max: f64) -> Option<(Hit, usize)> {
    let mut best: Option<(Hit, usize)> = None;
    let mut limit = t_max;
    for (k, object) in scene.objects.iter().enumerate() {
        if let Some(hit) = object.shape.intersect(ray, limit) {
            limit = hit.t;
            best = Some((hit, k));
        }
    }
    best
}

/// Whether anything lies on the ray before `t_max` (a shadow ray).
fn occluded(scene: &Scene, ray: &Ray, t_max: f64) -> bool {
    scene.objects.iter().any(|o| o.shape.intersect(ray, t_max).is_some())
}

/// The linear radiance along a primary ray.
#[inline]
pub fn radiance(scene: &Scene, ray: &Ray) -> Vec3 {
    let Some((hit, k)) = nearest(scene, ray, f64::INFINITY) else {
        return scene.background;
    };
    match &scene.objects[k].material {
        Material::Constant(texture) => texture.at(hit.point),
        Material::Lambert(texture) => {
            let albedo = texture.at(hit.point);
            let mut light = Vec3::ONE * scene.ambient;
            for l in &scene.lights {
                let (direction, distance, intensity) = match *l {
                    Light::Point { position, intensity } => {
                        let d = position - hit.point;
                        let distance = d.length();
                        (d * (1.0 / distance), distance, intensity * (1.0 / (distance * distance)))
                    }
                    Light::Directional { direction, intensity } => (direction, f64::INFINITY, intensity),
                };
                let cosine = hit.normal.dot(direction);
                if cosine <= 0.0 {
                    continue;
                }
                if !occluded(scene, &Ray { origin: hit.point, direction }, distance) {
                    light = light + intensity * cosine;
                }
            }
            albedo.times(light)
        }
    }
}

/// How to render.
#[derive(Clone, Debug)]
pub struct Settings {
    /// Image width in pixels, 1 to [`MAX_SIZE`].
    pub width: usize,
    /// Image height in pixels, 1 to [`MAX_SIZE`].
    pub height: usize,
    /// Which samples each pixel uses.
    pub patterns: PixelPatterns,
    /// Threads to render on (`None`: the current rayon pool). The image does not depend on it.
    pub threads: Option<usize>,
}

/// The largest image side.
pub const MAX_SIZE: usize = 16384;
/// The most samples per pixel.
pub const MAX_SAMPLES_PER_PIXEL: usize = 1 << 16;

impl Settings {
    /// Checks the sizes: each side 1 to [`MAX_SIZE`], 1 to [`MAX_SAMPLES_PER_PIXEL`] samples per
    /// pixel, and every set of the patterns the same size.
    pub fn check(&self) -> Result<(), Error> {
        let spp = self.patterns.samples_per_pixel();
        check_size(self.width, self.height, spp)?;
        if let PixelPatterns::Regenerate { n, .. } = self.patterns {
            check_points(n)?;
        }
        if let PixelPatterns::Pool { sets, .. } = &self.patterns {
            if sets.is_empty() || sets.iter().any(|s| s.len() != spp) {
                return Err(Error::InvalidArgument {
                    name: "patterns",
                    message: "a pool of one or more sets of the same size".into(),
                });
            }
        }
        Ok(())
    }
}

/// Checks an image's size before any work: each side 1 to [`MAX_SIZE`], 1 to
/// [`MAX_SAMPLES_PER_PIXEL`] samples per pixel ([`Error::InvalidArgument`] otherwise).
pub fn check_size(width: usize, height: usize, spp: usize) -> Result<(), Error> {
    let invalid = |name, message: String| Err(Error::InvalidArgument { name, message });
    if !(1..=MAX_SIZE).contains(&width) || !(1..=MAX_SIZE).contains(&height) {
        return invalid("width and height", format!("1 to {MAX_SIZE} pixels"));
    }
    if !(1..=MAX_SAMPLES_PER_PIXEL).contains(&spp) {
        return invalid("spp", format!("1 to {MAX_SAMPLES_PER_PIXEL} samples per pixel"));
    }
    Ok(())
}

/// Rows per parallel task.
const TILE_ROWS: usize = 8;

/// Renders the scene, reporting each finished row to `progress` (from any thread) and stopping when
/// it asks ([`Error::Cancelled`]); [`Error::InvalidArgument`] for settings [`Settings::check`]
/// refuses. The image does not depend on the number of threads.
///
/// ```
/// use jaggies::sampling::{generate, Kind};
/// use jaggies_render::render::{render, PixelPatterns, Settings};
/// use jaggies_render::scene::{Edge, Scene};
///
/// let scene = Scene::halfplane(Edge::default_for(64, 48));
/// let samples = generate(Kind::Jittered, 16, 0).unwrap().into_points();
/// let settings = Settings { width: 64, height: 48, patterns: PixelPatterns::Same(samples), threads: Some(2) };
/// let image = render(&scene, &settings, &jaggies::Quiet).unwrap();
/// assert_eq!(image.pixels.len(), 64 * 48);
/// ```
pub fn render(scene: &Scene, settings: &Settings, progress: &dyn Progress) -> Result<Image, Error> {
    settings.check()?;
    jaggies::parallel::with_threads(settings.threads, || render_checked(scene, settings, progress))?
}

fn render_checked(scene: &Scene, settings: &Settings, progress: &dyn Progress) -> Result<Image, Error> {
    let (width, height) = (settings.width, settings.height);
    let projection = scene.camera.project(width, height);
    let mut image = Image::new(width, height);
    image.pixels.par_chunks_mut(width * TILE_ROWS).enumerate().try_for_each_init(
        Vec::new,
        |samples, (tile, rows)| {
            for (r, row) in rows.chunks_mut(width).enumerate() {
                let j = tile * TILE_ROWS + r;
                for (i, pixel) in row.iter_mut().enumerate() {
                    settings.patterns.samples(i, j, samples);
                    let mut sum = Vec3::ZERO;
                    for s in samples.iter() {
                        let ray = projection.ray(i as f64 + s.x, j as f64 + s.y);
                        sum = sum + radiance(scene, &ray);
                    }
                    let mean = sum * (1.0 / samples.len() as f64);
                    *pixel = [mean.x as f32, mean.y as f32, mean.z as f32];
                }
                if !progress.advance(1) {
                    return Err(Error::Cancelled);
                }
            }
            Ok(())
        },
    )?;
    Ok(image)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn symmetries_keep_points_in_the_pixel_and_are_eight() {
        let p = Point::new(0.0, 0.25);
        let images: std::collections::HashSet<(u64, u64)> =
            (0..8).map(|s| symmetry(s, p)).map(|q| (q.x.to_bits(), q.y.to_bits())).collect();
        assert_eq!(images.len(), 8);
        for s in 0..8 {
            let q = symmetry(s, p);
            assert!((0.0..=1.0).contains(&q.x) && (0.0..=1.0).contains(&q.y));
        }
    }
}
