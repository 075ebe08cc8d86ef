//! The pattern commands as a user meets them: sample, search, optimize, plot, compare.

use std::process::{Command, Output};

fn jaggies(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_jaggies")).args(args).output().expect("the jaggies binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("jaggies-patterns-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn sample_prints_points_that_read_back_and_repeat_for_a_seed() {
    let a = jaggies(&["sample", "cmj", "-n", "12", "--seed", "7"]);
    assert_eq!(a.status.code(), Some(0));
    let b = jaggies(&["sample", "cmj", "-n", "12", "--seed", "7"]);
    assert_eq!(stdout(&a), stdout(&b));
    let text = stdout(&a);
    assert_eq!(text.lines().filter(|l| !l.starts_with('#')).count(), 12);
    // The output is valid input.
    let dir = temp_dir("sample");
    let file = dir.join("cmj.txt");
    let o = jaggies(&["sample", "cmj", "-n", "12", "--seed", "7", "--out", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), stdout(&a));
    assert_eq!(jaggies(&["discrepancy", file.to_str().unwrap()]).status.code(), Some(0));
    let o = jaggies(&["sample", "hexagonal", "-n", "4"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("jittered"), "lists the kinds");
    assert_eq!(jaggies(&["sample", "grid", "-n", "0"]).status.code(), Some(2));
}

#[test]
fn search_reports_the_exact_value_of_the_set_it_writes_whatever_the_threads() {
    let dir = temp_dir("search");
    let out = dir.join("best.txt");
    let run = |threads: &str| {
        let o = jaggies(&[
            "--threads",
            threads,
            "search",
            "--kind",
            "jittered",
            "-n",
            "16",
            "--candidates",
            "300",
            "--seed",
            "4",
            "--json",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_str::<serde_json::Value>(&stdout(&o)).unwrap()
    };
    let one = run("1");
    let two = run("2");
    assert_eq!(one["points"], two["points"]);
    assert_eq!(one["discrepancy"], two["discrepancy"]);
    assert_eq!(one["candidates"], 300);
    assert_eq!(one["points"].as_array().unwrap().len(), 16);
    // Recomputed independently, by the brute-force oracle, from the file it wrote.
    let check = jaggies(&["discrepancy", "--algorithm", "brute", "--json", out.to_str().unwrap()]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&check)).unwrap();
    assert!((v["discrepancy"].as_f64().unwrap() - one["discrepancy"].as_f64().unwrap()).abs() < 1e-12);
    assert_eq!(jaggies(&["search", "--kind", "jittered", "-n", "16", "--candidates", "0"]).status.code(), Some(2));
}

#[test]
fn optimize_improves_on_its_start() {
    let dir = temp_dir("optimize");
    let start = dir.join("start.txt");
    assert_eq!(
        jaggies(&["sample", "random", "-n", "10", "--seed", "2", "--out", start.to_str().unwrap()]).status.code(),
        Some(0)
    );
    let before: f64 = stdout(&jaggies(&["discrepancy", start.to_str().unwrap()])).trim().parse().unwrap();
    let out = dir.join("optimised.txt");
    let o = jaggies(&[
        "optimize",
        "--start",
        start.to_str().unwrap(),
        "--evaluations",
        "3000",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let after: f64 = stdout(&o).trim().parse().unwrap();
    let rechecked: f64 =
        stdout(&jaggies(&["discrepancy", "--algorithm", "brute", out.to_str().unwrap()])).trim().parse().unwrap();
    assert!((after - rechecked).abs() < 1e-12);
    assert!(after < before, "{after} should beat the random start {before}");
    assert_eq!(jaggies(&["optimize", "--evaluations", "10"]).status.code(), Some(2));
    assert_eq!(jaggies(&["optimize", "--kind", "grid", "--evaluations", "10"]).status.code(), Some(2), "-n is needed");
}

#[test]
fn optimize_keeps_a_symmetry_and_refuses_one_the_set_or_measure_cannot_have() {
    let dir = temp_dir("optimize-symmetry");
    let out = dir.join("quarter.txt");
    let o = jaggies(&[
        "optimize",
        "--kind",
        "cmj",
        "-n",
        "16",
        "--evaluations",
        "400",
        "--symmetry",
        "quarter-turn",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["symmetry"], "quarter-turn");
    let rechecked = jaggies(&["discrepancy", "--algorithm", "brute", "--json", out.to_str().unwrap()]);
    let r: serde_json::Value = serde_json::from_str(&stdout(&rechecked)).unwrap();
    assert_eq!(r["discrepancy"], v["discrepancy"], "the oracle's value of the file written");
    for (args, needle) in [
        (vec!["-n", "18", "--symmetry", "quarter-turn"], "n mod 4"),
        (vec!["-n", "16", "--symmetry", "half-turn", "--measure", "star"], "rotations"),
        (vec!["-n", "16", "--symmetry", "sideways"], "sideways"),
    ] {
        let refused = dir.join("refused.txt");
        let mut all = vec!["optimize", "--kind", "random", "--evaluations", "10", "--out", refused.to_str().unwrap()];
        all.extend(args);
        let o = jaggies(&all);
        assert_eq!(o.status.code(), Some(2), "{all:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(needle), "{all:?}: {err}");
        assert!(!refused.exists(), "no file for a refused run");
    }
}

#[test]
fn the_minimax_refinement_lowers_the_annealings_best_and_its_file_is_what_the_oracle_counts() {
    let dir = temp_dir("optimize-refinement");
    let run = |refinement: &str| {
        let out = dir.join(format!("refined-{refinement}.txt"));
        let o = jaggies(&[
            "optimize",
            "--kind",
            "cmj",
            "-n",
            "24",
            "--evaluations",
            "3000",
            "--seed",
            "4",
            "--refinement",
            refinement,
            "--json",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        let rechecked = jaggies(&["discrepancy", "--algorithm", "brute", "--json", out.to_str().unwrap()]);
        let r: serde_json::Value = serde_json::from_str(&stdout(&rechecked)).unwrap();
        assert_eq!(r["discrepancy"], v["discrepancy"], "the oracle's value of the file written");
        (v["discrepancy"].as_f64().unwrap(), v["evaluations"].as_u64().unwrap())
    };
    let (annealed, spent) = run("0");
    assert_eq!(spent, 3000);
    let (refined, refined_spent) = run("200");
    assert!((3000..=3200).contains(&refined_spent), "{refined_spent}");
    // The same chains, then steps kept only when the exact value falls.
    assert!(refined < annealed, "{refined} should be below the annealing's {annealed}");
    let o = jaggies(&["optimize", "--kind", "cmj", "-n", "8", "--evaluations", "10", "--refinement", "-1"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn plot_writes_png_and_svg() {
    let dir = temp_dir("plot");
    let set = dir.join("set.txt");
    assert_eq!(jaggies(&["sample", "jittered", "-n", "16", "--out", set.to_str().unwrap()]).status.code(), Some(0));
    for name in ["p.png", "p.svg"] {
        let out = dir.join(name);
        let o = jaggies(&["plot", set.to_str().unwrap(), "--out", out.to_str().unwrap(), "--strata"]);
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
        let bytes = std::fs::read(&out).unwrap();
        if name.ends_with(".png") {
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        } else {
            assert!(String::from_utf8(bytes).unwrap().contains("<polygon"), "the witness half-plane is shaded");
        }
    }
    let o = jaggies(&["plot", set.to_str().unwrap(), "--out", dir.join("p.gif").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!dir.join("p.gif").exists(), "no partial output");
}

#[test]
fn compare_writes_every_table_and_the_plot() {
    let dir = temp_dir("compare");
    let o = jaggies(&[
        "compare",
        "--out",
        dir.to_str().unwrap(),
        "--sizes",
        "4,9",
        "--seeds",
        "3",
        "--candidates",
        "20",
        "--search-seeds",
        "1",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["patterns.md", "patterns.csv", "patterns.json", "patterns.png"] {
        assert!(dir.join(f).exists(), "{f}");
    }
    let md = std::fs::read_to_string(dir.join("patterns.md")).unwrap();
    for kind in ["grid", "jittered", "cmj", "sobol", "poisson", "best of 20 jittered", "optimised from grid"] {
        assert!(md.contains(&format!("| {kind}")), "{kind} row");
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("patterns.json")).unwrap()).unwrap();
    // The grid of 4 and 9 points: 1/(2√n), exactly as the shared note says.
    let rows = json["rows"].as_array().unwrap();
    let grid = |n: u64| rows.iter().find(|r| r["pattern"] == "grid" && r["n"] == n).unwrap()["mean"].as_f64().unwrap();
    assert!((grid(4) - 0.25).abs() < 1e-12 && (grid(9) - 1.0 / 6.0).abs() < 1e-12);
}
