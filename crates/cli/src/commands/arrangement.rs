//! `jaggies arrangement`: the dual arrangement of a sample set, its counts and levels.

use crate::error::{input, Result};
use crate::input::read_sample_set;
use crate::output::{parse_bytes, peak_rss_bytes, print, print_json, OutputFile};
use crate::progress;
use jaggies::arrangement::Arrangement;
use jaggies_studies::figures::arrangement::arrangement_svg;
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Print a JSON object.
    #[arg(long)]
    pub json: bool,
    /// Also draw the arrangement, vertices coloured by level, beside the points (an .svg file; at
    /// most 200,000 crossings, about 630 points).
    #[arg(long, value_name = "FILE.svg")]
    pub svg: Option<PathBuf>,
    /// Memory the arrangement may use (bytes, or with K, M, G, T); larger sets, or sets that need
    /// more than the machine has free, are refused.
    #[arg(long, value_parser = parse_bytes, default_value = "4G", value_name = "BYTES")]
    pub memory_limit: usize,
    /// The sample set; `-` or nothing for standard input.
    pub file: Option<PathBuf>,
}

/// Above this many crossings a picture is unreadable and the file huge.
const MAX_DRAWN_CROSSINGS: usize = 200_000;

pub fn run(args: &Args) -> Result<()> {
    let set = read_sample_set(args.file.as_deref())?;
    let lines = set.distinct_count();
    // Everything that can be refused is refused before the work: the picture's name and size (at
    // most m(m − 1)/2 crossings), and the memory.
    let svg = match &args.svg {
        Some(path) => {
            if !path.extension().is_some_and(|e| e.eq_ignore_ascii_case("svg")) {
                return Err(input(format!("{}: the picture is SVG; its name must end in .svg", path.display())));
            }
            let bound = lines * lines.saturating_sub(1) / 2;
            if bound > MAX_DRAWN_CROSSINGS {
                return Err(input(format!(
                    "{}: {} points may make {bound} crossings, too many to draw (at most {MAX_DRAWN_CROSSINGS}, about 630 points); \
                     leave out --svg for the counts",
                    path.display(),
                    lines
                )));
            }
            Some(OutputFile::prepare(path)?)
        }
        None => None,
    };
    let start = Instant::now();
    let bar = progress::bar(lines as u64, "building the arrangement");
    let arrangement = Arrangement::build(&set, args.memory_limit, &bar)?;
    bar.finish_and_clear();
    let built = start.elapsed().as_secs_f64();
    let levels = arrangement.levels();
    let seconds = start.elapsed().as_secs_f64();
    let counts = arrangement.counts();
    let (max_level, level_sum) = levels.statistics(&arrangement);
    if let Some(file) = svg {
        file.write(arrangement_svg(&arrangement, &levels, set.points()).as_bytes())?;
    }
    let visits = arrangement.zone_visits();
    let worst_zone = visits.iter().enumerate().skip(1).map(|(i, &v)| v as f64 / i as f64).fold(0.0, f64::max);
    if args.json {
        print_json(&json!({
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
        }))
    } else {
        print(&format!(
            "lines {}\nvertices {}\nedges {}\nfaces {}\nmax_level {max_level}\nlevel_sum {level_sum}\n",
            counts.lines, counts.vertices, counts.edges, counts.faces
        ))
    }
}
