//! References and image error: the exact coverage of flat-coloured regions under an orthographic
//! camera, error metrics, and the structure of the error along an edge.
//!
//! # Design note
//!
//! *Analytic reference* ([`analytic`]). With an orthographic camera a flat-coloured planar region
//! projects to a region of the image, and a pixel's exact value is the sum over regions of colour ×
//! area(region ∩ pixel square). Regions here are the projections of polygons and triangles with a
//! constant solid colour, and the two sides of a half-plane texture on a plane seen by the pixel
//! camera (the `halfplane` scene). Areas come from clipping (Sutherland–Hodgman against the pixel's
//! square, or against the half-plane) and the shoelace formula (`jaggies::construct::polygon`): floating point, within about
//! `1e-15` of the exact area. Regions must not overlap in the image (their coverages add up); the
//! background fills the rest.
//!
//! *Edge structure* ([`edge_profile`]). A pattern's error in a pixel cut by a straight edge depends
//! only on where the edge cuts the pixel. With the same pattern in every pixel, that position drifts
//! slowly along the edge, so the error repeats from pixel to pixel: a regular pattern's error is a
//! periodic signal along the edge, which the eye reads as jaggies. Taken along the edge in order, the
//! errors' lag-1 correlation and the strongest peak of their spectrum (share of the variance in the
//! largest non-zero frequency) measure that repetition; white noise gives a correlation near 0 and a
//! peak share of a few percent.

use crate::camera::Camera;
use crate::image::Image;
use crate::material::{Material, Texture};
use crate::math::Vec3;
use crate::scene::Scene;
use crate::shape::Shape;
use jaggies::construct::{clip_to_halfplane, polygon_area};
use jaggies::Point;

type Polygon = Vec<Point>;

fn image_point((x, y): (f64, f64)) -> Point {
    Point::new(x, y)
}

fn pixel_square(i: usize, j: usize) -> Polygon {
    let (x, y) = (i as f64, j as f64);
    vec![Point::new(x, y), Point::new(x + 1.0, y), Point::new(x + 1.0, y + 1.0), Point::new(x, y + 1.0)]
}

/// Area of the polygon (image coordinates) inside pixel `(i, j)`.
pub fn polygon_coverage(polygon: &[Point], i: usize, j: usize) -> f64 {
    let (x, y) = (i as f64, j as f64);
    let mut p = polygon.to_vec();
    for (a, b, c) in [(-1.0, 0.0, -x), (1.0, 0.0, x + 1.0), (0.0, -1.0, -y), (0.0, 1.0, y + 1.0)] {
        p = clip_to_halfplane(&p, a, b, c);
        if p.is_empty() {
            return 0.0;
        }
    }
    polygon_area(&p).abs()
}

/// Area of `{a·x + b·y ≤ c}` inside pixel `(i, j)`, computed in the pixel's own coordinates (which
/// keeps the rounding small for large `i`, `j`).
pub fn halfplane_coverage(a: f64, b: f64, c: f64, i: usize, j: usize) -> f64 {
    let local_c = c - a * i as f64 - b * j as f64;
    polygon_area(&clip_to_halfplane(&pixel_square(0, 0), a, b, local_c)).abs()
}

/// A region of the image with one colour.
enum Region {
    Polygon(Polygon, Vec3),
    HalfPlane { a: f64, b: f64, c: f64, inside: Vec3, outside: Vec3 },
}

/// The exact image of a flat scene (see the note), or `None` if the scene is not one: not an
/// orthographic camera, or a lit, textured or curved object.
pub fn analytic(scene: &Scene, width: usize, height: usize) -> Option<Image> {
    if !matches!(scene.camera, Camera::Orthographic { .. } | Camera::Pixels) {
        return None;
    }
    let projection = scene.camera.project(width, height);
    let mut regions = Vec::new();
    for object in &scene.objects {
        let Material::Constant(texture) = &object.material else { return None };
        match (&object.shape, texture) {
            (Shape::Polygon { vertices, .. }, Texture::Solid(colour)) => regions.push(Region::Polygon(
                vertices.iter().map(|&v| image_point(projection.to_image(v))).collect(),
                *colour,
            )),
            (Shape::Triangle { a, b, c }, Texture::Solid(colour)) => regions.push(Region::Polygon(
                [*a, *b, *c].iter().map(|&v| image_point(projection.to_image(v))).collect(),
                *colour,
            )),
            (Shape::Plane { normal, .. }, Texture::HalfPlane { a, b, c, inside, outside })
                if matches!(scene.camera, Camera::Pixels) && normal.x == 0.0 && normal.y == 0.0 =>
            {
                regions.push(Region::HalfPlane { a: *a, b: *b, c: *c, inside: *inside, outside: *outside })
            }
            _ => return None,
        }
    }
    let mut image = Image::new(width, height);
    for j in 0..height {
        for i in 0..width {
            let (mut value, mut covered) = (Vec3::ZERO, 0.0);
            for region in &regions {
                match region {
                    Region::Polygon(polygon, colour) => {
                        let a = polygon_coverage(polygon, i, j);
                        value = value + *colour * a;
                        covered += a;
                    }
                    Region::HalfPlane { a, b, c, inside, outside } => {
                        let k = halfplane_coverage(*a, *b, *c, i, j);
                        value = value + *inside * k + *outside * (1.0 - k);
                        covered += 1.0;
                    }
                }
            }
            value = value + scene.background * (1.0 - covered).max(0.0);
            image.pixels[j * width + i] = [value.x as f32, value.y as f32, value.z as f32];
        }
    }
    Some(image)
}

/// Error of an image against a reference, over all pixels and channels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Errors {
    /// Root mean square error.
    pub rmse: f64,
    /// Largest absolute error.
    pub max: f64,
}

/// The error of `image` against `reference` (the same size), over all pixels and channels.
pub fn errors(image: &Image, reference: &Image) -> Errors {
    assert_eq!((image.width, image.height), (reference.width, reference.height));
    let (mut sum, mut max) = (0.0f64, 0.0f64);
    for (p, q) in image.pixels.iter().zip(&reference.pixels) {
        for k in 0..3 {
            let e = (p[k] - q[k]) as f64;
            sum += e * e;
            max = max.max(e.abs());
        }
    }
    Errors { rmse: (sum / (3 * image.pixels.len()) as f64).sqrt(), max }
}

/// The error along an edge: pixels the edge cuts (reference strictly between its two colours'
/// values), in order along the edge.
#[derive(Clone, Debug, PartialEq)]
pub struct EdgeProfile {
    /// The signed error (image − reference, first channel: the scenes are grey) of each cut pixel,
    /// along the edge.
    pub errors: Vec<f64>,
    /// Lag-1 correlation of consecutive errors.
    pub lag1_correlation: f64,
    /// Share of the errors' variance in the strongest non-zero frequency of their spectrum.
    pub spectral_peak_share: f64,
    /// That frequency, in cycles per edge pixel.
    pub spectral_peak_frequency: f64,
    /// Share of the variance in the five strongest frequencies.
    pub top5_share: f64,
    /// Spectral flatness: geometric over arithmetic mean of the power spectrum (about 0.56 for
    /// white noise, near 0 for a signal made of a few frequencies).
    pub flatness: f64,
    /// The error is the same in every pixel along the edge (as for a fixed pattern when the edge
    /// cuts every pixel at the same place); the other measures are then 0.
    pub constant: bool,
}

/// The error profile along the edge `a·x + b·y = c` (pixel units) of a grey image against its
/// reference (first channel).
pub fn edge_profile(image: &Image, reference: &Image, a: f64, b: f64) -> EdgeProfile {
    let mut cut: Vec<(f64, f64)> = Vec::new();
    for j in 0..image.height {
        for i in 0..image.width {
            let r = reference.get(i, j)[0] as f64;
            if r > 1e-9 && r < 1.0 - 1e-9 {
                // Position along the edge: the pixel centre's projection on the edge's direction.
                let along = -b * (i as f64 + 0.5) + a * (j as f64 + 0.5);
                cut.push((along, image.get(i, j)[0] as f64 - r));
            }
        }
    }
    cut.sort_by(|x, y| x.0.total_cmp(&y.0));
    let errors: Vec<f64> = cut.into_iter().map(|(_, e)| e).collect();
    let n = errors.len();
    if n < 4 {
        return EdgeProfile {
            errors,
            lag1_correlation: 0.0,
            spectral_peak_share: 0.0,
            spectral_peak_frequency: 0.0,
            top5_share: 0.0,
            flatness: 0.0,
            constant: false,
        };
    }
    let mean = errors.iter().sum::<f64>() / n as f64;
    let centred: Vec<f64> = errors.iter().map(|e| e - mean).collect();
    let variance: f64 = centred.iter().map(|e| e * e).sum();
    let lag1: f64 = centred.windows(2).map(|w| w[0] * w[1]).sum();
    let lag1_correlation = if variance > 0.0 { lag1 / variance } else { 0.0 };
    // Power at each frequency k/n, k = 1..n/2 (a direct DFT: edges are a few hundred pixels).
    let (mut peak, mut peak_k, mut total) = (0.0f64, 0usize, 0.0f64);
    let mut powers = Vec::with_capacity(n / 2);
    for k in 1..=n / 2 {
        let (mut re, mut im) = (0.0, 0.0);
        for (t, e) in centred.iter().enumerate() {
            let phase = 2.0 * std::f64::consts::PI * (k * t) as f64 / n as f64;
            re += e * phase.cos();
            im -= e * phase.sin();
        }
        let power = re * re + im * im;
        powers.push(power);
        total += power;
        if power > peak {
            peak = power;
            peak_k = k;
        }
    }
    powers.sort_by(|a, b| b.total_cmp(a));
    let top5: f64 = powers.iter().take(5).sum();
    let mean_power = total / powers.len() as f64;
    let log_mean = powers.iter().map(|p| (p + 1e-300).ln()).sum::<f64>() / powers.len() as f64;
    EdgeProfile {
        errors,
        lag1_correlation,
        spectral_peak_share: if total > 0.0 { peak / total } else { 0.0 },
        spectral_peak_frequency: peak_k as f64 / n as f64,
        top5_share: if total > 0.0 { top5 / total } else { 0.0 },
        flatness: if mean_power > 0.0 { log_mean.exp() / mean_power } else { 0.0 },
        // Below the f32 image's resolution: no variation.
        constant: variance <= 1e-12 * n as f64,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polygon_coverage_is_the_exact_area() {
        // A rectangle covering pixel (2, 3) fully and pixel (3, 3) by a quarter.
        let p = Point::new;
        let rect = vec![p(1.5, 2.5), p(3.25, 2.5), p(3.25, 4.5), p(1.5, 4.5)];
        assert_eq!(polygon_coverage(&rect, 2, 3), 1.0);
        assert_eq!(polygon_coverage(&rect, 3, 3), 0.25);
        assert_eq!(polygon_coverage(&rect, 1, 3), 0.5);
        assert_eq!(polygon_coverage(&rect, 5, 5), 0.0);
        // A triangle with a slanted edge: half of pixel (0, 0).
        let tri = vec![p(0.0, 0.0), p(1.0, 0.0), p(0.0, 1.0)];
        assert!((polygon_coverage(&tri, 0, 0) - 0.5).abs() < 1e-15);
        // A slanted edge across a pixel: x ≤ y/2 + 0.25 in pixel (0, 0): area 0.5.
        assert!((halfplane_coverage(1.0, -0.5, 0.25, 0, 0) - 0.5).abs() < 1e-15);
        // Pixel-aligned: x ≤ 10 covers pixel 9 fully and 10 not at all.
        assert_eq!(halfplane_coverage(1.0, 0.0, 10.0, 9, 4), 1.0);
        assert_eq!(halfplane_coverage(1.0, 0.0, 10.0, 10, 4), 0.0);
        // A corner cut: x + y ≤ 100.5 at pixel (50, 50): area 1/8.
        assert!((halfplane_coverage(1.0, 1.0, 100.5, 50, 50) - 0.125).abs() < 1e-13);
    }

    #[test]
    fn white_noise_and_a_periodic_signal_are_told_apart() {
        let mut reference = Image::new(1, 200);
        let mut periodic = Image::new(1, 200);
        let mut noisy = Image::new(1, 200);
        let mut rng = jaggies::sampling::rng::Rng::new(12345);
        for j in 0..200 {
            reference.pixels[j] = [0.5; 3];
            periodic.pixels[j] = [0.5 + 0.1 * (2.0 * std::f32::consts::PI * j as f32 / 10.0).sin(); 3];
            noisy.pixels[j] = [0.5 + (rng.unit() as f32 - 0.5) * 0.2; 3];
        }
        // An edge along y (a = 1, b = 0): position along it is y.
        let p = edge_profile(&periodic, &reference, 1.0, 0.0);
        assert!(p.spectral_peak_share > 0.9, "{}", p.spectral_peak_share);
        assert!((p.spectral_peak_frequency - 0.1).abs() < 1e-9);
        let q = edge_profile(&noisy, &reference, 1.0, 0.0);
        assert!(q.spectral_peak_share < 0.15, "{}", q.spectral_peak_share);
        assert!(q.lag1_correlation.abs() < 0.2);
    }
}
