//! The atlas: every entry of the repository's `atlas/` re-verified exactly by `jaggies atlas check`
//! (so a wrong entry cannot land), a hand-edited entry caught, `jaggies best` the same as the files,
//! `atlas build` only ever lowering an entry, and the committed pages (docs/atlas.md, the demo's
//! copy) showing the entries as they are.

mod common;

use common::jaggies;
use std::path::{Path, PathBuf};

fn repository_atlas() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../atlas")
}

/// The repository's entry `name` (`halfplane/n016.txt`).
fn entry_text(name: &str) -> String {
    std::fs::read_to_string(repository_atlas().join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn text(o: &std::process::Output) -> (String, String) {
    (String::from_utf8(o.stdout.clone()).unwrap(), String::from_utf8(o.stderr.clone()).unwrap())
}

fn header(entry: &str, key: &str) -> String {
    let prefix = format!("# {key}: ");
    entry.lines().find_map(|l| l.strip_prefix(&prefix)).unwrap_or_else(|| panic!("no {key}")).to_string()
}

fn temporary_atlas(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("jaggies-atlas-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("halfplane")).unwrap();
    dir
}

/// Runs the command in `entry`'s header into an empty atlas (`scratch` names it) and asserts
/// that it writes `entry` as `name`, byte for byte.
fn assert_its_command_writes_it(entry: &str, name: &str, scratch: &str) {
    let command = header(entry, "command");
    let mut arguments: Vec<&str> = command.strip_prefix("jaggies ").expect("a jaggies command").split(' ').collect();
    let dir = temporary_atlas(scratch);
    arguments.extend(["--dir", dir.to_str().unwrap()]);
    let o = jaggies(&arguments, "");
    assert_eq!(o.status.code(), Some(0), "{command}: {}", text(&o).1);
    assert_eq!(std::fs::read_to_string(dir.join(name)).unwrap(), entry, "{command}");
    let _ = std::fs::remove_dir_all(&dir);
}

use jaggies_studies::atlas::SIZES;

#[test]
fn every_entry_of_the_repository_atlas_is_exactly_what_it_claims() {
    for n in SIZES {
        let path = repository_atlas().join(format!("halfplane/n{n:03}.txt"));
        assert!(path.is_file(), "the atlas has no half-plane entry for n = {n}");
    }
    let o = jaggies(&["atlas", "check", "--dir", repository_atlas().to_str().unwrap()], "");
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    let count: usize = out.split_whitespace().next().unwrap().parse().unwrap();
    assert!(count >= SIZES.len(), "{out}");
}

#[test]
fn a_hand_edited_entry_fails_the_check_naming_the_file() {
    let original = entry_text("halfplane/n016.txt");
    let value = header(&original, "value");
    let exact = header(&original, "exact");
    let lowered = format!("{}", value.parse::<f64>().unwrap() * 0.9);
    let first_point = original.lines().find(|l| !l.starts_with('#')).unwrap().to_string();
    let (x, y) = first_point.split_once(' ').unwrap();
    let moved = format!("{} {y}", x.parse::<f64>().unwrap() * 0.5);
    let edits: Vec<(&str, String, &str)> = vec![
        (
            "the value",
            original.replace(&format!("# value: {value}"), &format!("# value: {lowered}")),
            "the header claims",
        ),
        ("the exact value", original.replace(&exact, "1/12"), "not the 1/12 the header claims"),
        ("a point", original.replacen(&first_point, &moved, 1), "the header claims"),
        ("the size", original.replace("# n: 16", "# n: 15"), "n: the header says 15 points, the entry has 16"),
    ];
    for (what, edited, message) in edits {
        let dir = temporary_atlas("edited");
        std::fs::write(dir.join("halfplane/n016.txt"), edited).unwrap();
        let o = jaggies(&["atlas", "check", "--dir", dir.to_str().unwrap()], "");
        let (_, err) = text(&o);
        assert_eq!(o.status.code(), Some(2), "editing {what} went unnoticed");
        assert!(err.contains("halfplane/n016.txt") && err.contains(message), "{what}: {err}");
    }
    // Misfiled: a correct entry under another size's name.
    let dir = temporary_atlas("misfiled");
    std::fs::write(dir.join("halfplane/n017.txt"), &original).unwrap();
    let o = jaggies(&["atlas", "check", "--dir", dir.to_str().unwrap()], "");
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).1.contains("belongs in halfplane/n016.txt"), "{}", text(&o).1);
}

#[test]
fn best_piped_into_discrepancy_prints_the_atlas_value() {
    let best = jaggies(&["best", "-n", "16"], "");
    let (entry, err) = text(&best);
    assert_eq!(best.status.code(), Some(0), "{err}");
    let d = jaggies(&["discrepancy"], &entry);
    assert_eq!(text(&d).0.trim(), header(&entry, "value"));
    let json = jaggies(&["discrepancy", "--json"], &entry);
    let json: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(json["exact"], header(&entry, "exact"));
}

#[test]
fn the_atlas_in_the_binary_is_the_repository_atlas() {
    for n in SIZES {
        let file = entry_text(&format!("halfplane/n{n:03}.txt"));
        let o = jaggies(&["best", "-n", &n.to_string()], "");
        assert_eq!(text(&o).0, file, "n = {n}: rebuild after changing the atlas");
    }
    let o = jaggies(&["best", "-n", "65"], "");
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).1.contains("no halfplane entry for n = 65"));
}

#[test]
fn an_entrys_command_reproduces_it_byte_for_byte() {
    // The refined symmetric annealing (3), the refined plain annealing (8), a grid entry made
    // without the refinement (4), and an entry of each other measure: each header's command, run
    // into an empty atlas, writes the same file.
    for (measure, n) in [("halfplane", 3), ("halfplane", 4), ("halfplane", 8), ("star", 3), ("random-edge", 6)] {
        let name = format!("{measure}/n{n:03}.txt");
        let entry = entry_text(&name);
        assert_its_command_writes_it(&entry, &name, &format!("reproduce-{measure}-{n}"));
    }
}

#[test]
fn building_only_ever_lowers_an_entry() {
    let dir = temporary_atlas("build");
    let d = dir.to_str().unwrap();
    let value = |n: usize| -> f64 {
        header(&std::fs::read_to_string(dir.join(format!("halfplane/n{n:03}.txt"))).unwrap(), "value").parse().unwrap()
    };
    let o = jaggies(&["atlas", "build", "--dir", d, "--sizes", "2..3,7", "--budget", "300", "--seed", "1"], "");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
    assert_eq!(text(&o).0.matches("(new)").count(), 3, "{}", text(&o).0);
    let first: Vec<f64> = [2, 3, 7].map(value).to_vec();
    // The same budget and seed again: resumed, nothing searched.
    let o = jaggies(&["atlas", "build", "--dir", d, "--sizes", "2,3,7", "--budget", "300", "--seed", "1"], "");
    assert_eq!(text(&o).0.matches("already built").count(), 3, "{}", text(&o).0);
    for seed in ["2", "3"] {
        let o = jaggies(&["atlas", "build", "--dir", d, "--sizes", "2,3,7", "--budget", "300", "--seed", seed], "");
        assert_eq!(o.status.code(), Some(0));
        for (k, n) in [2, 3, 7].into_iter().enumerate() {
            assert!(value(n) <= first[k], "n = {n}: {} after {}", value(n), first[k]);
        }
    }
    let o = jaggies(&["atlas", "check", "--dir", d], "");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
    // The report: one row per entry, with the grid's exact D of that size computed here.
    let out = dir.join("docs");
    std::fs::create_dir_all(&out).unwrap();
    let o = jaggies(&["atlas", "report", "--dir", d, "--out", out.to_str().unwrap(), "--seeds", "2"], "");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
    let page = std::fs::read_to_string(out.join("atlas.md")).unwrap();
    for n in [2usize, 3, 7] {
        let grid = jaggies::discrepancy::brute::discrepancy(
            &jaggies::sampling::generate(jaggies::sampling::Kind::Grid, n, 0).unwrap(),
        );
        let row = page.lines().find(|l| l.starts_with(&format!("| {n} |"))).unwrap_or_else(|| panic!("no row for {n}"));
        let cells: Vec<&str> = row.split('|').map(str::trim).collect();
        assert_eq!(cells[4], jaggies::text::format_significant(grid.value, 4), "{row}");
        assert_eq!(cells[2], jaggies::text::format_significant(value(n), 5), "{row}");
    }
    assert!(out.join("atlas.png").is_file() && out.join("atlas-c.png").is_file());
    for bad in ["0", "5..3", "x"] {
        let o = jaggies(&["atlas", "build", "--dir", d, "--sizes", bad], "");
        assert_eq!(o.status.code(), Some(2), "--sizes {bad}");
    }
}

/// `--restarts K` is K builds with the seeds S, S + 1, …: each size ends with the file that the
/// best of the separate single-seed builds writes (the first of the best, as only a strictly
/// better run replaces an entry), byte for byte.
#[test]
fn restarts_end_with_the_file_of_the_best_single_seed_build() {
    let campaign = temporary_atlas("restarts");
    let o = jaggies(
        &[
            "atlas",
            "build",
            "--dir",
            campaign.to_str().unwrap(),
            "--sizes",
            "7,10",
            "--budget",
            "200",
            "--seed",
            "-1",
            "--restarts",
            "3",
        ],
        "",
    );
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    for seed in ["-1", "0", "1"] {
        assert_eq!(out.matches(&format!("(seed {seed}):")).count(), 2, "{out}");
    }
    for n in [7usize, 10] {
        let name = format!("halfplane/n{n:03}.txt");
        let singles: Vec<String> = ["-1", "0", "1"]
            .iter()
            .map(|seed| {
                let dir = temporary_atlas(&format!("restart-{n}-{seed}"));
                let o = jaggies(
                    &[
                        "atlas",
                        "build",
                        "--dir",
                        dir.to_str().unwrap(),
                        "--sizes",
                        &n.to_string(),
                        "--budget",
                        "200",
                        "--seed",
                        seed,
                    ],
                    "",
                );
                assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
                let file = std::fs::read_to_string(dir.join(&name)).unwrap();
                let _ = std::fs::remove_dir_all(&dir);
                file
            })
            .collect();
        let value = |file: &String| -> f64 { header(file, "value").parse().unwrap() };
        let best = singles.iter().map(value).fold(f64::INFINITY, f64::min);
        let first_best = singles.iter().find(|f| value(f) == best).unwrap();
        assert_eq!(&std::fs::read_to_string(campaign.join(&name)).unwrap(), first_best, "n = {n}");
        // The campaign's summary: the median and the best of what the separate runs reached.
        let mut reached: Vec<f64> = singles.iter().map(value).collect();
        reached.sort_by(f64::total_cmp);
        let summary = out.lines().find(|l| l.contains(&format!("n{n:03}.txt: 3 runs"))).expect("a summary line");
        let number = |after: &str| -> f64 {
            let rest = &summary[summary.find(after).unwrap() + after.len()..];
            rest.split([',', ';', ' ']).next().unwrap().parse().unwrap()
        };
        assert_eq!((number("median "), number("best ")), (reached[1], reached[0]), "{summary}");
        // Seeds print as `--seed` takes them, signed; headers hold them as unsigned.
        let seed = header(first_best, "seed").parse::<u64>().unwrap() as i64;
        assert!(summary.ends_with(&format!("(seed {seed})")), "{summary}");
    }
    let o = jaggies(&["atlas", "build", "--dir", campaign.to_str().unwrap(), "--sizes", "7", "--restarts", "0"], "");
    assert_eq!(o.status.code(), Some(2), "--restarts 0");
    let _ = std::fs::remove_dir_all(&campaign);
}

/// A campaign prints each run's line as the run ends: killed after its first run of a hundred
/// thousand, it has printed that line, and the entry it wrote is whole.
#[test]
fn a_long_campaign_prints_each_run_as_it_ends() {
    use std::io::BufRead;
    let dir = temporary_atlas("campaign-log");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_jaggies"))
        .args([
            "atlas",
            "build",
            "--dir",
            dir.to_str().unwrap(),
            "--sizes",
            "7",
            "--budget",
            "200",
            "--restarts",
            "100000",
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let mut stdout = std::io::BufReader::new(child.stdout.take().unwrap());
    let (sender, receiver) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let mut line = String::new();
        let _ = stdout.read_line(&mut line);
        let _ = sender.send(line);
    });
    let first = receiver.recv_timeout(std::time::Duration::from_secs(120));
    let running = child.try_wait().unwrap().is_none();
    let _ = child.kill();
    let _ = child.wait();
    let first = first.expect("a line within two minutes, while the campaign runs");
    assert!(running, "the campaign was still running when its first line came");
    assert!(first.contains("n007.txt (seed 0): ") && first.trim_end().ends_with("(new)"), "{first}");
    let o = jaggies(&["atlas", "check", "--dir", dir.to_str().unwrap()], "");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The points of a sample-set text (comments skipped), as `x y` pairs.
fn points_of(text: &str) -> Vec<(f64, f64)> {
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let mut xy = l.split_whitespace().map(|v| v.parse::<f64>().unwrap());
            (xy.next().unwrap(), xy.next().unwrap())
        })
        .collect()
}

/// `--start split` is `jaggies optimize` from the n/4 entry with each point split into four at
/// `±1/(4√n)` (computed here, not by the library): the same points, then the entry's own claims.
#[test]
fn a_split_start_optimises_the_quarter_size_entry_split_in_fours() {
    let dir = temporary_atlas("split");
    let d = dir.to_str().unwrap();
    let o = jaggies(&["atlas", "build", "--dir", d, "--sizes", "3", "--budget", "300", "--seed", "1"], "");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
    let coarse = points_of(&std::fs::read_to_string(dir.join("halfplane/n003.txt")).unwrap());
    let offset = 1.0 / (4.0 * 12f64.sqrt());
    let start: String = coarse
        .iter()
        .flat_map(|&(x, y)| {
            [(offset, offset), (-offset, offset), (offset, -offset), (-offset, -offset)]
                .map(|(dx, dy)| ((x + dx).clamp(0.0, 1.0), (y + dy).clamp(0.0, 1.0)))
        })
        .map(|(x, y)| format!("{x:?} {y:?}\n"))
        .collect();
    let start_file = dir.join("start.txt");
    std::fs::write(&start_file, start).unwrap();
    let optimised = dir.join("optimised.txt");
    let o = jaggies(
        &[
            "optimize",
            "--start",
            start_file.to_str().unwrap(),
            "--evaluations",
            "400",
            "--seed",
            "2",
            "--out",
            optimised.to_str().unwrap(),
        ],
        "",
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
    let build = ["atlas", "build", "--dir", d, "--sizes", "12", "--budget", "400", "--seed", "2", "--start", "split"];
    let o = jaggies(&build, "");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
    let entry = std::fs::read_to_string(dir.join("halfplane/n012.txt")).unwrap();
    assert_eq!(points_of(&entry), points_of(&std::fs::read_to_string(&optimised).unwrap()));
    assert!(header(&entry, "method").starts_with("the entry for n/4 points split in fours"), "{entry}");
    let coarse_value = header(&std::fs::read_to_string(dir.join("halfplane/n003.txt")).unwrap(), "value");
    assert!(header(&entry, "method").ends_with(&format!("; the start split the 3-point entry of value {coarse_value}")));
    assert!(header(&entry, "command").ends_with("--seed 2 --start split"), "{entry}");
    assert_eq!(header(&entry, "budget"), "400 evaluations, then at most 200 of minimax refinement");
    // The same build again is resumed, and the check accepts what it wrote.
    let o = jaggies(&build, "");
    assert!(text(&o).0.contains("already built"), "{}", text(&o).0);
    let o = jaggies(&["atlas", "check", "--dir", d], "");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
    // Without the n/4 entry in the directory, the binary's is split (n = 8: its 2-point entry).
    let o = jaggies(&["atlas", "build", "--dir", d, "--sizes", "8", "--budget", "50", "--start", "split"], "");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
    // Sizes a split start cannot serve are refused, naming why.
    for (sizes, why) in [("10", "divisible by 4"), ("260", "entry for 65 points")] {
        let o = jaggies(&["atlas", "build", "--dir", d, "--sizes", sizes, "--budget", "50", "--start", "split"], "");
        assert_eq!(o.status.code(), Some(2), "--sizes {sizes}");
        assert!(text(&o).1.contains(why), "{}", text(&o).1);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_split_entry_whose_coarse_entry_changed_is_named_by_check_and_by_the_build_that_changed_it() {
    let dir = temporary_atlas("stale-split");
    let d = dir.to_str().unwrap();
    // A weak 3-point entry (one evaluation, no refinement: 0.5), and a 12-point entry split from it.
    let weak = ["--sizes", "3", "--budget", "1", "--refinement", "0"];
    let split = ["--sizes", "12", "--budget", "400", "--seed", "2", "--start", "split"];
    for args in [&weak[..], &split[..]] {
        let o = jaggies(&[&["atlas", "build", "--dir", d][..], args].concat(), "");
        assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
    }
    let o = jaggies(&["atlas", "check", "--dir", d], "");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
    assert!(!text(&o).1.contains("note:"), "a split entry of the entry as it stands: {}", text(&o).1);
    let coarse = dir.join("halfplane/n003.txt");
    let old = header(&std::fs::read_to_string(&coarse).unwrap(), "value");
    // A longer build of the coarse size finds a better 3-point entry.
    let o = jaggies(&["atlas", "build", "--dir", d, "--sizes", "3", "--budget", "20000", "--refinement", "0"], "");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
    let new = header(&std::fs::read_to_string(&coarse).unwrap(), "value");
    assert_ne!(old, new, "{}", text(&o).0);
    let note = format!(
        "note: {}: its start split the 3-point entry of value {old}, and that entry is now {new}: its command would \
         make another set",
        dir.join("halfplane/n012.txt").display()
    );
    assert!(text(&o).1.contains(&note), "{}", text(&o).1);
    // The check says it too, and still passes: the 12-point entry's value is its points'.
    let o = jaggies(&["atlas", "check", "--dir", d], "");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
    assert!(text(&o).1.contains(&note), "{}", text(&o).1);
    // A build of other sizes does not repeat it.
    let o = jaggies(&["atlas", "build", "--dir", d, "--sizes", "2", "--budget", "50"], "");
    assert!(!text(&o).1.contains("note:"), "{}", text(&o).1);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn render_with_the_atlas_pattern_uses_the_entry() {
    let dir = temporary_atlas("render");
    for n in ["16", "25"] {
        let out = dir.join(format!("edge-{n}.png"));
        let o = jaggies(
            &[
                "render",
                "halfplane",
                "--pattern",
                "atlas",
                "--spp",
                n,
                "--width",
                "32",
                "--height",
                "16",
                "--json",
                "--out",
                out.to_str().unwrap(),
            ],
            "",
        );
        assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
        let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let entry = entry_text(&format!("halfplane/n0{n}.txt"));
        assert_eq!(json["discrepancy"].as_f64().unwrap().to_string(), header(&entry, "value"), "n = {n}");
    }
    let o = jaggies(
        &["render", "halfplane", "--pattern", "atlas", "--spp", "300", "--out", dir.join("x.png").to_str().unwrap()],
        "",
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).1.contains("no entry for 300 samples per pixel"));
}

#[test]
fn the_json_export_is_the_atlas_exactly() {
    let o = jaggies(&["atlas", "export", "--format", "json"], "");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let entries = json["entries"].as_array().unwrap();
    assert_eq!(entries.len(), SIZES.len());
    for e in entries {
        let n = e["n"].as_u64().unwrap();
        let file = entry_text(&format!("halfplane/n{n:03}.txt"));
        assert_eq!(e["exact"], header(&file, "exact"));
        let points: Vec<String> = e["points"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| {
                format!(
                    "{} {}",
                    jaggies::text::format_coordinate(p[0].as_f64().unwrap()),
                    jaggies::text::format_coordinate(p[1].as_f64().unwrap())
                )
            })
            .collect();
        let file_points: Vec<&str> = file.lines().filter(|l| !l.starts_with('#')).collect();
        assert_eq!(points, file_points, "n = {n}");
    }
}

/// The C header compiles, and a program that includes it reads back every set as the atlas's
/// points rounded to float.
#[test]
fn the_c_header_compiles_and_holds_the_sets_as_floats() {
    let dir = temporary_atlas("c-export");
    let header_path = dir.join("jaggies_atlas.h");
    let o = jaggies(&["atlas", "export", "--format", "c", "--out", header_path.to_str().unwrap()], "");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
    let program = dir.join("print.c");
    std::fs::write(
        &program,
        "#include <stdio.h>\n#include \"jaggies_atlas.h\"\nint main(void) {\n  for (int k = 0; k < JAGGIES_ATLAS_COUNT; k++)\n    for (int i = 0; i < JAGGIES_ATLAS_SIZES[k]; i++)\n      printf(\"%d %.9g %.9g\\n\", JAGGIES_ATLAS_SIZES[k], JAGGIES_ATLAS_POINTS[JAGGIES_ATLAS_OFFSETS[k] + i][0], JAGGIES_ATLAS_POINTS[JAGGIES_ATLAS_OFFSETS[k] + i][1]);\n  return 0;\n}\n",
    )
    .unwrap();
    let binary = dir.join("print");
    let cc = std::process::Command::new("cc")
        .args(["-std=c99", "-Wall", "-Werror", "-o"])
        .arg(&binary)
        .arg(&program)
        .output()
        .expect("a C compiler (cc)");
    assert!(cc.status.success(), "{}", String::from_utf8_lossy(&cc.stderr));
    let printed = String::from_utf8(std::process::Command::new(&binary).output().unwrap().stdout).unwrap();
    let mut lines = printed.lines();
    for n in SIZES {
        let file = entry_text(&format!("halfplane/n{n:03}.txt"));
        for point in file.lines().filter(|l| !l.starts_with('#')) {
            let (x, y) = point.split_once(' ').unwrap();
            let line = lines.next().unwrap();
            let fields: Vec<&str> = line.split(' ').collect();
            assert_eq!(fields[0], n.to_string());
            for (field, exact) in [(fields[1], x), (fields[2], y)] {
                assert_eq!(field.parse::<f32>().unwrap(), exact.parse::<f64>().unwrap() as f32, "n = {n}: {line}");
            }
        }
    }
    assert!(lines.next().is_none());
}

#[test]
fn every_size_up_to_64_has_a_checked_pool_and_render_draws_from_it() {
    for n in 1..=64 {
        let path = repository_atlas().join(format!("pools/halfplane/n{n:03}.json"));
        let pool: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        assert!(pool["members"].as_array().unwrap().len() >= 16, "n = {n}");
    }
    // (`atlas check` above verifies every member exactly.) A member edited by hand is caught.
    let dir = temporary_atlas("pool");
    std::fs::copy(repository_atlas().join("halfplane/n016.txt"), dir.join("halfplane/n016.txt")).unwrap();
    std::fs::create_dir_all(dir.join("pools/halfplane")).unwrap();
    let original = std::fs::read_to_string(repository_atlas().join("pools/halfplane/n016.json")).unwrap();
    let mut pool: serde_json::Value = serde_json::from_str(&original).unwrap();
    pool["members"][3]["points"][0][0] = serde_json::json!(0.999);
    std::fs::write(dir.join("pools/halfplane/n016.json"), pool.to_string()).unwrap();
    let o = jaggies(&["atlas", "check", "--dir", dir.to_str().unwrap()], "");
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).1.contains("pools/halfplane/n016.json: member 3"), "{}", text(&o).1);

    let out = dir.join("pool.png");
    let o = jaggies(
        &[
            "render",
            "halfplane",
            "--pattern",
            "atlas",
            "--per-pixel",
            "pool",
            "--spp",
            "16",
            "--width",
            "32",
            "--height",
            "16",
            "--json",
            "--out",
            out.to_str().unwrap(),
        ],
        "",
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
    assert!(out.is_file());
}

#[test]
fn a_pool_run_better_than_its_entry_becomes_the_entry_that_atlas_build_writes() {
    // A weak entry (20 evaluations), then a pool whose runs have 3,000 each.
    let dir = temporary_atlas("pool-promotes");
    let d = dir.to_str().unwrap();
    let o = jaggies(&["atlas", "build", "--dir", d, "--sizes", "8", "--budget", "20", "--seed", "1"], "");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
    let weak = std::fs::read_to_string(dir.join("halfplane/n008.txt")).unwrap();
    let o =
        jaggies(&["atlas", "pool", "--dir", d, "--sizes", "8", "--runs", "2", "--budget", "3000", "--seed", "3"], "");
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(out.contains("one of the pool's runs is better"), "{out}");
    let promoted = std::fs::read_to_string(dir.join("halfplane/n008.txt")).unwrap();
    let value = |entry: &str| header(entry, "value").parse::<f64>().unwrap();
    assert!(value(&promoted) < value(&weak), "{} not below {}", value(&promoted), value(&weak));
    // The promoted entry is what its own command writes into an empty atlas, byte for byte.
    assert_its_command_writes_it(&promoted, "halfplane/n008.txt", "pool-promotes-rebuilt");
    // The pool is around the new entry, and the atlas checks.
    let pool: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("pools/halfplane/n008.json")).unwrap()).unwrap();
    assert_eq!(pool["best"].as_f64(), Some(value(&promoted)));
    let o = jaggies(&["atlas", "check", "--dir", d], "");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o).1);
    // Put the weak entry back under the pool, claiming to be the best: the check names the
    // member below it.
    std::fs::write(dir.join("halfplane/n008.txt"), &weak).unwrap();
    let mut pool = pool;
    pool["best"] = serde_json::json!(value(&weak));
    std::fs::write(dir.join("pools/halfplane/n008.json"), pool.to_string()).unwrap();
    let o = jaggies(&["atlas", "check", "--dir", d], "");
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o).1.contains("pools/halfplane/n008.json: member 0") && text(&o).1.contains("below the entry's"),
        "{}",
        text(&o).1
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_entry_that_is_not_a_regular_file_is_refused_not_read_or_replaced() {
    let dir = temporary_atlas("fifo");
    let d = dir.to_str().unwrap();
    let fifo = dir.join("halfplane/n009.txt");
    assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    // Were the FIFO read, the reader would block until a writer came: this one comes and closes
    // at once, so a regression fails on its message instead of hanging.
    let writer = fifo.clone();
    std::thread::spawn(move || while std::fs::OpenOptions::new().write(true).open(&writer).is_ok() {});
    let commands: [&[&str]; 4] = [
        &["atlas", "build", "--sizes", "9", "--budget", "30"],
        &["atlas", "pool", "--sizes", "9", "--runs", "1", "--budget", "30"],
        &["atlas", "check"],
        &["best", "-n", "9"],
    ];
    for command in commands {
        let mut arguments = command.to_vec();
        arguments.extend(["--dir", d]);
        let o = jaggies(&arguments, "");
        let (_, err) = text(&o);
        assert_eq!(o.status.code(), Some(2), "{command:?}: {err}");
        assert!(err.contains("halfplane/n009.txt: not a regular file"), "{command:?}: {err}");
        use std::os::unix::fs::FileTypeExt;
        assert!(std::fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo(), "{command:?} replaced the FIFO");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn every_half_plane_entry_is_below_every_generators_mean_and_at_or_below_the_grid() {
    // The generators are drawn and measured afresh here (4 seeds each; docs/atlas.md uses 16).
    let report =
        jaggies_studies::atlas::report(&repository_atlas(), jaggies::Measure::HalfPlane, 4, &jaggies::progress::Quiet)
            .unwrap();
    assert_eq!(report.rows.len(), SIZES.len());
    assert!(report.failures().is_empty(), "not below every mean, or above the grid, at n = {:?}", report.failures());
}

/// The prefix lines of a progressive sequence's header: (k, D, atlas value).
fn prefix_claims(text: &str) -> Vec<(usize, String, String)> {
    text.lines()
        .filter_map(|l| l.strip_prefix("# prefix "))
        .filter(|l| !l.starts_with('k'))
        .map(|l| {
            let (k, rest) = l.split_once(": ").unwrap();
            let (value, rest) = rest.split_once(" (").unwrap();
            let (atlas, _) = rest.split_once(", ").unwrap();
            (k.parse().unwrap(), value.to_string(), atlas.to_string())
        })
        .collect()
}

/// Every prefix's claimed value against the brute force (or the angular sweep past 24 points) on
/// the first k points, and every atlas value against `jaggies best`.
fn assert_prefixes_recount(text: &str, context: &str) {
    let points: Vec<&str> = text.lines().filter(|l| !l.starts_with('#') && !l.trim().is_empty()).collect();
    let claims = prefix_claims(text);
    assert_eq!(claims.len(), points.len(), "{context}: one claim per prefix");
    for (k, value, atlas) in claims {
        let prefix = points[..k].join("\n") + "\n";
        let algorithm = if k <= 24 { "brute" } else { "angular" };
        let o = jaggies(&["discrepancy", "--algorithm", algorithm], &prefix);
        assert_eq!(String::from_utf8(o.stdout).unwrap().trim(), value, "{context}: prefix {k}");
        let best = jaggies(&["best", "-n", &k.to_string()], "");
        assert_eq!(header(&String::from_utf8(best.stdout).unwrap(), "value"), atlas, "{context}: atlas at {k}");
    }
}

#[test]
fn a_progressive_sequence_reports_every_prefix_exactly_against_the_atlas_and_reproduces() {
    let dir = temporary_atlas("progressive");
    let (out, report) = (dir.join("sequence.txt"), dir.join("report"));
    std::fs::create_dir_all(&report).unwrap();
    let args = ["atlas", "progressive", "-n", "14", "--moves", "400", "--seed", "3"];
    let mut with_files = args.to_vec();
    with_files.extend(["--out", out.to_str().unwrap(), "--report", report.to_str().unwrap()]);
    let o = jaggies(&with_files, "");
    let (stdout, err) = text(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(stdout.contains("14 points; worst prefix"), "{stdout}");
    let written = std::fs::read_to_string(&out).unwrap();
    assert_prefixes_recount(&written, "-n 14");
    // The same seed, the same sequence: to standard output this time.
    assert_eq!(text(&jaggies(&args, "")).0, written);
    let md = std::fs::read_to_string(report.join("progressive.md")).unwrap();
    assert!(md.contains("| progressive (this) |") && md.contains("| 14 |"), "{md}");
    assert!(std::fs::read(report.join("progressive.png")).unwrap().starts_with(b"\x89PNG"));
    // Past the atlas's sizes: a clear error, and no file.
    let missing = dir.join("never.txt");
    let o = jaggies(&["atlas", "progressive", "-n", "65", "--out", missing.to_str().unwrap()], "");
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).1.contains("-n: ") && text(&o).1.contains("65"), "{}", text(&o).1);
    assert!(!missing.exists());
}

#[test]
fn the_documented_progressive_sequence_is_what_its_header_claims() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/progressive.txt");
    let text = std::fs::read_to_string(&path).unwrap();
    assert_prefixes_recount(&text, "docs/progressive.txt");
}

/// `printed`, a number as the pages print it (a few significant digits), is `value` rounded: it is
/// within half a unit of its last digit.
fn assert_printed(printed: &str, value: f64, context: &str) {
    let number: f64 = printed.parse().unwrap_or_else(|_| panic!("{context}: {printed:?} is not a number"));
    let digits = printed.trim_start_matches(['0', '.']).chars().filter(char::is_ascii_digit).count() as i32;
    let unit = 10f64.powi(number.log10().floor() as i32 - digits + 1);
    assert!((number - value).abs() <= 0.5 * unit * (1.0 + 1e-9), "{context}: {printed} printed for {value}");
}

/// The cells of the markdown table rows of `page` whose first cell is `first` (any, for `None`).
fn rows<'a>(page: &'a str, first: Option<&str>) -> Vec<Vec<&'a str>> {
    page.lines()
        .filter(|l| l.starts_with("| "))
        .map(|l| l.trim_matches('|').split('|').map(str::trim).collect::<Vec<_>>())
        .filter(|cells| first.is_none_or(|f| cells[0] == f))
        .collect()
}

/// The value in the header of the half-plane entry of `n` points.
fn entry_value(n: usize) -> f64 {
    header(&entry_text(&format!("halfplane/n{n:03}.txt")), "value").parse().unwrap()
}

#[test]
fn the_committed_pages_show_the_atlas_as_it_is() {
    // docs/atlas.md: each size's value and c = D·n^(3/4), against the entry's header.
    let page = std::fs::read_to_string(repository_atlas().join("../docs/atlas.md")).unwrap();
    let table: Vec<Vec<&str>> =
        rows(&page, None).into_iter().filter(|cells| cells[0].parse::<usize>().is_ok()).collect();
    assert_eq!(table.len(), SIZES.len(), "docs/atlas.md: one row per size");
    for cells in table {
        let n: usize = cells[0].parse().unwrap();
        let value = entry_value(n);
        assert_printed(cells[1], value, &format!("docs/atlas.md, n = {n}"));
        assert_printed(cells[2], value * (n as f64).powf(0.75), &format!("docs/atlas.md, c at n = {n}"));
    }
    // docs/demo/report.md: the atlas's 16-point set, and the mean over its pool, in every scene.
    let report = std::fs::read_to_string(repository_atlas().join("../docs/demo/report.md")).unwrap();
    let pool: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(repository_atlas().join("pools/halfplane/n016.json")).unwrap())
            .unwrap();
    let members = pool["members"].as_array().unwrap();
    let pool_mean = members.iter().map(|m| m["value"].as_f64().unwrap()).sum::<f64>() / members.len() as f64;
    let (sets, pools) = (rows(&report, Some("atlas (n = 16)")), rows(&report, Some("atlas (n = 16), pool per pixel")));
    assert!(!sets.is_empty() && sets.len() == pools.len(), "docs/demo/report.md: the atlas's rows");
    for cells in sets {
        assert_printed(cells[1], entry_value(16), "docs/demo/report.md, the atlas's set");
    }
    for cells in pools {
        assert_printed(cells[1], pool_mean, "docs/demo/report.md, the atlas's pool");
    }
}
