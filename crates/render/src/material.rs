//! Materials, textures and lights.

use crate::math::Vec3;
use jaggies::predicates::{affine_sign, Sign};

/// A colour as a function of the surface point.
#[derive(Clone, Debug, PartialEq)]
pub enum Texture {
    /// One colour.
    Solid(Vec3),
    /// Squares of side `size` in the world `x`/`z` (a floor) or `x`/`y` coordinates, alternating.
    Checker {
        /// The colour of the square at the origin's positive corner.
        a: Vec3,
        /// The other colour.
        b: Vec3,
        /// The squares' side in world units.
        size: f64,
        /// Which two world coordinates the squares tile.
        axes: CheckerAxes,
    },
    /// `inside` where `a·x + b·y ≤ c` (world `x`, `y`), `outside` elsewhere; decided exactly.
    HalfPlane {
        /// The edge's `x` coefficient.
        a: f64,
        /// The edge's `y` coefficient.
        b: f64,
        /// The edge's constant.
        c: f64,
        /// The colour where `a·x + b·y ≤ c`.
        inside: Vec3,
        /// The colour elsewhere.
        outside: Vec3,
    },
}

/// The plane a checkerboard tiles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CheckerAxes {
    /// World `x` and `z`: a floor.
    XZ,
    /// World `x` and `y`: a wall facing the default camera.
    XY,
}

impl Texture {
    /// The colour at world point `p`.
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

/// How a surface turns light into colour.
#[derive(Clone, Debug, PartialEq)]
pub enum Material {
    /// Its texture's colour, whatever the lighting.
    Constant(Texture),
    /// Lambertian reflection of the lights, with hard shadows.
    Lambert(Texture),
}

impl Material {
    /// The surface's colour function.
    pub fn texture(&self) -> &Texture {
        match self {
            Material::Constant(t) | Material::Lambert(t) => t,
        }
    }
}

/// A light source.
#[derive(Clone, Debug, PartialEq)]
pub enum Light {
    /// A point light, falling off as 1/distance².
    Point {
        /// Where it is.
        position: Vec3,
        /// Its radiant intensity per colour channel.
        intensity: Vec3,
    },
    /// A light at infinity.
    Directional {
        /// From the surface towards the light.
        direction: Vec3,
        /// The irradiance it gives a surface facing it, per colour channel.
        intensity: Vec3,
    },
}
