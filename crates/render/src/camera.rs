//! Cameras: where the ray through a point of the image goes.
//!
//! Image coordinates are in pixel units: origin at the top-left corner, `x` right, `y` down; pixel
//! `(i, j)` covers `[i, i+1] × [j, j+1]`, and sample `(u, v)` of a pattern lands at `(i + u, j + v)`.

use crate::math::{Ray, Vec3};

/// A pinhole perspective or an orthographic camera.
#[derive(Clone, Debug, PartialEq)]
pub enum Camera {
    /// A pinhole at `eye`.
    Perspective {
        /// Where the rays start.
        eye: Vec3,
        /// The point at the image's centre.
        target: Vec3,
        /// Roughly up: the image's vertical is its part orthogonal to the view.
        up: Vec3,
        /// Vertical field of view in degrees.
        fov_y: f64,
    },
    /// Parallel rays along `eye → target`, centred on `eye`.
    Orthographic {
        /// The image's centre, where the central ray starts.
        eye: Vec3,
        /// A point the central ray passes through.
        target: Vec3,
        /// Roughly up: the image's vertical is its part orthogonal to the view.
        up: Vec3,
        /// World units the image spans vertically (horizontally, `height · width/height_pixels`).
        height: f64,
    },
    /// Orthographic in pixel units: the ray through image point `(x, y)` starts at world `(x, y, −1)`
    /// and runs along `+z`, so world `x, y` on the plane `z = 0` are image coordinates, with no
    /// arithmetic in between (the half-plane scene's analytic reference relies on it).
    Pixels,
}

/// A camera prepared for an image size: an orthonormal frame and the scale of the image plane.
#[derive(Clone, Debug)]
pub struct Projection {
    origin: Vec3,
    forward: Vec3,
    right: Vec3,
    up: Vec3,
    /// World units per pixel along `right` and `up` on the image plane (at distance 1 for
    /// perspective).
    scale: f64,
    width: f64,
    height: f64,
    perspective: bool,
    pixels: bool,
}

impl Camera {
    /// The camera prepared for a `width × height` image.
    pub fn project(&self, width: usize, height: usize) -> Projection {
        let (eye, target, up, perspective) = match *self {
            Camera::Perspective { eye, target, up, .. } => (eye, target, up, true),
            Camera::Orthographic { eye, target, up, .. } => (eye, target, up, false),
            Camera::Pixels => (Vec3::new(0.0, 0.0, -1.0), Vec3::new(0.0, 0.0, 0.0), Vec3::new(0.0, -1.0, 0.0), false),
        };
        let forward = (target - eye).normalized();
        let right = forward.cross(up).normalized();
        let true_up = right.cross(forward);
        let scale = match *self {
            Camera::Perspective { fov_y, .. } => 2.0 * (fov_y.to_radians() / 2.0).tan() / height as f64,
            Camera::Orthographic { height: h, .. } => h / height as f64,
            Camera::Pixels => 1.0,
        };
        Projection {
            origin: eye,
            forward,
            right,
            up: true_up,
            scale,
            width: width as f64,
            height: height as f64,
            perspective,
            pixels: matches!(self, Camera::Pixels),
        }
    }
}

impl Projection {
    /// The ray through image point `(x, y)` (pixel units, `y` down).
    #[inline]
    pub fn ray(&self, x: f64, y: f64) -> Ray {
        if self.pixels {
            return Ray { origin: Vec3::new(x, y, -1.0), direction: Vec3::new(0.0, 0.0, 1.0) };
        }
        let u = (x - self.width / 2.0) * self.scale;
        let v = (self.height / 2.0 - y) * self.scale;
        if self.perspective {
            Ray { origin: self.origin, direction: (self.forward + self.right * u + self.up * v).normalized() }
        } else {
            Ray { origin: self.origin + self.right * u + self.up * v, direction: self.forward }
        }
    }

    /// For an orthographic camera: the image point (pixel units) a world point projects to.
    pub fn to_image(&self, p: Vec3) -> (f64, f64) {
        if self.pixels {
            return (p.x, p.y);
        }
        let d = p - self.origin;
        (self.width / 2.0 + d.dot(self.right) / self.scale, self.height / 2.0 - d.dot(self.up) / self.scale)
    }
}
