//! `jaggies atlas build|check` and `jaggies best`: the atlas of best known sets (the studies
//! crate's `atlas`, the library's `jaggies::atlas`).

use crate::error::{input, Result};
use crate::output::{print, OutputFile};
use crate::progress;
use jaggies::atlas::file_name;
use jaggies::measures::Measure;
use jaggies_studies::atlas::{self as studies_atlas, Budget, Built, SIZES};
use std::path::PathBuf;

#[derive(clap::Subcommand, Debug)]
pub enum Command {
    /// Search each size and write its entry when strictly better than the one there (resumable:
    /// sizes already built with the same budget and seed are skipped).
    Build(BuildArgs),
    /// Re-verify every entry exactly: its value, its exact rational, its name; a half-plane entry
    /// must be at or below the grid. Exit code 2 if any entry is wrong. Also notes each split-start
    /// entry whose n/4 entry has changed since (its command would make another set).
    Check(CheckArgs),
    /// The atlas against the grid and the generators' means: docs/atlas.md and two log-log plots.
    Report(ReportArgs),
    /// The atlas for a renderer: a C/C++ header of float tables, JSON, or a numpy array.
    Export(ExportArgs),
    /// Pools for per-pixel use: for each size, distinct sets within 5% of the entry (its 8
    /// symmetries and those of independent optimisations), in pools/MEASURE/nNNN.json. An
    /// optimisation strictly better than the entry becomes the entry, as `atlas build` with its
    /// seed writes it, and the pool is built around it.
    Pool(PoolArgs),
    /// A progressive sequence: one ordering of N points whose every prefix has a low half-plane
    /// discrepancy, each prefix reported against the atlas at its size.
    Progressive(ProgressiveArgs),
}

#[derive(clap::Args, Debug)]
pub struct ProgressiveArgs {
    /// Points in the sequence (the atlas has references for 1 to 64).
    #[arg(short = 'n', default_value_t = 64)]
    pub n: usize,
    /// Uniform candidates tried for each new point.
    #[arg(long, default_value_t = jaggies::search::progressive::Progressive::default().candidates)]
    pub candidates: usize,
    /// Single-point moves of the climb after the growth.
    #[arg(long, default_value_t = jaggies::search::progressive::Progressive::default().moves)]
    pub moves: usize,
    #[command(flatten)]
    pub seed: crate::args::SeedArg,
    /// Write the sequence (a sample-set file whose header lists every prefix's value) here,
    /// atomically, instead of standard output; the summary goes to standard output.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Also write progressive.md and progressive.png (every prefix against the atlas and the
    /// baselines) into this directory.
    #[arg(long, value_name = "DIR")]
    pub report: Option<PathBuf>,
}

#[derive(clap::Args, Debug)]
pub struct PoolArgs {
    /// The atlas directory.
    #[arg(long, default_value = "atlas")]
    pub dir: PathBuf,
    /// Sizes (lists and ranges a..b); `all` is 1 to 64.
    #[arg(long, default_value = "1..64", value_parser = parse_sizes)]
    pub sizes: Sizes,
    /// Independent optimisations per size.
    #[arg(long, default_value_t = 2)]
    pub runs: u64,
    #[command(flatten)]
    pub search: SearchArgs,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ExportFormat {
    /// A C/C++ header: `JAGGIES_ATLAS_POINTS[total][2]` floats with sizes, offsets and values.
    C,
    /// JSON: every entry with its header and exact points.
    Json,
    /// A numpy .npy array of float64 rows (n, x, y).
    Npy,
}

#[derive(clap::Args, Debug)]
pub struct ExportArgs {
    /// The format.
    #[arg(long, value_enum)]
    pub format: ExportFormat,
    /// Write here (atomically) instead of standard output (required for npy).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Read the atlas from this directory instead of the copy built into the binary.
    #[arg(long)]
    pub dir: Option<PathBuf>,
    /// The measure.
    #[arg(long, default_value = "halfplane", value_parser = crate::commands::discrepancy::measure_parser())]
    pub measure: Measure,
}

#[derive(clap::Args, Debug)]
pub struct ReportArgs {
    /// The atlas directory.
    #[arg(long, default_value = "atlas")]
    pub dir: PathBuf,
    /// Directory for atlas.md, atlas.png, atlas-c.png and atlas-sets.png (atlas-MEASURE.md, ... for
    /// other measures).
    #[arg(long, default_value = "docs")]
    pub out: PathBuf,
    /// Seeds per randomised generator.
    #[arg(long, default_value_t = 16)]
    pub seeds: u64,
    /// The measure.
    #[arg(long, default_value = "halfplane", value_parser = crate::commands::discrepancy::measure_parser())]
    pub measure: Measure,
}

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(subcommand)]
    pub command: Command,
}

/// How `atlas build` and `atlas pool` search: one optimisation's settings, as an entry records
/// them ([`Budget`]).
#[derive(clap::Args, Debug)]
pub struct SearchArgs {
    /// Exact evaluations of each optimisation (per size, and per run of a pool).
    #[arg(long, default_value_t = 100_000)]
    pub budget: usize,
    /// The measure.
    #[arg(long, default_value = "halfplane", value_parser = crate::commands::discrepancy::measure_parser())]
    pub measure: Measure,
    /// The optimiser's rotation symmetry: auto (the strongest), none (the plain annealing),
    /// half-turn, quarter-turn.
    #[arg(long, default_value = "auto", value_parser = crate::commands::search::symmetry_parser())]
    pub symmetry: jaggies::search::Symmetry,
    /// At most this many more exact evaluations per optimisation for the minimax refinement of
    /// its best set (the half-plane measure); 0 for none.
    #[arg(long, default_value_t = jaggies::search::REFINEMENT)]
    pub refinement: usize,
    #[command(flatten)]
    pub seed: crate::args::SeedArg,
}

impl SearchArgs {
    /// The settings as the library's [`Budget`].
    fn budget(&self) -> Budget {
        Budget {
            evaluations: self.budget,
            seed: self.seed.seed,
            measure: self.measure,
            symmetry: self.symmetry,
            refinement: self.refinement,
            start: jaggies::atlas::Start::Cmj,
        }
    }
}

#[derive(clap::Args, Debug)]
pub struct BuildArgs {
    /// The atlas directory (entries are `<measure>/nNNN.txt`).
    #[arg(long, default_value = "atlas")]
    pub dir: PathBuf,
    /// Sizes to build: a list of n and ranges `a..b` (inclusive); `all` is the atlas's 70 sizes.
    #[arg(long, default_value = "all", value_parser = parse_sizes)]
    pub sizes: Sizes,
    #[command(flatten)]
    pub search: SearchArgs,
    /// Optimisations per size, with the seeds `--seed`, `--seed` + 1, …: restarts from new starts.
    /// Each run that beats the entry is written at once, so an interrupted campaign keeps its best
    /// and resumes with `--seed` at the next seed it printed.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    pub restarts: u64,
    /// Where each search starts: cmj (the best of 256 `cmj` sets) or split (the entry for n/4
    /// points, each point split into four; from the atlas directory, else the binary's).
    #[arg(long, default_value = "cmj", value_parser = start_parser())]
    pub start: jaggies::atlas::Start,
}

fn start_parser() -> impl clap::builder::TypedValueParser<Value = jaggies::atlas::Start> {
    use clap::builder::TypedValueParser;
    clap::builder::PossibleValuesParser::new(jaggies::atlas::Start::NAMES)
        .map(|s| s.parse::<jaggies::atlas::Start>().expect("one of the possible values"))
}

#[derive(clap::Args, Debug)]
pub struct CheckArgs {
    /// The atlas directory.
    #[arg(long, default_value = "atlas")]
    pub dir: PathBuf,
}

#[derive(clap::Args, Debug)]
pub struct BestArgs {
    /// Number of points.
    #[arg(short, long)]
    pub n: usize,
    /// The measure.
    #[arg(long, default_value = "halfplane", value_parser = crate::commands::discrepancy::measure_parser())]
    pub measure: Measure,
    /// Read the entry from this atlas directory instead of the copy built into the binary.
    #[arg(long)]
    pub dir: Option<PathBuf>,
    /// Write the entry to this file (atomically) instead of standard output.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Sizes(pub Vec<usize>);

fn parse_sizes(text: &str) -> std::result::Result<Sizes, String> {
    if text == "all" {
        return Ok(Sizes(SIZES.to_vec()));
    }
    let mut sizes = Vec::new();
    for part in text.split(',').map(str::trim) {
        let number = |s: &str| s.parse::<usize>().map_err(|_| format!("'{s}' is not a number of points"));
        match part.split_once("..") {
            Some((a, b)) => {
                let (a, b) = (number(a)?, number(b)?);
                if a > b {
                    return Err(format!("'{part}': the range is empty"));
                }
                sizes.extend(a..=b);
            }
            None => sizes.push(number(part)?),
        }
    }
    if sizes.contains(&0) {
        return Err("a set has at least one point".into());
    }
    sizes.sort_unstable();
    sizes.dedup();
    Ok(Sizes(sizes))
}

pub fn run(args: &Args) -> Result<()> {
    match &args.command {
        Command::Build(a) => build(a),
        Command::Check(a) => check(a),
        Command::Report(a) => report(a),
        Command::Export(a) => export(a),
        Command::Pool(a) => pool(a),
        Command::Progressive(a) => progressive(a),
    }
}

fn progressive(args: &ProgressiveArgs) -> Result<()> {
    use jaggies_studies::figures::painter::Format;
    use jaggies_studies::progressive as studies_progressive;
    let settings = jaggies::search::progressive::Progressive {
        candidates: args.candidates,
        moves: args.moves,
        seed: args.seed.seed,
    };
    // Checked before any work: the references exist, the files can be written.
    studies_progressive::references(args.n)?;
    let out = args.out.as_ref().map(|p| OutputFile::prepare(p)).transpose()?;
    let report_files = match &args.report {
        Some(dir) => Some((
            OutputFile::prepare(&dir.join("progressive.md"))?,
            OutputFile::prepare(&dir.join("progressive.png"))?,
        )),
        None => None,
    };
    let bar = progress::bar((args.n + args.moves) as u64, &format!("a progressive sequence of {} points", args.n));
    let report = studies_progressive::build(args.n, &settings, &bar)?;
    bar.finish_and_clear();
    let mut command =
        format!("jaggies atlas progressive -n {} --candidates {} --moves {}", args.n, args.candidates, args.moves);
    if args.seed.seed != 0 {
        command.push_str(&format!(" --seed {}", args.seed.seed as i64));
    }
    if let Some((md, png)) = report_files {
        let dir = args.report.as_ref().expect("files only with a directory");
        md.write(report.markdown(&format!("{command} --report {}", dir.display()), "progressive").as_bytes())?;
        png.write(&report.plot(Format::Png))?;
    }
    let text = report.text(&command);
    match out {
        Some(file) => {
            file.write(text.as_bytes())?;
            let (worst, at, mean) =
                studies_progressive::worst_and_mean(&report.sequence.prefix_values, &report.references);
            print(&format!(
                "{}: {} points; worst prefix {worst:.4} times the atlas (k = {at}), mean {mean:.4}\n",
                args.out.as_ref().expect("a file only with a path").display(),
                args.n
            ))
        }
        None => print(&text),
    }
}

fn build(args: &BuildArgs) -> Result<()> {
    let first = Budget { start: args.start, ..args.search.budget() };
    if first.evaluations == 0 {
        return Err(input("--budget: at least one evaluation"));
    }
    let directory = args.dir.join(first.measure.name());
    std::fs::create_dir_all(&directory).map_err(|e| input(format!("{}: cannot create: {e}", directory.display())))?;
    let units = args.sizes.0.len() as u64 * args.restarts * first.most_evaluations() as u64;
    let bar = progress::bar(units, "building the atlas");
    for &n in &args.sizes.0 {
        jaggies::sampling::check_points(n)?;
        let path = args.dir.join(file_name(first.measure, n));
        // What each run reached, for the campaign's summary, and the entry after the last run.
        let mut reached = Vec::new();
        let mut last = None;
        for restart in 0..args.restarts {
            // Seeds print as the signed integers `--seed` takes, so a printed seed can be passed back.
            let budget = Budget { seed: first.seed.wrapping_add(restart), ..first };
            let run = if args.restarts > 1 { format!(" (seed {})", budget.seed as i64) } else { String::new() };
            bar.set_message(format!("building the atlas: n = {n}{run}"));
            // The run's line, the value it reached, and the entry after it.
            let (line, found, entry) = match studies_atlas::build(&args.dir, n, &budget, &bar)? {
                Built::Better { entry, previous } => {
                    OutputFile::prepare(&path)?.write(entry.to_text().as_bytes())?;
                    let was = previous.map_or_else(|| "(new)".to_string(), |p| format!("(was {p})"));
                    (format!("{}{run}: {} {was}\n", path.display(), entry.value), entry.value, entry)
                }
                Built::Kept { entry, found } => (
                    format!("{}{run}: {} kept (the search found {found})\n", path.display(), entry.value),
                    found,
                    entry,
                ),
                Built::Skipped { entry } => {
                    jaggies::Progress::advance(&bar, budget.most_evaluations() as u64);
                    // The entry is this run's result: the same budget and seed give the same set.
                    let line =
                        format!("{}{run}: {} (already built with this budget and seed)\n", path.display(), entry.value);
                    (line, entry.value, entry)
                }
            };
            reached.push(found);
            last = Some(entry);
            // Each run's line as it ends, so that a long campaign's log is never lost.
            bar.suspend(|| print(&line))?;
        }
        if let (true, Some(entry)) = (args.restarts > 1, last) {
            reached.sort_by(f64::total_cmp);
            let line = format!(
                "{}: {} runs, median {}, best {}; the entry is {} (seed {})\n",
                path.display(),
                reached.len(),
                median(&reached),
                reached[0],
                entry.value,
                entry.seed as i64
            );
            bar.suspend(|| print(&line))?;
        }
    }
    bar.finish_and_clear();
    // A better entry here changes what the split entries made from it would start from.
    note_stale_splits(&args.dir, Some(&args.sizes.0))
}

/// Notes on standard error the split entries of `dir` that their commands no longer reproduce
/// ([`studies_atlas::stale_splits`]); `only_from` as there.
fn note_stale_splits(dir: &std::path::Path, only_from: Option<&[usize]>) -> Result<()> {
    let notes = studies_atlas::stale_splits(dir, only_from).map_err(|e| input(format!("{}: {e}", dir.display())))?;
    for (name, note) in notes {
        eprintln!("note: {}: {note}", dir.join(name).display());
    }
    Ok(())
}

/// The median of sorted values: the middle one, or the mean of the middle two.
fn median(sorted: &[f64]) -> f64 {
    let half = sorted.len() / 2;
    if sorted.len() % 2 == 1 {
        sorted[half]
    } else {
        (sorted[half - 1] + sorted[half]) / 2.0
    }
}

fn check(args: &CheckArgs) -> Result<()> {
    let checked = studies_atlas::check_dir(&args.dir).map_err(|e| input(format!("{}: {e}", args.dir.display())))?;
    if checked.is_empty() {
        return Err(input(format!("{}: no atlas entries (<measure>/nNNN.txt)", args.dir.display())));
    }
    let wrong: Vec<String> = checked
        .iter()
        .filter_map(|c| c.outcome.as_ref().err().map(|e| format!("{}: {e}", args.dir.join(&c.name).display())))
        .collect();
    if !wrong.is_empty() {
        return Err(input(format!(
            "{} of {} atlas entries are wrong:\n{}",
            wrong.len(),
            checked.len(),
            wrong.join("\n")
        )));
    }
    print(&format!("{} atlas entries and pools checked exactly: all correct\n", checked.len()))?;
    note_stale_splits(&args.dir, None)
}

pub fn best(args: &BestArgs) -> Result<()> {
    let name = file_name(args.measure, args.n);
    let entry = match &args.dir {
        Some(dir) => studies_atlas::read(dir, args.measure, args.n)
            .ok_or_else(|| input(format!("{}: no such entry", dir.join(&name).display())))?,
        None => studies_atlas::embedded(args.measure, args.n).ok_or_else(|| {
            input(format!(
                "the atlas has no {} entry for n = {} (its sizes: {})",
                args.measure,
                args.n,
                studies_atlas::describe_sizes(&studies_atlas::embedded_sizes(args.measure))
            ))
        })?,
    }
    .map_err(|e| input(format!("{name}: {e}")))?;
    let text = entry.to_text();
    match &args.out {
        Some(path) => OutputFile::prepare(path)?.write(text.as_bytes()),
        None => print(&text),
    }
}

fn report(args: &ReportArgs) -> Result<()> {
    use jaggies_studies::figures::painter::Format;
    // docs/atlas.md for the half-plane measure, docs/atlas-star.md (and so on) for the others.
    let stem = match args.measure {
        Measure::HalfPlane => "atlas".to_string(),
        m => format!("atlas-{m}"),
    };
    let (md, png, png_c, sets) = (
        args.out.join(format!("{stem}.md")),
        args.out.join(format!("{stem}.png")),
        args.out.join(format!("{stem}-c.png")),
        args.out.join(format!("{stem}-sets.png")),
    );
    let files = [
        OutputFile::prepare(&md)?,
        OutputFile::prepare(&png)?,
        OutputFile::prepare(&png_c)?,
        OutputFile::prepare(&sets)?,
    ];
    let units = SIZES.len() as u64 * (1 + (studies_atlas::COMPARED.len() as u64 - 1) * args.seeds.max(1));
    let bar = progress::bar(units, "comparing the atlas with the generators");
    let report = studies_atlas::report(&args.dir, args.measure, args.seeds, &bar)?;
    bar.finish_and_clear();
    if report.rows.is_empty() {
        return Err(input(format!("{}: no {} entries", args.dir.display(), args.measure)));
    }
    let command = format!(
        "jaggies atlas report --dir {} --out {} --seeds {} --measure {}",
        args.dir.display(),
        args.out.display(),
        args.seeds,
        args.measure
    );
    let [md_file, png_file, png_c_file, sets_file] = files;
    md_file.write(report.markdown(&command, &stem).as_bytes())?;
    png_file.write(&report.plot(Format::Png, false))?;
    png_c_file.write(&report.plot(Format::Png, true))?;
    sets_file.write(&report.thumbnails())?;
    let failures = report.failures();
    print(&format!(
        "{}: {} entries; {}\n",
        md.display(),
        report.rows.len(),
        if failures.is_empty() {
            "every one below every generator's mean and at or below the grid".to_string()
        } else {
            format!("not below every generator's mean at n = {failures:?}")
        }
    ))
}

fn export(args: &ExportArgs) -> Result<()> {
    if args.format == ExportFormat::Npy && args.out.is_none() {
        return Err(input("--format npy: a binary array; give --out FILE.npy"));
    }
    let out = args.out.as_deref().map(OutputFile::prepare).transpose()?;
    let entries = studies_atlas::entries(args.dir.as_deref(), args.measure)?;
    if entries.is_empty() {
        return Err(input(format!("the atlas has no {} entries", args.measure)));
    }
    let bytes = match args.format {
        ExportFormat::C => studies_atlas::export_c(&entries).into_bytes(),
        ExportFormat::Json => studies_atlas::export_json(&entries).into_bytes(),
        ExportFormat::Npy => studies_atlas::export_npy(&entries),
    };
    match out {
        Some(file) => file.write(&bytes),
        None => print(&String::from_utf8(bytes).expect("the text formats are UTF-8")),
    }
}

fn pool(args: &PoolArgs) -> Result<()> {
    let budget = args.search.budget();
    let directory = args.dir.join("pools").join(budget.measure.name());
    std::fs::create_dir_all(&directory).map_err(|e| input(format!("{}: cannot create: {e}", directory.display())))?;
    let units = args.sizes.0.len() as u64 * args.runs * budget.most_evaluations() as u64;
    let bar = progress::bar(units.max(1), "building the pools");
    for &n in &args.sizes.0 {
        bar.set_message(format!("building the pools: n = {n}"));
        let best = studies_atlas::read(&args.dir, budget.measure, n)
            .ok_or_else(|| {
                input(format!("{}: no entry to pool around", args.dir.join(file_name(budget.measure, n)).display()))
            })?
            .map_err(|e| input(format!("{}: {e}", args.dir.join(file_name(budget.measure, n)).display())))?;
        let built = studies_atlas::build_pool(&best, args.runs, &budget, &bar)?;
        let path = args.dir.join(studies_atlas::pool_file_name(budget.measure, n));
        let mut text = serde_json::to_string_pretty(&built.pool).map_err(|e| crate::error::internal(e.to_string()))?;
        text.push('\n');
        // Both files are prepared before either is written, and the entry is written first: a
        // pool around a better entry that was not written would fail `atlas check`.
        let pool_file = OutputFile::prepare(&path)?;
        let mut line = String::new();
        if let Some(entry) = &built.better {
            let entry_path = args.dir.join(file_name(budget.measure, n));
            OutputFile::prepare(&entry_path)?.write(entry.to_text().as_bytes())?;
            line = format!(
                "{}: {} (was {}: one of the pool's runs is better, `{}`)\n",
                entry_path.display(),
                entry.value,
                best.value,
                entry.command
            );
        }
        pool_file.write(text.as_bytes())?;
        line.push_str(&format!(
            "{}: {} sets within 5% of {}\n",
            path.display(),
            built.pool.members.len(),
            built.pool.best
        ));
        bar.suspend(|| print(&line))?;
    }
    bar.finish_and_clear();
    Ok(())
}
