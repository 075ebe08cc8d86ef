//! `jaggies render` and `jaggies demo` as a user meets them.

use std::process::{Command, Output};

fn jaggies(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_jaggies")).args(args).output().expect("the jaggies binary runs")
}

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("jaggies-render-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

#[test]
fn render_writes_png_exr_and_zoomed_crops_and_reports_speed() {
    let dir = temp_dir("out");
    let png = dir.join("h.png");
    let o = jaggies(&[
        "render",
        "halfplane",
        "--out",
        png.to_str().unwrap(),
        "--width",
        "40",
        "--height",
        "30",
        "--spp",
        "4",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["rays_per_second"].as_f64().unwrap() > 0.0);
    assert_eq!(v["rays"].as_f64().unwrap(), 40.0 * 30.0 * 4.0);
    // The link: the error against the exact coverage is at most the pattern's discrepancy.
    assert!(v["analytic_error"]["max"].as_f64().unwrap() <= v["discrepancy"].as_f64().unwrap() + 1e-6);
    assert_eq!(&std::fs::read(&png).unwrap()[..4], b"\x89PNG");
    let exr = dir.join("s.exr");
    let o = jaggies(&[
        "render",
        "spheres",
        "--out",
        exr.to_str().unwrap(),
        "--width",
        "24",
        "--height",
        "16",
        "--spp",
        "2",
        "--pattern",
        "best",
        "--candidates",
        "50",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(&std::fs::read(&exr).unwrap()[..4], &[0x76, 0x2f, 0x31, 0x01], "OpenEXR magic number");
    assert!(String::from_utf8_lossy(&o.stdout).contains("rays per second"));
    // A 10 × 8 crop enlarged 4 times: a 40 × 32 PNG (width and height in the IHDR chunk).
    let crop = dir.join("crop.png");
    let o = jaggies(&[
        "render",
        "checkerboard",
        "--out",
        crop.to_str().unwrap(),
        "--width",
        "40",
        "--height",
        "30",
        "--spp",
        "1",
        "--zoom",
        "4",
        "--crop",
        "5,5,10,8",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let bytes = std::fs::read(&crop).unwrap();
    assert_eq!(u32::from_be_bytes(bytes[16..20].try_into().unwrap()), 40);
    assert_eq!(u32::from_be_bytes(bytes[20..24].try_into().unwrap()), 32);
}

#[test]
fn every_per_pixel_mode_and_a_pattern_file_render() {
    let dir = temp_dir("modes");
    let set = dir.join("set.txt");
    assert_eq!(jaggies(&["sample", "cmj", "-n", "9", "--out", set.to_str().unwrap()]).status.code(), Some(0));
    for (pattern, mode) in [
        ("jittered", "pool"),
        ("sobol", "scramble"),
        (set.to_str().unwrap(), "scramble"),
        (set.to_str().unwrap(), "same"),
    ] {
        let out = dir.join("m.png");
        let o = jaggies(&[
            "render",
            "halfplane",
            "--out",
            out.to_str().unwrap(),
            "--width",
            "16",
            "--height",
            "16",
            "--spp",
            "9",
            "--pattern",
            pattern,
            "--per-pixel",
            mode,
        ]);
        assert_eq!(o.status.code(), Some(0), "{pattern} {mode}: {}", stderr(&o));
    }
    // A file of the wrong size for --spp.
    let o = jaggies(&[
        "render",
        "halfplane",
        "--out",
        dir.join("x.png").to_str().unwrap(),
        "--spp",
        "4",
        "--pattern",
        set.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn bad_scenes_and_arguments_exit_2_naming_the_problem() {
    let dir = temp_dir("bad");
    let out = dir.join("never.png");
    let cases = [
        ("[camera]\nkind = \"pixels\"\n[[objects]]\nshape = \"sphere\"\ncenter = [0, 0, 0]\nradius = 0\nmaterial = \"constant\"\ncolor = [1, 1, 1]\n", "objects[0].radius"),
        ("[camera]\nkind = \"pixels\"\n\n[[objects]\n", "line 4"),
        ("[camera]\nkind = \"perspective\"\neye = [0, 0, 0]\ntarget = [0, 0, -1]\n", "missing field `fov`"),
        // Keys of another kind or shape were accepted silently.
        ("[camera]\nkind = \"orthographic\"\neye = [0, 0, 0]\ntarget = [0, 0, -1]\nheight = 2\nfov = 40\n", "unknown field `fov`"),
        ("[camera]\nkind = \"pixels\"\n[[objects]]\nshape = \"sphere\"\ncenter = [0, 0, 0]\nradius = 1\nnormal = [0, 1, 0]\nmaterial = \"constant\"\ncolor = [1, 1, 1]\n", "unknown field `normal`"),
        ("[camera]\nkind = \"pixels\"\nlens = 3\n", "lens"),
    ];
    for (k, (text, expected)) in cases.iter().enumerate() {
        let scene = dir.join(format!("bad{k}.toml"));
        std::fs::write(&scene, text).unwrap();
        let o = jaggies(&["render", scene.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "case {k}");
        let err = stderr(&o);
        assert!(err.contains(expected) && err.contains(scene.to_str().unwrap()), "case {k}: {err}");
        assert!(!out.exists(), "no output for a bad scene");
    }
    assert_eq!(jaggies(&["render", "nowhere.toml", "--out", out.to_str().unwrap()]).status.code(), Some(2));
    assert_eq!(jaggies(&["render", "halfplane", "--out", dir.join("x.jpg").to_str().unwrap()]).status.code(), Some(2));
    assert_eq!(
        jaggies(&["render", "halfplane", "--out", out.to_str().unwrap(), "--edge", "0,0,1"]).status.code(),
        Some(2)
    );
    assert_eq!(
        jaggies(&["render", "halfplane", "--out", out.to_str().unwrap(), "--crop", "1,2,3"]).status.code(),
        Some(2)
    );
    assert_eq!(jaggies(&["render", "halfplane", "--out", out.to_str().unwrap(), "--spp", "0"]).status.code(), Some(2));
}

#[test]
fn the_demo_writes_images_crops_a_comparison_and_a_report() {
    let dir = temp_dir("demo");
    let o = jaggies(&[
        "demo",
        "--out",
        dir.to_str().unwrap(),
        "--width",
        "48",
        "--height",
        "32",
        "--candidates",
        "64",
        "--reference-spp",
        "16",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for f in [
        "report.md",
        "report.json",
        "comparison.png",
        "halfplane/grid.png",
        "halfplane/optimised-crop4x.png",
        "spheres/reference.png",
        "checkerboard/best.png",
    ] {
        assert!(dir.join(f).exists(), "{f}");
    }
    let report: serde_json::Value = serde_json::from_slice(&std::fs::read(dir.join("report.json")).unwrap()).unwrap();
    let halfplane = &report["scenes"][0];
    assert_eq!(halfplane["scene"], "halfplane");
    // The link on every fixed pattern of the demo.
    for p in halfplane["patterns"].as_array().unwrap() {
        if ["grid", "random", "jittered", "best", "optimised"].contains(&p["pattern"].as_str().unwrap()) {
            assert!(p["max_error"].as_f64().unwrap() <= p["discrepancy"].as_f64().unwrap() + 1e-6, "{p}");
        }
    }
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(md.contains("Where the grid stands") && md.contains("spectral flatness"));
}
