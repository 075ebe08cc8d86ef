//! Shapes and their ray intersections.

use crate::math::{Ray, Vec3};

/// Relative tolerance for accepting a hit just in front of a ray's origin: hits with
/// `t < T_MIN_RELATIVE · (1 + |origin|)` are taken to be the surface the ray starts from (a shadow
/// ray leaving a surface re-hitting it through rounding), not a new surface. Rounding in an
/// intersection is about `1e-16` relative to the coordinates involved; this is a thousand times that.
pub const T_MIN_RELATIVE: f64 = 1e-12;

/// Where a ray meets a shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// The ray parameter of the hit.
    pub t: f64,
    /// Where it is.
    pub point: Vec3,
    /// Unit normal, facing the ray's origin.
    pub normal: Vec3,
}

/// A surface rays can hit.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A sphere.
    Sphere {
        /// Its centre.
        center: Vec3,
        /// Its radius.
        radius: f64,
    },
    /// An infinite plane.
    Plane {
        /// A point on it.
        point: Vec3,
        /// Its unit normal.
        normal: Vec3,
    },
    /// A triangle.
    Triangle {
        /// First corner.
        a: Vec3,
        /// Second corner.
        b: Vec3,
        /// Third corner.
        c: Vec3,
    },
    /// A planar simple polygon ([`Shape::polygon`] computes the normal).
    Polygon {
        /// The corners in order, at least three, in one plane.
        vertices: Vec<Vec3>,
        /// Its unit normal.
        normal: Vec3,
    },
}

fn facing(normal: Vec3, ray: &Ray) -> Vec3 {
    if normal.dot(ray.direction) > 0.0 {
        -normal
    } else {
        normal
    }
}

impl Shape {
    /// A polygon through `vertices` (in order, in one plane), its normal computed.
    pub fn polygon(vertices: Vec<Vec3>) -> Shape {
        let normal = polygon_normal(&vertices);
        Shape::Polygon { vertices, normal }
    }

    /// The nearest hit with `t_min(ray) < t < t_max`.
    pub fn intersect(&self, ray: &Ray, t_max: f64) -> Option<Hit> {
        let t_min = T_MIN_RELATIVE * (1.0 + ray.origin.length());
        match self {
            Shape::Sphere { center, radius } => {
                // |o + t d − c|² = r² with |d| = 1: t² + 2 b t + k = 0.
                let oc = ray.origin - *center;
                let b = oc.dot(ray.direction);
                let k = oc.dot(oc) - radius * radius;
                let discriminant = b * b - k;
                if discriminant < 0.0 {
                    return None;
                }
                let root = discriminant.sqrt();
                // The nearer root first; from inside the sphere (k < 0) it is behind the origin.
                for t in [-b - root, -b + root] {
                    if t > t_min && t < t_max {
                        let point = ray.at(t);
                        return Some(Hit { t, point, normal: facing((point - *center) * (1.0 / radius), ray) });
                    }
                }
                None
            }
            Shape::Plane { point, normal } => {
                let denominator = normal.dot(ray.direction);
                if denominator == 0.0 {
                    return None; // parallel: a grazing ray misses
                }
                let t = (*point - ray.origin).dot(*normal) / denominator;
                (t > t_min && t < t_max).then(|| Hit { t, point: ray.at(t), normal: facing(*normal, ray) })
            }
            Shape::Triangle { a, b, c } => {
                // Möller–Trumbore.
                let (e1, e2) = (*b - *a, *c - *a);
                let p = ray.direction.cross(e2);
                let det = e1.dot(p);
                if det == 0.0 {
                    return None;
                }
                let inv = 1.0 / det;
                let s = ray.origin - *a;
                let u = s.dot(p) * inv;
                if !(0.0..=1.0).contains(&u) {
                    return None;
                }
                let q = s.cross(e1);
                let v = ray.direction.dot(q) * inv;
                if v < 0.0 || u + v > 1.0 {
                    return None;
                }
                let t = e2.dot(q) * inv;
                (t > t_min && t < t_max).then(|| Hit {
                    t,
                    point: ray.at(t),
                    normal: facing(e1.cross(e2).normalized(), ray),
                })
            }
            Shape::Polygon { vertices, normal } => {
                let plane = Shape::Plane { point: vertices[0], normal: *normal };
                let hit = plane.intersect(ray, t_max)?;
                contains(vertices, *normal, hit.point).then_some(hit)
            }
        }
    }
}

/// Newell's normal of a planar polygon.
pub fn polygon_normal(vertices: &[Vec3]) -> Vec3 {
    let mut n = Vec3::ZERO;
    for i in 0..vertices.len() {
        let (a, b) = (vertices[i], vertices[(i + 1) % vertices.len()]);
        n = n + Vec3::new((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    }
    n.normalized()
}

/// Whether `p` (on the polygon's plane) is inside the polygon: crossing number in the coordinate
/// plane where the polygon's projection is largest.
fn contains(vertices: &[Vec3], normal: Vec3, p: Vec3) -> bool {
    let (ax, ay, az) = (normal.x.abs(), normal.y.abs(), normal.z.abs());
    let project = |v: Vec3| {
        if az >= ax && az >= ay {
            (v.x, v.y)
        } else if ay >= ax {
            (v.z, v.x)
        } else {
            (v.y, v.z)
        }
    };
    let (px, py) = project(p);
    let mut inside = false;
    for i in 0..vertices.len() {
        let (a, b) = (project(vertices[i]), project(vertices[(i + 1) % vertices.len()]));
        if (a.1 > py) != (b.1 > py) && px < a.0 + (py - a.1) * (b.0 - a.0) / (b.1 - a.1) {
            inside = !inside;
        }
    }
    inside
}
