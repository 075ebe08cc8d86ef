//! The command line as a user meets it: exit codes, error messages that name the file and line,
//! plain and JSON output.

mod common;

use common::jaggies;
use std::process::Output;

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).unwrap()
}

fn temp_file(name: &str, contents: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("jaggies-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, contents).unwrap();
    path
}

const GRID_2: &str = "0.25 0.25\n0.25 0.75\n0.75 0.25\n0.75 0.75\n";

#[test]
fn plain_output_is_the_shortest_text_of_the_correctly_rounded_value() {
    for algorithm in ["brute", "angular", "arrangement", "sweep"] {
        let o = jaggies(&["discrepancy", "--algorithm", algorithm], GRID_2);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert_eq!(stdout(&o), "0.25\n");
        // The example: the exact value is the double 0.6 itself, not the next one up.
        let o = jaggies(&["discrepancy", "--algorithm", algorithm], "0.1 0.6\n0.8 0.6\n");
        assert_eq!(stdout(&o), "0.6\n", "{algorithm}");
    }
}

#[test]
fn json_output_has_the_documented_fields() {
    let example = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/hammersley-16.txt");
    let o = jaggies(&["discrepancy", "--json", example], "");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["n"], 16);
    assert_eq!(v["algorithm"], "angular");
    // 95/512 exactly (the shared note's known value), as a double and as the exact rational.
    assert_eq!(v["discrepancy"].as_f64().unwrap(), 95.0 / 512.0);
    assert_eq!(v["exact"], "95/512");
    assert!(v["seconds"].as_f64().unwrap() >= 0.0);
    let w = &v["witness"];
    assert_eq!(w["through"].as_array().unwrap().len(), 2);
    assert!(w["side"] == "left" || w["side"] == "right");
    assert!(w["closed"].is_boolean());
    let (area, count) = (w["area"].as_f64().unwrap(), w["count"].as_f64().unwrap());
    assert!(((count / 16.0 - area).abs() - 95.0 / 512.0).abs() < 1e-15);
}

#[test]
fn bad_input_names_the_file_and_line_and_exits_2() {
    let cases = [
        ("words", "0.5 0.5\n0.2 abc\n", ":2:", "'abc' is not a number"),
        ("one-number", "# c\n0.5\n", ":2:", "found 1"),
        ("three-numbers", "0.1 0.2 0.3\n", ":1:", "found 3"),
        ("nan", "0.1 0.2\n\nnan 0.3\n", ":3:", "not a finite number"),
        ("inf", "inf 0.3\n", ":1:", "not a finite number"),
        ("outside", "0.1 0.2\n0.3 1.0000001\n", ":2:", "outside the pixel"),
        ("empty", "# only a comment\n", "", "no points"),
    ];
    for (name, contents, location, message) in cases {
        let path = temp_file(&format!("{name}.txt"), contents);
        let o = jaggies(&["discrepancy", path.to_str().unwrap()], "");
        assert_eq!(o.status.code(), Some(2), "{name}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(err.contains(&format!("{}{location}", path.display())), "{name}: {err}");
        assert!(err.contains(message), "{name}: {err}");
        assert!(stdout(&o).is_empty(), "{name}: no partial output");
        assert!(!err.contains("panicked"), "{name}: {err}");
    }
    // Standard input is named too.
    let o = jaggies(&["discrepancy", "-"], "0.5 x\n");
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("<stdin>:1:"), "{}", stderr(&o));
}

#[test]
fn usage_errors_exit_2() {
    let o = jaggies(&["discrepancy", "--algorithm", "fastest"], GRID_2);
    assert_eq!(o.status.code(), Some(2));
    let o = jaggies(&["no-such-command"], "");
    assert_eq!(o.status.code(), Some(2));
    let o = jaggies(&["discrepancy", "/no/such/file.txt"], "");
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("/no/such/file.txt"));
    let o = jaggies(&["--threads", "0", "discrepancy"], GRID_2);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn threads_do_not_change_the_answer() {
    // 200 points: enough for the parallel path.
    let mut text = String::new();
    let mut rng = jaggies::sampling::rng::Rng::new(1);
    for _ in 0..200 {
        let (x, y) = (rng.unit(), rng.unit());
        text.push_str(&format!("{x:?} {y:?}\n"));
    }
    let one = jaggies(&["--threads", "1", "discrepancy", "--json"], &text);
    let two = jaggies(&["--threads", "2", "discrepancy", "--json"], &text);
    let parse = |o: &Output| -> serde_json::Value { serde_json::from_str(&stdout(o)).unwrap() };
    let (a, b) = (parse(&one), parse(&two));
    assert_eq!(a["discrepancy"], b["discrepancy"]);
    assert_eq!(a["witness"], b["witness"]);
    let brute = jaggies(&["discrepancy", "--algorithm", "brute", "--json"], &text);
    assert!((parse(&brute)["discrepancy"].as_f64().unwrap() - a["discrepancy"].as_f64().unwrap()).abs() < 1e-12);
}

#[test]
fn arrangement_counts_and_levels_of_a_small_grid() {
    // Worked by hand: the 2 × 2 grid has 4 primal lines through pairs of points with different x
    // (two rows, two diagonals), so 4 crossings; each dual line meets 2 others: 3 edges each; F = E − V + 1.
    // Points strictly below: row y = 1/4: 0, row y = 3/4: 2, each diagonal: 1.
    let o = jaggies(&["arrangement"], GRID_2);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(stdout(&o), "lines 4\nvertices 4\nedges 12\nfaces 9\nmax_level 2\nlevel_sum 4\n");
    // Parallel dual lines (one column): no crossings.
    let o = jaggies(&["arrangement", "--json"], "0.5 0.1\n0.5 0.4\n0.5 0.9\n");
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(
        (v["lines"].as_u64(), v["vertices"].as_u64(), v["edges"].as_u64(), v["faces"].as_u64()),
        (Some(3), Some(0), Some(3), Some(4))
    );
}

#[test]
fn arrangement_draws_an_svg_and_refuses_over_the_memory_limit() {
    let dir = std::env::temp_dir().join(format!("jaggies-cli-svg-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("a.svg");
    let o = jaggies(&["arrangement", "--svg", svg.to_str().unwrap()], GRID_2);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<?xml") && text.contains("<svg") && text.trim_end().ends_with("</svg>"));
    // Four crossings drawn as dots, four sample points.
    assert_eq!(text.matches("<circle").count(), 8);
    let o = jaggies(&["arrangement", "--memory-limit", "1K"], GRID_2);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("angular"), "{}", stderr(&o));
    // The discrepancy does not need the DCEL: past the limit, the arrangement's levels come from
    // the topological sweep, in O(n) memory, with the same result.
    let o = jaggies(&["discrepancy", "--algorithm", "arrangement", "--memory-limit", "1K"], GRID_2);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(stdout(&o), "0.25\n");
    let o = jaggies(&["arrangement", "--memory-limit", "lots"], GRID_2);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn the_four_algorithms_agree_on_the_command_line() {
    let example = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/hammersley-16.txt");
    for algorithm in ["brute", "angular", "arrangement", "sweep"] {
        let o = jaggies(&["discrepancy", "--algorithm", algorithm, example], "");
        assert_eq!(stdout(&o), "0.185546875\n", "{algorithm}");
    }
}
