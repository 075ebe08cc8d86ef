//! Scenes: objects (a shape and a material), lights, a camera, a background; the three built-in
//! scenes; and the TOML scene format.
//!
//! # The TOML format
//!
//! ```toml
//! background = [0.02, 0.02, 0.05]     # linear RGB, default black
//! ambient = 0.05                       # added to Lambert surfaces' lighting, default 0
//!
//! [camera]
//! kind = "perspective"                 # "perspective", "orthographic" or "pixels"
//! eye = [0, 1.5, 5]
//! target = [0, 0.5, 0]
//! up = [0, 1, 0]                       # default [0, 1, 0]
//! fov = 40                             # perspective: vertical field of view in degrees
//! # height = 3                         # orthographic: world units the image spans vertically
//!
//! [[lights]]
//! kind = "point"                       # or "directional", with direction = [..] instead
//! position = [3, 5, 4]
//! intensity = [30, 30, 30]
//!
//! [[objects]]
//! shape = "sphere"                     # "sphere", "plane", "triangle", "polygon"
//! center = [0, 0.5, 0]
//! radius = 0.5
//! material = "lambert"                 # or "constant" (unlit)
//! color = [0.8, 0.2, 0.2]              # or: checker = { a = [..], b = [..], size = 1 },
//!                                      #     or: halfplane = { a = 1, b = 0, c = 0.5 }
//! ```
//!
//! Planes take `point` and `normal`; triangles `a`, `b`, `c`; polygons `vertices` (three or more,
//! in one plane). Unknown keys are errors, keys of another kind or shape too (`fov` on an
//! orthographic camera, `normal` on a sphere), named with their table's line; and so are impossible
//! values (a negative radius, a zero normal), named by their place in the file: `objects[2].radius`.

use crate::camera::Camera;
use crate::material::{CheckerAxes, Light, Material, Texture};
use crate::math::Vec3;
use crate::shape::Shape;
use serde::Deserialize;
use std::fmt;

/// A shape and what it is made of.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// Its geometry.
    pub shape: Shape,
    /// Its surface.
    pub material: Material,
}

/// Everything a render needs but the samples.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Where the rays come from.
    pub camera: Camera,
    /// What they may hit.
    pub objects: Vec<Object>,
    /// What lights the Lambertian surfaces.
    pub lights: Vec<Light>,
    /// The radiance of a ray that hits nothing.
    pub background: Vec3,
    /// Light every Lambertian surface gets, shadowed or not, as a share of its colour.
    pub ambient: f64,
}

/// The edge of the half-plane scene: white where `a·x + b·y ≤ c` (pixel units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Edge {
    /// The `x` coefficient.
    pub a: f64,
    /// The `y` coefficient.
    pub b: f64,
    /// The constant.
    pub c: f64,
}

impl Edge {
    /// The default: through the centre of a `width × height` image, 10 degrees from vertical.
    pub fn default_for(width: usize, height: usize) -> Edge {
        Edge::through_centre(width, height, 10.0)
    }

    /// The edge through the centre of a `width × height` image, `degrees` from vertical.
    pub fn through_centre(width: usize, height: usize, degrees: f64) -> Edge {
        let angle = degrees.to_radians();
        // Direction (sin, cos) along the edge; normal (cos, −sin).
        let (a, b) = (angle.cos(), -angle.sin());
        Edge { a, b, c: a * width as f64 / 2.0 + b * height as f64 / 2.0 }
    }
}

/// The built-in scenes' names.
pub const NAMED: [&str; 3] = ["halfplane", "checkerboard", "spheres"];

impl Scene {
    /// White (linear 1.0) where `a·x + b·y ≤ c`, black elsewhere, in pixel units: the course material's
    /// rendered half-plane.
    pub fn halfplane(edge: Edge) -> Scene {
        Scene {
            camera: Camera::Pixels,
            objects: vec![Object {
                shape: Shape::Plane { point: Vec3::ZERO, normal: Vec3::new(0.0, 0.0, -1.0) },
                material: Material::Constant(Texture::HalfPlane {
                    a: edge.a,
                    b: edge.b,
                    c: edge.c,
                    inside: Vec3::ONE,
                    outside: Vec3::ZERO,
                }),
            }],
            lights: Vec::new(),
            background: Vec3::ZERO,
            ambient: 0.0,
        }
    }

    /// An infinite checkered plane receding to the horizon under a low camera: the classic
    /// aliasing test (unlit, so every edge is a hard black/white step).
    pub fn checkerboard() -> Scene {
        Scene {
            camera: Camera::Perspective {
                eye: Vec3::new(0.0, 1.0, 0.0),
                target: Vec3::new(0.0, 0.55, -4.0),
                up: Vec3::new(0.0, 1.0, 0.0),
                fov_y: 50.0,
            },
            objects: vec![Object {
                shape: Shape::Plane { point: Vec3::ZERO, normal: Vec3::new(0.0, 1.0, 0.0) },
                material: Material::Constant(Texture::Checker {
                    a: Vec3::ONE,
                    b: Vec3::ZERO,
                    size: 0.5,
                    axes: CheckerAxes::XZ,
                }),
            }],
            lights: Vec::new(),
            background: Vec3::new(0.5, 0.6, 0.8),
            ambient: 0.0,
        }
    }

    /// A few spheres on a checkered floor under a point light, with hard shadows.
    pub fn spheres() -> Scene {
        let lambert = |c: Vec3| Material::Lambert(Texture::Solid(c));
        let sphere = |x: f64, y: f64, z: f64, r: f64, c: Vec3| Object {
            shape: Shape::Sphere { center: Vec3::new(x, y, z), radius: r },
            material: lambert(c),
        };
        Scene {
            camera: Camera::Perspective {
                eye: Vec3::new(0.0, 1.6, 4.5),
                target: Vec3::new(0.0, 0.6, 0.0),
                up: Vec3::new(0.0, 1.0, 0.0),
                fov_y: 40.0,
            },
            objects: vec![
                Object {
                    shape: Shape::Plane { point: Vec3::ZERO, normal: Vec3::new(0.0, 1.0, 0.0) },
                    material: Material::Lambert(Texture::Checker {
                        a: Vec3::new(0.85, 0.85, 0.85),
                        b: Vec3::new(0.15, 0.15, 0.15),
                        size: 0.5,
                        axes: CheckerAxes::XZ,
                    }),
                },
                sphere(-1.1, 0.6, 0.0, 0.6, Vec3::new(0.8, 0.25, 0.2)),
                sphere(0.3, 0.45, 0.6, 0.45, Vec3::new(0.2, 0.6, 0.85)),
                sphere(1.25, 0.75, -0.6, 0.75, Vec3::new(0.9, 0.8, 0.3)),
                sphere(-0.2, 0.25, 1.5, 0.25, Vec3::new(0.3, 0.8, 0.35)),
            ],
            lights: vec![Light::Point { position: Vec3::new(-2.5, 4.5, 3.0), intensity: Vec3::new(28.0, 27.0, 25.0) }],
            background: Vec3::new(0.35, 0.45, 0.65),
            ambient: 0.08,
        }
    }

    /// The built-in scene of that name (`halfplane`, with `edge` or the default edge for the image;
    /// `checkerboard`; `spheres`), or `None`.
    pub fn named(name: &str, width: usize, height: usize, edge: Option<Edge>) -> Option<Scene> {
        match name {
            "halfplane" => Some(Scene::halfplane(edge.unwrap_or_else(|| Edge::default_for(width, height)))),
            "checkerboard" => Some(Scene::checkerboard()),
            "spheres" => Some(Scene::spheres()),
            _ => None,
        }
    }

    /// A scene from the TOML format (see the module documentation).
    pub fn from_toml(text: &str) -> Result<Scene, SceneError> {
        let file: SceneFile = toml::from_str(text).map_err(|e| SceneError::Syntax(e.to_string()))?;
        file.build()
    }
}

/// Why a scene file is not a scene.
#[derive(Clone, Debug, PartialEq)]
pub enum SceneError {
    /// TOML syntax, an unknown key, a missing key or a wrong type (the message has line and column).
    Syntax(String),
    /// A value that does not make a scene, with the field it is in.
    Invalid {
        /// The field, as a dotted path (`objects[2].radius`).
        field: String,
        /// What is wrong with it.
        message: String,
    },
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SceneError::Syntax(m) => write!(f, "{}", m.trim_end()),
            SceneError::Invalid { field, message } => write!(f, "{field}: {message}"),
        }
    }
}

impl std::error::Error for SceneError {}

// The file's structure, as serde reads it. Cameras, lights and shapes are internally tagged enums
// (by `kind` and `shape`): a key of another kind or shape (`fov` on an orthographic camera,
// `normal` on a sphere) is an unknown field, named with its table's line. An object's material
// fields sit beside its shape's; the shape's are flattened, so unknown keys reach its enum.

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    camera: CameraFile,
    #[serde(default)]
    background: Option<Vec3>,
    #[serde(default)]
    ambient: Option<f64>,
    #[serde(default)]
    lights: Vec<LightFile>,
    #[serde(default)]
    objects: Vec<ObjectFile>,
}

#[derive(Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
enum CameraFile {
    Perspective { eye: Vec3, target: Vec3, up: Option<Vec3>, fov: f64 },
    Orthographic { eye: Vec3, target: Vec3, up: Option<Vec3>, height: f64 },
    Pixels {},
}

#[derive(Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
enum LightFile {
    Point { position: Vec3, intensity: Vec3 },
    Directional { direction: Vec3, intensity: Vec3 },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CheckerFile {
    a: Vec3,
    b: Vec3,
    size: f64,
    #[serde(default)]
    axes: Option<CheckerAxesFile>,
}

#[derive(Deserialize)]
#[serde(rename_all = "lowercase")]
enum CheckerAxesFile {
    Xz,
    Xy,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct HalfPlaneFile {
    a: f64,
    b: f64,
    c: f64,
    #[serde(default)]
    inside: Option<Vec3>,
    #[serde(default)]
    outside: Option<Vec3>,
}

#[derive(Deserialize)]
#[serde(rename_all = "lowercase")]
enum MaterialFile {
    Constant,
    Lambert,
}

#[derive(Deserialize)]
struct ObjectFile {
    material: MaterialFile,
    color: Option<Vec3>,
    checker: Option<CheckerFile>,
    halfplane: Option<HalfPlaneFile>,
    #[serde(flatten)]
    shape: ShapeFile,
}

#[derive(Deserialize)]
#[serde(tag = "shape", rename_all = "lowercase", deny_unknown_fields)]
enum ShapeFile {
    Sphere { center: Vec3, radius: f64 },
    Plane { point: Vec3, normal: Vec3 },
    Triangle { a: Vec3, b: Vec3, c: Vec3 },
    Polygon { vertices: Vec<Vec3> },
}

fn invalid(field: impl Into<String>, message: impl Into<String>) -> SceneError {
    SceneError::Invalid { field: field.into(), message: message.into() }
}

fn finite(v: Vec3) -> bool {
    v.x.is_finite() && v.y.is_finite() && v.z.is_finite()
}

fn nonzero(v: Vec3, field: String) -> Result<Vec3, SceneError> {
    if !finite(v) || v.length() == 0.0 {
        return Err(invalid(field, "must be a finite, non-zero vector"));
    }
    Ok(v)
}

fn colour(v: Vec3, field: String) -> Result<Vec3, SceneError> {
    if !finite(v) || v.x < 0.0 || v.y < 0.0 || v.z < 0.0 {
        return Err(invalid(field, "a colour is three finite, non-negative numbers"));
    }
    Ok(v)
}

fn finite_point(v: Vec3, field: String) -> Result<Vec3, SceneError> {
    if !finite(v) {
        return Err(invalid(field, "must be finite"));
    }
    Ok(v)
}

impl SceneFile {
    fn build(self) -> Result<Scene, SceneError> {
        let camera = match self.camera {
            CameraFile::Pixels {} => Camera::Pixels,
            CameraFile::Perspective { eye, target, up, .. } | CameraFile::Orthographic { eye, target, up, .. } => {
                let eye = finite_point(eye, "camera.eye".into())?;
                let target = finite_point(target, "camera.target".into())?;
                let up = nonzero(up.unwrap_or(Vec3::new(0.0, 1.0, 0.0)), "camera.up".into())?;
                if (target - eye).length() == 0.0 {
                    return Err(invalid("camera.target", "must differ from camera.eye"));
                }
                if (target - eye).normalized().cross(up.normalized()).length() < 1e-9 {
                    return Err(invalid("camera.up", "must not be parallel to the viewing direction"));
                }
                match self.camera {
                    CameraFile::Perspective { fov, .. } => {
                        if !(fov > 0.0 && fov < 180.0) {
                            return Err(invalid("camera.fov", "degrees, between 0 and 180"));
                        }
                        Camera::Perspective { eye, target, up, fov_y: fov }
                    }
                    CameraFile::Orthographic { height, .. } => {
                        if !(height > 0.0 && height.is_finite()) {
                            return Err(invalid("camera.height", "must be positive"));
                        }
                        Camera::Orthographic { eye, target, up, height }
                    }
                    CameraFile::Pixels {} => unreachable!("matched above"),
                }
            }
        };
        let mut lights = Vec::new();
        for (k, l) in self.lights.into_iter().enumerate() {
            let f = |name: &str| format!("lights[{k}].{name}");
            lights.push(match l {
                LightFile::Point { position, intensity } => Light::Point {
                    position: finite_point(position, f("position"))?,
                    intensity: colour(intensity, f("intensity"))?,
                },
                LightFile::Directional { direction, intensity } => Light::Directional {
                    direction: nonzero(direction, f("direction"))?.normalized(),
                    intensity: colour(intensity, f("intensity"))?,
                },
            });
        }
        let mut objects = Vec::new();
        for (k, o) in self.objects.into_iter().enumerate() {
            let f = |name: &str| format!("objects[{k}].{name}");
            let texture = match (o.color, o.checker, o.halfplane) {
                (Some(c), None, None) => Texture::Solid(colour(c, f("color"))?),
                (None, Some(ch), None) => {
                    if !(ch.size > 0.0 && ch.size.is_finite()) {
                        return Err(invalid(f("checker.size"), "must be positive"));
                    }
                    let axes = match ch.axes {
                        None | Some(CheckerAxesFile::Xz) => CheckerAxes::XZ,
                        Some(CheckerAxesFile::Xy) => CheckerAxes::XY,
                    };
                    Texture::Checker {
                        a: colour(ch.a, f("checker.a"))?,
                        b: colour(ch.b, f("checker.b"))?,
                        size: ch.size,
                        axes,
                    }
                }
                (None, None, Some(h)) => {
                    if !(h.a.is_finite() && h.b.is_finite() && h.c.is_finite()) || (h.a == 0.0 && h.b == 0.0) {
                        return Err(invalid(f("halfplane"), "a, b, c finite with a, b not both zero"));
                    }
                    Texture::HalfPlane {
                        a: h.a,
                        b: h.b,
                        c: h.c,
                        inside: colour(h.inside.unwrap_or(Vec3::ONE), f("halfplane.inside"))?,
                        outside: colour(h.outside.unwrap_or(Vec3::ZERO), f("halfplane.outside"))?,
                    }
                }
                (None, None, None) => return Err(invalid(f("color"), "missing (or give checker or halfplane)")),
                _ => return Err(invalid(f("color"), "give one of color, checker and halfplane")),
            };
            let material = match o.material {
                MaterialFile::Constant => Material::Constant(texture),
                MaterialFile::Lambert => Material::Lambert(texture),
            };
            let shape = match o.shape {
                ShapeFile::Sphere { center, radius } => {
                    if !(radius > 0.0 && radius.is_finite()) {
                        return Err(invalid(f("radius"), "must be positive"));
                    }
                    Shape::Sphere { center: finite_point(center, f("center"))?, radius }
                }
                ShapeFile::Plane { point, normal } => Shape::Plane {
                    point: finite_point(point, f("point"))?,
                    normal: nonzero(normal, f("normal"))?.normalized(),
                },
                ShapeFile::Triangle { a, b, c } => {
                    let (a, b, c) = (finite_point(a, f("a"))?, finite_point(b, f("b"))?, finite_point(c, f("c"))?);
                    if (b - a).cross(c - a).length() == 0.0 {
                        return Err(invalid(f("c"), "the three corners are collinear"));
                    }
                    Shape::Triangle { a, b, c }
                }
                ShapeFile::Polygon { vertices } => {
                    if vertices.len() < 3 || vertices.iter().any(|&v| !finite(v)) {
                        return Err(invalid(f("vertices"), "at least three finite vertices"));
                    }
                    let shape = Shape::polygon(vertices);
                    if let Shape::Polygon { vertices, normal } = &shape {
                        if !finite(*normal) {
                            return Err(invalid(f("vertices"), "the polygon has no area"));
                        }
                        let size = vertices.iter().map(|v| v.length()).fold(1.0, f64::max);
                        if vertices.iter().any(|&v| (v - vertices[0]).dot(*normal).abs() > 1e-9 * size) {
                            return Err(invalid(f("vertices"), "the vertices are not in one plane"));
                        }
                    }
                    shape
                }
            };
            objects.push(Object { shape, material });
        }
        let background = colour(self.background.unwrap_or(Vec3::ZERO), "background".into())?;
        let ambient = self.ambient.unwrap_or(0.0);
        if !(ambient >= 0.0 && ambient.is_finite()) {
            return Err(invalid("ambient", "must be a non-negative number"));
        }
        Ok(Scene { camera, objects, lights, background, ambient })
    }
}
