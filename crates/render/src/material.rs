//! Materials, textures and lights.

use crate::math::Vec3;
use jaggies::predicates::{affine_sign, Sign};

/// A colour as a function of the surface point.
#[derive(Clone, Debug, PartialEq)]
pub enum Texture {
    Solid(Vec3),
    /// Squares of side `size` in the world `x`/`z` (a floor) or `x`/`y` coordinates, alternating.
    Checker {
        a: Vec3,
        b: Vec3,
        size: f64,
        axes: CheckerAxes,
    },
    /// `inside` where `a·x + b·y ≤ c` (world `x`, `y`), `outside` elsewhere; decided exactly.
    HalfPlane {
        a: f64,
        b: f64,
        c: f64,
        inside: Vec3,
        outside: Vec3,
    },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CheckerAxes {
    XZ,
    XY,
}

impl Texture {
    #[inline]
    pub fn at(&self, p: Vec3) -> Vec3 {
        match *self {
            Texture::Solid(c) => c,
            Texture::Checker { a, b, size, axes } => {
                let (u, v) = match axes {
                    CheckerAxes::XZ => (p.x, p.z),
                    CheckerAxes::XY => (p.x, p.y),
                };
                let parity = ((u / size).floor() as i64 + (v / size).floor() as i64).rem_euclid(2);
                if parity == 0 {
                    a
                } else {
                    b
                }
            }
            Texture::HalfPlane { a, b, c, inside, outside } => {
                // Exact: a sample exactly on the edge is inside, as in the closed half-plane.
                if affine_sign(a, b, c, p.x, p.y) != Sign::Positive {
                    inside
                } else {
                    outside
                }
            }
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum Material {
    /// Its texture's colour, whatever the lighting.
    Constant(Texture),
    /// Lambertian reflection of the lights, with hard shadows.
    Lambert(Texture),
}

impl Material {
    pub fn texture(&self) -> &Texture {
        match self {
            Material::Constant(t) | Material::Lambert(t) => t,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum Light {
    /// Radiant intensity `intensity` at `position`, falling off as 1/distance².
    Point { position: Vec3, intensity: Vec3 },
    /// Irradiance `intensity` from `direction` (pointing from the surface towards the light).
    Directional { direction: Vec3, intensity: Vec3 },
}
