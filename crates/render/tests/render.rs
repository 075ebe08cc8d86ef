//! The ray tracer: intersections, coverage, the link between discrepancy and image error, scene
//! files, and determinism.

use jaggies::discrepancy::angular;
use jaggies::sampling::{generate, rng::Rng, Kind};
use jaggies_render::math::{Ray, Vec3};
use jaggies_render::reference::{analytic, polygon_coverage};
use jaggies_render::render::{render, PixelPatterns, Settings};
use jaggies_render::scene::{Edge, Scene, SceneError};
use jaggies_render::shape::Shape;

fn ray(o: [f64; 3], d: [f64; 3]) -> Ray {
    Ray { origin: Vec3::from(o), direction: Vec3::from(d).normalized() }
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).length() < 1e-12
}

#[test]
fn sphere_hits_normals_grazing_missing_and_from_inside() {
    let s = Shape::Sphere { center: Vec3::new(0.0, 0.0, -5.0), radius: 1.0 };
    let hit = s.intersect(&ray([0.0, 0.0, 0.0], [0.0, 0.0, -1.0]), f64::INFINITY).unwrap();
    assert!((hit.t - 4.0).abs() < 1e-12);
    assert!(close(hit.normal, Vec3::new(0.0, 0.0, 1.0)));
    // Missing: passes 1.5 units from the centre.
    assert!(s.intersect(&ray([1.5, 0.0, 0.0], [0.0, 0.0, -1.0]), f64::INFINITY).is_none());
    // Grazing: tangent at x = 1 (discriminant 0): a single touching hit, normal along x.
    let graze = s.intersect(&ray([1.0, 0.0, 0.0], [0.0, 0.0, -1.0]), f64::INFINITY).unwrap();
    assert!((graze.t - 5.0).abs() < 1e-6 && close(graze.normal, Vec3::new(1.0, 0.0, 0.0)));
    // From inside: the far side, with the normal facing back at the origin.
    let inside = s.intersect(&ray([0.0, 0.0, -5.0], [0.0, 1.0, 0.0]), f64::INFINITY).unwrap();
    assert!((inside.t - 1.0).abs() < 1e-12);
    assert!(close(inside.normal, Vec3::new(0.0, -1.0, 0.0)));
    // Behind the ray: no hit.
    assert!(s.intersect(&ray([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]), f64::INFINITY).is_none());
    // Beyond t_max: no hit.
    assert!(s.intersect(&ray([0.0, 0.0, 0.0], [0.0, 0.0, -1.0]), 3.9).is_none());
}

#[test]
fn planes_triangles_and_polygons() {
    let plane = Shape::Plane { point: Vec3::ZERO, normal: Vec3::new(0.0, 1.0, 0.0) };
    let hit = plane.intersect(&ray([0.0, 2.0, 0.0], [0.0, -1.0, 1.0]), f64::INFINITY).unwrap();
    assert!((hit.t - 2.0 * 2f64.sqrt()).abs() < 1e-12);
    assert!(close(hit.normal, Vec3::new(0.0, 1.0, 0.0)));
    // Parallel (grazing) rays miss the plane.
    assert!(plane.intersect(&ray([0.0, 2.0, 0.0], [1.0, 0.0, 0.0]), f64::INFINITY).is_none());
    assert!(plane.intersect(&ray([0.0, 0.0, 0.0], [1.0, 0.0, 0.0]), f64::INFINITY).is_none());
    // Seen from below, the normal faces down.
    let below = plane.intersect(&ray([0.0, -1.0, 0.0], [0.0, 1.0, 0.0]), f64::INFINITY).unwrap();
    assert!(close(below.normal, Vec3::new(0.0, -1.0, 0.0)));
    let tri = Shape::Triangle { a: Vec3::new(0.0, 0.0, 0.0), b: Vec3::new(1.0, 0.0, 0.0), c: Vec3::new(0.0, 1.0, 0.0) };
    let hit = tri.intersect(&ray([0.25, 0.25, 1.0], [0.0, 0.0, -1.0]), f64::INFINITY).unwrap();
    assert!((hit.t - 1.0).abs() < 1e-12 && close(hit.normal, Vec3::new(0.0, 0.0, 1.0)));
    assert!(tri.intersect(&ray([0.75, 0.75, 1.0], [0.0, 0.0, -1.0]), f64::INFINITY).is_none());
    // An L-shaped (non-convex) polygon: the notch is outside.
    let l = Shape::polygon(vec![
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(2.0, 0.0, 0.0),
        Vec3::new(2.0, 1.0, 0.0),
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(1.0, 2.0, 0.0),
        Vec3::new(0.0, 2.0, 0.0),
    ]);
    assert!(l.intersect(&ray([0.5, 1.5, 1.0], [0.0, 0.0, -1.0]), f64::INFINITY).is_some());
    assert!(l.intersect(&ray([1.5, 0.5, 1.0], [0.0, 0.0, -1.0]), f64::INFINITY).is_some());
    assert!(l.intersect(&ray([1.5, 1.5, 1.0], [0.0, 0.0, -1.0]), f64::INFINITY).is_none());
}

#[test]
fn coverage_adds_up_to_the_exact_area_over_all_pixels() {
    // Random triangles and axis-aligned rectangles in a 20 × 20 image: the coverages of all pixels
    // sum to the shape's area (shoelace), pixel-aligned and slanted edges alike.
    let mut rng = Rng::new(77);
    for case in 0..200 {
        let shape: Vec<(f64, f64)> = if case % 2 == 0 {
            (0..3).map(|_| (rng.unit() * 20.0, rng.unit() * 20.0)).collect()
        } else {
            let (x0, y0) = ((rng.below(15)) as f64, (rng.below(15)) as f64);
            let (w, h) = (1.0 + rng.below(5) as f64, 0.5 + rng.unit() * 4.0);
            vec![(x0, y0), (x0 + w, y0), (x0 + w, y0 + h), (x0, y0 + h)]
        };
        let exact = {
            let mut twice = 0.0;
            for k in 0..shape.len() {
                let (p, q) = (shape[k], shape[(k + 1) % shape.len()]);
                twice += p.0 * q.1 - q.0 * p.1;
            }
            (twice / 2.0f64).abs()
        };
        let points: Vec<jaggies::Point> = shape.iter().map(|&(x, y)| jaggies::Point::new(x, y)).collect();
        let total: f64 =
            (0..20).flat_map(|j| (0..20).map(move |i| (i, j))).map(|(i, j)| polygon_coverage(&points, i, j)).sum();
        assert!((total - exact).abs() < 1e-11, "case {case}: {total} vs {exact}");
    }
}

#[test]
fn every_pixel_error_is_at_most_the_patterns_discrepancy() {
    // With one pattern S in every pixel, a pixel cut by the edge holds the fraction of S in a closed
    // half-plane, and its exact coverage is that half-plane's area: the error is at most D(S). The
    // only rounding is forming i + u (one ulp of the pixel index, about 1e-13 here); moving points
    // by δ raises the discrepancy by at most √2·δ, hence the 1e-9.
    let (width, height) = (64, 48);
    let mut rng = Rng::new(5);
    let mut checked = 0;
    for (case, kind) in
        [Kind::Grid, Kind::Random, Kind::Jittered, Kind::Sobol, Kind::Cmj, Kind::Poisson].into_iter().enumerate()
    {
        for n in [4, 9, 16, 25] {
            let set = generate(kind, n, case as u64 * 31 + n as u64).unwrap();
            let d = angular::discrepancy(&set).value;
            let pattern = set.into_points();
            for _ in 0..3 {
                let angle = rng.unit() * std::f64::consts::PI;
                let (a, b) = (angle.cos(), angle.sin());
                let c = a * rng.unit() * width as f64 + b * rng.unit() * height as f64;
                let scene = Scene::halfplane(Edge { a, b, c });
                let settings =
                    Settings { width, height, patterns: PixelPatterns::Same(pattern.clone()), threads: None };
                let image = render(&scene, &settings, &jaggies::Quiet).unwrap();
                let reference = analytic(&scene, width, height).unwrap();
                for (p, r) in image.pixels.iter().zip(&reference.pixels) {
                    // The image is stored as f32: allow its rounding (2^-24 of values at most 1).
                    let error = (p[0] as f64 - r[0] as f64).abs();
                    assert!(error <= d + 1e-9 + 1e-7, "{kind} n={n}: error {error} > D = {d}");
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 100_000);
}

#[test]
fn the_analytic_reference_is_the_limit_of_many_samples() {
    // An independent check of the reference: 1024 jittered samples per pixel converge to it.
    let scene = Scene::halfplane(Edge::default_for(24, 16));
    let dense = Settings {
        width: 24,
        height: 16,
        patterns: PixelPatterns::Same(generate(Kind::Grid, 1024, 0).unwrap().into_points()),
        threads: None,
    };
    let image = render(&scene, &dense, &jaggies::Quiet).unwrap();
    let reference = analytic(&scene, 24, 16).unwrap();
    let max = jaggies_render::reference::errors(&image, &reference).max;
    assert!(max <= 1.0 / 64.0, "{max}"); // the grid's bound 1/(2·32)
}

#[test]
fn scene_files_load_and_bad_ones_say_where() {
    let good = r#"
        background = [0.1, 0.1, 0.2]
        [camera]
        kind = "perspective"
        eye = [0, 1, 4]
        target = [0, 0.5, 0]
        fov = 45
        [[lights]]
        kind = "point"
        position = [2, 4, 3]
        intensity = [20, 20, 20]
        [[objects]]
        shape = "sphere"
        center = [0, 0.5, 0]
        radius = 0.5
        material = "lambert"
        color = [0.8, 0.3, 0.3]
        [[objects]]
        shape = "plane"
        point = [0, 0, 0]
        normal = [0, 1, 0]
        material = "lambert"
        checker = { a = [0.9, 0.9, 0.9], b = [0.1, 0.1, 0.1], size = 1.0 }
    "#;
    let scene = Scene::from_toml(good).unwrap();
    assert_eq!(scene.objects.len(), 2);
    let message = |text: &str| Scene::from_toml(text).unwrap_err().to_string();
    // Syntax: the message has the line.
    let m = message("[camera]\nkind = \"pixels\"\n[[objects]]\nshape = sphere\n");
    assert!(m.contains("line 4"), "{m}");
    // Unknown field, named.
    let m = message("[camera]\nkind = \"pixels\"\nzoom = 2\n");
    assert!(m.contains("zoom"), "{m}");
    // Invalid values, with their place.
    let bad_radius = good.replace("radius = 0.5", "radius = -1");
    assert_eq!(
        Scene::from_toml(&bad_radius).unwrap_err(),
        SceneError::Invalid { field: "objects[0].radius".into(), message: "must be positive".into() }
    );
    let m = message(&good.replace("normal = [0, 1, 0]", "normal = [0, 0, 0]"));
    assert!(m.starts_with("objects[1].normal"), "{m}");
    let m = message(&good.replace("fov = 45", "fov = 200"));
    assert!(m.starts_with("camera.fov"), "{m}");
    let m = message(&good.replace("material = \"lambert\"\n        color", "material = \"shiny\"\n        color"));
    assert!(m.contains("line 16") && m.contains("shiny") && m.contains("lambert"), "{m}");
    let m = message("[camera]\nkind = \"fisheye\"\n");
    assert!(m.contains("fisheye") && m.contains("perspective"), "{m}");
    // A key of another shape or kind is an error with its table's line.
    let m = message(&good.replace("radius = 0.5", "radius = 0.5\n        normal = [0, 1, 0]"));
    assert!(m.contains("unknown field `normal`") && m.contains("line 12"), "{m}");
    let m = message("[camera]\nkind = \"orthographic\"\neye = [0, 0, 0]\ntarget = [0, 0, -1]\nheight = 2\nfov = 40\n");
    assert!(m.contains("unknown field `fov`") && m.contains("line 1"), "{m}");
    let m = message(&good.replace("shape = \"plane\"", "shape = \"cone\""));
    assert!(m.contains("cone") && m.contains("sphere"), "{m}");
}

#[test]
fn the_example_scene_file_in_the_repository_loads() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/scene.toml");
    let scene = Scene::from_toml(&std::fs::read_to_string(path).unwrap()).unwrap();
    assert!(!scene.objects.is_empty() && !scene.lights.is_empty());
}

#[test]
fn images_do_not_depend_on_the_threads_and_shadows_are_dark() {
    let settings = Settings {
        width: 48,
        height: 32,
        patterns: PixelPatterns::Regenerate { kind: Kind::Jittered, n: 4, seed: 3 },
        threads: None,
    };
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let two = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    let scene = Scene::spheres();
    let a = one.install(|| render(&scene, &settings, &jaggies::Quiet).unwrap());
    let b = two.install(|| render(&scene, &settings, &jaggies::Quiet).unwrap());
    assert_eq!(a, b);
    // The floor at (−0.675, 0, −0.91) is in the shadow of the sphere at (−1.1, 0.6, 0), r = 0.6: the
    // segment to the light at (−2.5, 4.5, 3) passes 0.31 from its centre (worked by hand), and the
    // point is outside the sphere's footprint. Open floor at (2.8, 0, 2.8) is lit.
    let down = |x: f64, z: f64| Ray { origin: Vec3::new(x, 3.0, z), direction: Vec3::new(0.0, -1.0, 0.0) };
    let shadowed = jaggies_render::render::radiance(&scene, &down(-0.675, -0.91));
    let open = jaggies_render::render::radiance(&scene, &down(2.8, 2.8));
    assert!(shadowed.max_component() < 0.5 * open.max_component(), "{shadowed:?} vs {open:?}");
}
