//! The command line attacked as a new user would: pipes closed early, a full disk, absurd thread
//! counts, output paths that are symlinks, hard links, devices or missing directories, interrupted
//! runs, byte-order marks, negative numbers, options that would do nothing. Every case ends in
//! the documented exit code with a clear message, and never loses data or leaves a partial file.

use std::io::{BufRead, BufReader, Read, Write};
use std::os::unix::fs::{MetadataExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_jaggies"))
}

fn run(args: &[&str], stdin: &str) -> Output {
    let mut child =
        bin().args(args).stdin(Stdio::piped()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    let _ = child.stdin.take().unwrap().write_all(stdin.as_bytes());
    child.wait_with_output().unwrap()
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).to_string()
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("jaggies-robustness-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().to_string()).collect();
    names.sort();
    names
}

const GRID_2: &str = "0.25 0.25\n0.25 0.75\n0.75 0.25\n0.75 0.75\n";

#[test]
fn a_closed_pipe_ends_quietly() {
    // `jaggies sample random -n 100000 | head -1` was reported as an internal panic.
    let mut child =
        bin().args(["sample", "random", "-n", "100000"]).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap()).read_line(&mut first).unwrap();
    // The reader is dropped here, closing the pipe.
    let mut err = String::new();
    child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
    let status = child.wait().unwrap();
    assert!(first.starts_with('#'), "{first}");
    assert_eq!(status.code(), Some(0), "{err}");
    assert!(err.is_empty(), "nothing on standard error: {err}");
}

#[test]
fn a_full_disk_is_a_plain_cannot_write_error() {
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
    let o = bin().args(["sample", "grid", "-n", "1000"]).stdout(full).stderr(Stdio::piped()).output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    let err = text(&o.stderr);
    assert!(err.contains("cannot write") && !err.contains("panicked"), "{err}");
    // And for an output file on a full device, streamed (a device is never replaced).
    let o = run(&["sample", "grid", "-n", "1000", "--out", "/dev/full"], "");
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o.stderr).contains("cannot write"), "{}", text(&o.stderr));
}

#[test]
fn absurd_thread_counts_are_refused_at_once() {
    let o = run(&["--threads", "100000", "discrepancy"], GRID_2);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("at most"), "{}", text(&o.stderr));
}

#[test]
fn output_through_a_symlink_writes_its_target_and_keeps_its_mode() {
    let dir = temp_dir("symlink");
    let target = dir.join("target.txt");
    std::fs::write(&target, "old\n").unwrap();
    std::fs::set_permissions(&target, std::fs::Permissions::from_mode(0o600)).unwrap();
    let link = dir.join("link.txt");
    std::os::unix::fs::symlink("target.txt", &link).unwrap();
    let o = run(&["sample", "grid", "-n", "4", "--out", link.to_str().unwrap()], "");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink(), "the link stays a link");
    let written = std::fs::read_to_string(&target).unwrap();
    assert!(written.contains("0.25 0.25"), "{written}");
    assert_eq!(std::fs::metadata(&target).unwrap().permissions().mode() & 0o777, 0o600, "the mode is kept");
    assert_eq!(entries(&dir), ["link.txt", "target.txt"], "no temporary file left");
}

#[test]
fn output_to_a_hard_linked_file_keeps_the_links() {
    let dir = temp_dir("hardlink");
    let first = dir.join("a.txt");
    std::fs::write(&first, "old\n").unwrap();
    let second = dir.join("b.txt");
    std::fs::hard_link(&first, &second).unwrap();
    let o = run(&["sample", "grid", "-n", "4", "--out", first.to_str().unwrap()], "");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert_eq!(std::fs::read_to_string(&second).unwrap(), std::fs::read_to_string(&first).unwrap());
    assert!(std::fs::read_to_string(&second).unwrap().contains("0.75 0.75"));
    assert_eq!(std::fs::metadata(&first).unwrap().nlink(), 2);
}

#[test]
fn output_to_dev_stdout_prints_and_replaces_nothing() {
    // As root, `--out /dev/stdout` replaced the device node with a regular file.
    let o = run(&["sample", "grid", "-n", "4", "--out", "/dev/stdout"], "");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(text(&o.stdout).contains("0.75 0.75"));
    assert!(std::fs::metadata("/dev/null").unwrap().file_type().is_char_device_like());
    let o = run(&["sample", "grid", "-n", "4", "--out", "/dev/null"], "");
    assert_eq!(o.status.code(), Some(0));
    assert!(std::fs::metadata("/dev/null").unwrap().file_type().is_char_device_like(), "/dev/null is still a device");
}

trait CharDevice {
    fn is_char_device_like(&self) -> bool;
}

impl CharDevice for std::fs::FileType {
    fn is_char_device_like(&self) -> bool {
        std::os::unix::fs::FileTypeExt::is_char_device(self)
    }
}

#[test]
fn a_bad_output_path_is_refused_before_any_work() {
    // 100 million candidates would take hours: the refusal comes first.
    for out in ["/no/such/directory/best.txt", "/"] {
        let o = run(&["search", "--kind", "jittered", "-n", "16", "--candidates", "100000000", "--out", out], "");
        assert_eq!(o.status.code(), Some(2), "{out}: {}", text(&o.stderr));
        assert!(text(&o.stderr).contains(out.trim_end_matches('/')), "{}", text(&o.stderr));
    }
    let o = run(&["render", "halfplane", "--out", "image.gif"], "");
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn an_interrupted_demo_leaves_no_partial_directory() {
    let dir = temp_dir("demo-interrupted");
    let out = dir.join("demo");
    let mut child = bin()
        .args(["demo", "--out", out.to_str().unwrap(), "--candidates", "200000"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until the work directory exists, then interrupt.
    for _ in 0..200 {
        if !entries(&dir).is_empty() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    assert!(!entries(&dir).is_empty(), "the demo started writing");
    Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    assert!(entries(&dir).is_empty(), "left behind: {:?}", entries(&dir));
}

#[test]
fn render_refuses_zero_candidates_for_searched_patterns() {
    // `--pattern best --candidates 0` panicked; `--pattern optimised --candidates 0` was accepted.
    let dir = temp_dir("render-candidates");
    for pattern in ["best", "optimised"] {
        let out = dir.join("x.png");
        let o = run(
            &["render", "halfplane", "--out", out.to_str().unwrap(), "--pattern", pattern, "--candidates", "0"],
            "",
        );
        assert_eq!(o.status.code(), Some(2), "{pattern}: {}", text(&o.stderr));
        assert!(text(&o.stderr).contains("--candidates"), "{}", text(&o.stderr));
        assert!(!out.exists());
    }
}

#[test]
fn a_pattern_file_needs_no_prefix_and_gives_the_samples_per_pixel() {
    let dir = temp_dir("pattern-file");
    let set = dir.join("nine.txt");
    assert_eq!(run(&["sample", "cmj", "-n", "9", "--out", set.to_str().unwrap()], "").status.code(), Some(0));
    let out = dir.join("x.png");
    let o = Command::new(env!("CARGO_BIN_EXE_jaggies"))
        .current_dir(&dir)
        .args([
            "render",
            "halfplane",
            "--width",
            "16",
            "--height",
            "12",
            "--out",
            "x.png",
            "--pattern",
            "nine.txt",
            "--json",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_str(&text(&o.stdout)).unwrap();
    assert_eq!(v["spp"], 9);
    assert_eq!(v["rays"], 16 * 12 * 9, "an integer, not 1728.0");
    assert!(out.exists());
    let o = run(&["render", "halfplane", "--out", out.to_str().unwrap(), "--pattern", "/no/such/set.txt"], "");
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("/no/such/set.txt"), "{}", text(&o.stderr));
}

#[test]
fn negative_numbers_need_no_equals_sign() {
    let dir = temp_dir("negative");
    let out = dir.join("x.png");
    let o = run(
        &["render", "halfplane", "--width", "8", "--height", "8", "--out", out.to_str().unwrap(), "--edge", "-1,0,-4"],
        "",
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let a = run(&["sample", "random", "-n", "3", "--seed", "-1"], "");
    let b = run(&["sample", "random", "-n", "3", "--seed", "18446744073709551615"], "");
    assert_eq!(a.status.code(), Some(0), "{}", text(&a.stderr));
    assert_eq!(
        text(&a.stdout).lines().skip(1).collect::<Vec<_>>(),
        text(&b.stdout).lines().skip(1).collect::<Vec<_>>()
    );
}

#[test]
fn options_that_would_do_nothing_are_refused() {
    let dir = temp_dir("no-op");
    let out = dir.join("x.png");
    let o = run(&["render", "checkerboard", "--out", out.to_str().unwrap(), "--edge", "1,0,1"], "");
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("--edge"), "{}", text(&o.stderr));
    let o = run(&["arrangement", "--svg", dir.join("a.png").to_str().unwrap()], GRID_2);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains(".svg"), "{}", text(&o.stderr));
}

#[test]
fn a_byte_order_mark_is_read_and_a_huge_line_is_not_echoed() {
    let o = run(&["discrepancy"], &format!("\u{feff}{GRID_2}"));
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert_eq!(text(&o.stdout), "0.25\n");
    let o = run(&["discrepancy"], &format!("0.5 {}\n", "7".repeat(1 << 20)));
    assert_eq!(o.status.code(), Some(2));
    assert!(o.stderr.len() < 300, "{} bytes of error", o.stderr.len());
}

#[test]
fn memory_limits_read_as_people_write_them() {
    // "--memory-limit 1K" reported "0.00 GiB".
    let o = run(&["arrangement", "--memory-limit", "1K"], GRID_2);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("1 KiB"), "{}", text(&o.stderr));
}

#[test]
fn a_picture_too_large_to_draw_is_refused_before_the_work_with_advice() {
    let mut points = String::new();
    for k in 0..5000 {
        points.push_str(&format!("{} {}\n", (k as f64 * 0.618034) % 1.0, k as f64 / 5000.0));
    }
    let o = run(&["arrangement", "--svg", "/tmp/never-written.svg"], &points);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("too many to draw"), "{}", text(&o.stderr));
    assert!(!Path::new("/tmp/never-written.svg").exists());
}

#[test]
fn the_search_header_is_what_discrepancy_reads_back_from_the_file() {
    // 31 of 96 runs wrote a header value that `discrepancy` of the same file did not reproduce.
    let dir = temp_dir("search-header");
    for seed in 0..24 {
        let file = dir.join(format!("best-{seed}.txt"));
        let n = ["9", "16", "25", "40"][seed % 4];
        let o = run(
            &[
                "search",
                "--kind",
                "jittered",
                "-n",
                n,
                "--candidates",
                "50",
                "--seed",
                &seed.to_string(),
                "--out",
                file.to_str().unwrap(),
            ],
            "",
        );
        assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
        let printed = text(&o.stdout).trim().to_string();
        let header = std::fs::read_to_string(&file).unwrap();
        assert!(header.lines().next().unwrap().contains(&format!("discrepancy {printed} ")), "{header}");
        let again = run(&["discrepancy", file.to_str().unwrap()], "");
        assert_eq!(text(&again.stdout).trim(), printed, "seed {seed}");
    }
}

#[test]
fn optimize_starts_from_points_on_the_far_edges() {
    // `optimize --start` refused sets with a point on x = 1 or y = 1, which are valid sample sets.
    let dir = temp_dir("optimize-edges");
    let start = dir.join("start.txt");
    std::fs::write(&start, "1 0.5\n0.5 1\n1 1\n0.2 0.3\n").unwrap();
    let o = run(&["optimize", "--start", start.to_str().unwrap(), "--evaluations", "50", "--json"], "");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
}

#[test]
fn help_lists_the_choices_and_says_what_the_seed_is() {
    let o = run(&["discrepancy", "--help"], "");
    let help = text(&o.stdout);
    assert!(help.contains("brute") && help.contains("angular") && help.contains("arrangement"), "{help}");
    let o = run(&["sample", "--help"], "");
    let help = text(&o.stdout);
    assert!(help.contains("--seed") && help.contains("random choices"), "{help}");
    assert!(help.contains("poisson"), "{help}");
}

#[test]
fn a_long_brute_force_run_warns_first() {
    let mut child = bin()
        .args(["discrepancy", "--algorithm", "brute"])
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut points = String::new();
    for k in 0..5000 {
        points.push_str(&format!("{} {}\n", (k as f64 * 0.618034) % 1.0, k as f64 / 5000.0));
    }
    child.stdin.take().unwrap().write_all(points.as_bytes()).unwrap();
    let mut line = String::new();
    BufReader::new(child.stderr.take().unwrap()).read_line(&mut line).unwrap();
    child.kill().unwrap();
    let _ = child.wait();
    assert!(line.contains("warning") && line.contains("angular"), "{line}");
}
