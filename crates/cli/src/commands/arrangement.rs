//! `jaggies arrangement`: the dual arrangement of a sample set, its counts and levels.

use crate::error::{input, Result};
use crate::figures::arrangement::arrangement_svg;
use crate::input::read_sample_set;
use crate::output::{parse_bytes, peak_rss_bytes, write_atomically};
use jaggies::arrangement::{levels::levels, Arrangement};
use jaggies::sample_set::Distinct;
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Print a JSON object.
    #[arg(long)]
    pub json: bool,
    /// Also draw the arrangement, vertices coloured by level, beside the points (SVG).
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    /// Memory the arrangement may use (bytes, or with K, M, G, T); larger sets are refused.
    #[arg(long, value_parser = parse_bytes, default_value = "4G")]
    pub memory_limit: usize,
    /// The sample set; `-` or nothing for standard input.
    pub file: Option<PathBuf>,
}

/// Above this many crossings a picture is unreadable and the file huge.
const MAX_DRAWN_CROSSINGS: usize = 200_000;

pub fn run(args: &Args) -> Result<()> {
    let set = read_sample_set(args.file.as_deref())?;
    let d = Distinct::new(set.points());
    let estimated = Arrangement::estimated_bytes(d.len());
    if estimated > args.memory_limit {
        let refusal = jaggies::arrangement::TooLarge { lines: d.len(), estimated_bytes: estimated, limit_bytes: args.memory_limit };
        return Err(input(refusal.to_string()));
    }
    let start = Instant::now();
    let arrangement = Arrangement::from_distinct(&d);
    let built = start.elapsed().as_secs_f64();
    let levels = levels(&arrangement);
    let seconds = start.elapsed().as_secs_f64();
    let counts = arrangement.counts();
    let (max_level, level_sum) = levels.statistics(&arrangement);
    if let Some(path) = &args.svg {
        if counts.vertices > MAX_DRAWN_CROSSINGS {
            return Err(input(format!(
                "{}: {} crossings are too many to draw (at most {MAX_DRAWN_CROSSINGS}, about 630 points)",
                path.display(),
                counts.vertices
            )));
        }
        write_atomically(path, arrangement_svg(&arrangement, &levels, set.points()).as_bytes())?;
    }
    let visits = arrangement.zone_visits();
    let worst_zone = visits.iter().enumerate().skip(1).map(|(i, &v)| v as f64 / i as f64).fold(0.0, f64::max);
    if args.json {
        let out = json!({
            "n": set.len(),
            "lines": counts.lines,
            "vertices": counts.vertices,
            "edges": counts.edges,
            "faces": counts.faces,
            "max_level": max_level,
            "level_sum": level_sum,
            "zone_visits_total": visits.iter().map(|&v| v as u64).sum::<u64>(),
            "zone_visits_per_line_max": worst_zone,
            "arrangement_bytes": arrangement.heap_bytes(),
            "peak_rss_bytes": peak_rss_bytes(),
            "build_seconds": built,
            "seconds": seconds,
        });
        println!("{}", serde_json::to_string_pretty(&out).expect("JSON of numbers"));
    } else {
        println!("lines {}", counts.lines);
        println!("vertices {}", counts.vertices);
        println!("edges {}", counts.edges);
        println!("faces {}", counts.faces);
        println!("max_level {max_level}");
        println!("level_sum {level_sum}");
    }
    Ok(())
}
