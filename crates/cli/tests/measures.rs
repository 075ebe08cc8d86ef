//! The measures on the command line: `--measure` everywhere a measure is named, `spectrum`, and
//! their bad input (exit code 2, a message that says what and where).

mod common;

use common::jaggies;

fn text(bytes: &[u8]) -> String {
    String::from_utf8(bytes.to_vec()).unwrap()
}

fn temp_dir() -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("jaggies-cli-measures-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

const GRID_4: &str = "0.125 0.125\n0.375 0.125\n0.625 0.125\n0.875 0.125\n0.125 0.375\n0.375 0.375\n0.625 0.375\n\
0.875 0.375\n0.125 0.625\n0.375 0.625\n0.625 0.625\n0.875 0.625\n0.125 0.875\n0.375 0.875\n0.625 0.875\n0.875 0.875\n";

#[test]
fn the_star_discrepancy_of_the_grid_is_printed_exactly_with_its_box() {
    let o = jaggies(&["discrepancy", "--measure", "star", "--json"], GRID_4);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // The closed box [0, 7/8]² holds all 16 points in 49/64 of the pixel.
    assert_eq!(v["exact"], "15/64");
    assert_eq!(v["measure"], "star");
    assert_eq!(v["witness"]["corner"], serde_json::json!([0.875, 0.875]));
    assert_eq!(v["witness"]["count"], 16);
    let plain = jaggies(&["discrepancy", "--measure", "star"], GRID_4);
    assert_eq!(text(&plain.stdout).trim(), "0.234375");
}

#[test]
fn every_measure_prints_a_value_and_the_smooth_ones_say_if_they_are_squares() {
    for (measure, squared) in [("random-edge", false), ("l2-star", false), ("cd", true), ("wd", true), ("md", true)] {
        let o = jaggies(&["discrepancy", "--measure", measure, "--json"], GRID_4);
        assert!(o.status.success(), "{measure}: {}", text(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(v["measure"], measure);
        assert_eq!(v["squared"], squared, "{measure}");
        assert!(v["discrepancy"].as_f64().unwrap() > 0.0);
        assert!(v.get("witness").is_none(), "{measure} has no witness");
    }
}

#[test]
fn bad_measures_and_spectra_are_usage_errors() {
    let dir = temp_dir();
    let png = dir.join("s.png");
    let png = png.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["discrepancy", "--measure", "l3"], "invalid value 'l3' for '--measure"),
        (vec!["discrepancy", "--measure", "cd", "--algorithm", "brute"], "does not apply to --measure cd"),
        (vec!["search", "--kind", "grid", "-n", "4", "--candidates", "2", "--measure", "nope"], "--measure"),
        (vec!["compare", "--measure", "x"], "--measure"),
        (
            vec!["spectrum", "--kind", "jittered", "-n", "16", "--realisations", "0", "--out", png],
            "--realisations: at least one",
        ),
        (vec!["spectrum", "--kind", "jittered", "-n", "16", "--radius", "5000", "--out", png], "--radius: 5000 needs"),
        (
            vec!["spectrum", "--kind", "jittered", "-n", "16", "--radius", "0", "--out", png],
            "--radius: must be at least 1",
        ),
        (vec!["spectrum", "--kind", "jittered", "-n", "16"], "give --out spectrum.png"),
        (vec!["spectrum", "--kind", "jittered", "--out", png], "-n"),
        (vec!["spectrum", "--kind", "squares", "-n", "4", "--out", png], "squares"),
        (vec!["spectrum", "--realisations", "3", "--json", "-"], "--realisations: a file is one realisation"),
        (vec!["spectrum", "--out", "s.gif", "-"], "must end in .png or .svg"),
        (vec!["study", "--sizes", "0", "--out", dir.to_str().unwrap()], "must be positive"),
        (vec!["study", "--edges", "0", "--out", dir.to_str().unwrap()], "must be positive"),
        (vec!["scaling", "--exponents", "30", "--out", dir.to_str().unwrap()], "exponents from 0 to 24"),
        (vec!["scaling", "--report-from", "no-such.json", "--out", dir.to_str().unwrap()], "no-such.json: cannot read"),
    ];
    for (args, message) in cases {
        let o = jaggies(&args, GRID_4);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o.stderr));
        assert!(text(&o.stderr).contains(message), "{args:?}: {}", text(&o.stderr));
    }
    assert!(!std::path::Path::new(png).exists(), "no partial picture");
}

#[test]
fn spectrum_writes_a_picture_and_numbers() {
    let dir = temp_dir();
    let png = dir.join("spectrum.png");
    let o = jaggies(
        &[
            "spectrum",
            "--kind",
            "jittered",
            "-n",
            "64",
            "--realisations",
            "4",
            "--radius",
            "16",
            "--out",
            png.to_str().unwrap(),
            "--json",
        ],
        "",
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert_eq!(&std::fs::read(&png).unwrap()[..8], b"\x89PNG\r\n\x1a\n");
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["power"].as_array().unwrap().len(), 33);
    assert_eq!(v["radial"].as_array().unwrap().len(), 16);
    assert_eq!(v["realisations"], 4);
    // The 4 × 4 grid from a file: power n at multiples of 4, nothing elsewhere.
    let o = jaggies(&["spectrum", "--radius", "4", "--json", "-"], GRID_4);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let p = |ky: usize, kx: usize| v["power"][ky][kx].as_f64().unwrap();
    assert!((p(8, 8) - 16.0).abs() < 1e-9 && (p(4, 8) - 16.0).abs() < 1e-9 && p(5, 6) < 1e-20);
}

#[test]
fn optimize_on_the_star_discrepancy_improves_and_writes_both_values() {
    let dir = temp_dir();
    let out = dir.join("star.txt");
    let o = jaggies(
        &[
            "optimize",
            "-n",
            "16",
            "--kind",
            "jittered",
            "--evaluations",
            "2000",
            "--measure",
            "star",
            "--out",
            out.to_str().unwrap(),
            "--json",
        ],
        "",
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let start = jaggies(&["sample", "jittered", "-n", "16"], "");
    let before = jaggies(&["discrepancy", "--measure", "star"], &text(&start.stdout));
    assert!(v["discrepancy"].as_f64().unwrap() < text(&before.stdout).trim().parse::<f64>().unwrap());
    // The file's comment names both, and re-measuring the file gives the same star value.
    let file = std::fs::read_to_string(&out).unwrap();
    assert!(file.contains("exact star discrepancy") && file.contains("exact half-plane discrepancy"));
    let again = jaggies(&["discrepancy", "--measure", "star", out.to_str().unwrap()], "");
    assert_eq!(text(&again.stdout).trim().parse::<f64>().unwrap(), v["discrepancy"].as_f64().unwrap());
}

#[test]
fn partial_sweeps_merge_to_the_single_run_bit_for_bit() {
    let dir = temp_dir();
    let set = dir.join("random-400.txt");
    let o = jaggies(&["sample", "random", "-n", "400", "--seed", "9", "--out", set.to_str().unwrap()], "");
    assert!(o.status.success());
    let set = set.to_str().unwrap();
    let whole = jaggies(&["discrepancy", "--json", set], "");
    let mut parts = Vec::new();
    for (k, range) in ["0..150", "150..151", "151.."].iter().enumerate() {
        let out = dir.join(format!("part-{k}.json"));
        let o = jaggies(&["discrepancy", "--centres", range, "--partial", out.to_str().unwrap(), set], "");
        assert!(o.status.success(), "{}", text(&o.stderr));
        parts.push(out.to_str().unwrap().to_string());
    }
    let mut args = vec!["merge", "--json", set];
    args.extend(parts.iter().rev().map(String::as_str));
    let merged = jaggies(&args, "");
    assert!(merged.status.success(), "{}", text(&merged.stderr));
    let (a, b): (serde_json::Value, serde_json::Value) =
        (serde_json::from_slice(&merged.stdout).unwrap(), serde_json::from_slice(&whole.stdout).unwrap());
    for key in ["n", "discrepancy", "exact", "witness"] {
        assert_eq!(a[key], b[key], "{key}");
    }
    // A missing range, a range outside the set, another measure, a file that is not a partial.
    let missing = jaggies(&["merge", set, &parts[0]], "");
    assert_eq!(missing.status.code(), Some(2));
    assert!(
        text(&missing.stderr).contains("the partials: centres 150..400 are in no partial"),
        "{}",
        text(&missing.stderr)
    );
    let out = dir.join("bad.json");
    let outside = jaggies(&["discrepancy", "--centres", "0..999", "--partial", out.to_str().unwrap(), set], "");
    assert!(outside.status.code() == Some(2) && text(&outside.stderr).contains("not within 0..400"));
    let star =
        jaggies(&["discrepancy", "--measure", "star", "--centres", "0..", "--partial", out.to_str().unwrap(), set], "");
    assert_eq!(star.status.code(), Some(2));
    assert!(!out.exists(), "no partial file on an error");
    let not_json = jaggies(&["merge", set, set], "");
    assert!(not_json.status.code() == Some(2) && text(&not_json.stderr).contains("not a partial"));
}

/// `scaling` writes its report, JSON and plot; `--report-from` writes the same report again from
/// the JSON without measuring, and names the file and line of a broken one.
#[test]
fn scaling_reports_again_from_its_json() {
    let dir = temp_dir();
    let (first, second) = (dir.join("first"), dir.join("second"));
    let o =
        jaggies(&["scaling", "--exponents", "4,5", "--one-thread-up-to", "4", "--out", first.to_str().unwrap()], "");
    assert!(o.status.success(), "{}", text(&o.stderr));
    let md = std::fs::read_to_string(first.join("scaling.md")).unwrap();
    assert!(md.contains("## The orientation floor") && md.contains("## Cost model"), "{md}");
    // n = 32 has no one-thread time: its ns / line and × floor cells are dashes.
    assert!(
        md.lines().any(|l| l.starts_with("| random | 32 |") && l.ends_with("| — | — |") && l.contains("| — |")),
        "{md}"
    );
    let json = first.join("scaling.json");
    let o = jaggies(&["scaling", "--report-from", json.to_str().unwrap(), "--out", second.to_str().unwrap()], "");
    assert!(o.status.success(), "{}", text(&o.stderr));
    let again = std::fs::read_to_string(second.join("scaling.md")).unwrap();
    assert_eq!(again.replace("/second ", "/first "), md);
    assert_eq!(std::fs::read(second.join("scaling.json")).unwrap(), std::fs::read(&json).unwrap());
    let broken = dir.join("broken.json");
    std::fs::write(&broken, "{\n  \"exponents\": [4],\n  \"threads\": \"two\"\n}").unwrap();
    let o = jaggies(&["scaling", "--report-from", broken.to_str().unwrap(), "--out", second.to_str().unwrap()], "");
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("broken.json: not a scaling.json") && text(&o.stderr).contains("line 3"),
        "{}",
        text(&o.stderr)
    );
}
