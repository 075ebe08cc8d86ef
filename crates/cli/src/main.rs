//! `jaggies`: the command line. A thin layer: it parses arguments, reads and writes files, shows
//! progress, and reports; everything it computes comes from the library crates.
#![forbid(unsafe_code)]

mod args;
mod commands;
mod error;
mod input;
mod output;
mod progress;

use clap::{Parser, Subcommand};
use error::CliError;

#[derive(Parser, Debug)]
#[command(name = "jaggies", version, about = "Exact half-plane discrepancy of supersampling patterns")]
struct Cli {
    /// Worker threads, 1 to max(256, 4 × cores) (default: all cores). Results never depend on it.
    #[arg(long, global = true, value_name = "N")]
    threads: Option<usize>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// The exact half-plane discrepancy of a sample set, with its witness (or another measure).
    Discrepancy(commands::discrepancy::Args),
    /// The exact discrepancy from partial sweeps (`discrepancy --centres a..b --partial P`).
    Merge(commands::merge::Args),
    /// The dual line arrangement of a sample set: counts, levels, and a picture.
    Arrangement(commands::arrangement::Args),
    /// Print a sample pattern.
    Sample(commands::sample::Args),
    /// The best of K candidate patterns, by exact discrepancy.
    Search(commands::search::SearchArgs),
    /// Improve a pattern by simulated annealing on its exact discrepancy.
    Optimize(commands::search::OptimizeArgs),
    /// Compare every pattern, best-of-K and optimised sets: tables and a log-log plot.
    Compare(commands::compare::Args),
    /// Draw a pattern in the pixel with its worst half-plane.
    Plot(commands::plot::Args),
    /// The power spectrum of a set, or of a pattern over realisations: a picture and numbers.
    Spectrum(commands::spectrum::Args),
    /// Which measure predicts the pixel errors on edges: a table, correlations and scatter plots.
    Study(commands::study::Args),
    /// The exact discrepancy of several generators at n = 2^k: c = D·n^(3/4) and the time.
    Scaling(commands::scaling::Args),
    /// Render a scene with any sample pattern.
    Render(commands::render::Args),
    /// The main job: scenes rendered with every kind of pattern, images, errors and a report.
    Demo(commands::demo::Args),
    /// A local web page: drag samples, see the worst edge, the dual arrangement and its levels.
    Explore(commands::explore::Args),
    /// The atlas of best known sets: build it, check every entry exactly.
    Atlas(commands::atlas::Args),
    /// The atlas's best known set of n points (the copy built into the binary, or --dir).
    Best(commands::atlas::BestArgs),
}

/// Runs the command on `--threads` threads (the library checks the count).
fn run(cli: Cli) -> error::Result<()> {
    let command = cli.command;
    jaggies::parallel::with_threads(cli.threads, move || dispatch(command))?
}

fn dispatch(command: Command) -> error::Result<()> {
    match command {
        Command::Discrepancy(args) => commands::discrepancy::run(&args),
        Command::Merge(args) => commands::merge::run(&args),
        Command::Arrangement(args) => commands::arrangement::run(&args),
        Command::Sample(args) => commands::sample::run(&args),
        Command::Search(args) => commands::search::run_search(&args),
        Command::Optimize(args) => commands::search::run_optimize(&args),
        Command::Compare(args) => commands::compare::run(&args),
        Command::Plot(args) => commands::plot::run(&args),
        Command::Spectrum(args) => commands::spectrum::run(&args),
        Command::Study(args) => commands::study::run(&args),
        Command::Scaling(args) => commands::scaling::run(&args),
        Command::Render(args) => commands::render::run(&args),
        Command::Demo(args) => commands::demo::run(&args),
        Command::Explore(args) => commands::explore::run(&args),
        Command::Atlas(args) => commands::atlas::run(&args),
        Command::Best(args) => commands::atlas::best(&args),
    }
}

fn main() {
    // Usage errors exit with code 2.
    let cli = Cli::parse();
    // A panic is a bug, never the user's fault: report it as an internal error (exit code 1).
    std::panic::set_hook(Box::new(|info| {
        eprintln!("jaggies: internal error: {info}");
    }));
    // Ctrl-C: remove the temporary files and directories of unfinished outputs, then stop (130,
    // the shell's code for an interrupt).
    let _ = ctrlc::set_handler(|| {
        output::remove_pending();
        eprintln!("jaggies: interrupted");
        std::process::exit(130);
    });
    let code = match std::panic::catch_unwind(|| run(cli)) {
        Ok(Ok(())) | Ok(Err(CliError::BrokenPipe)) => 0,
        Ok(Err(e)) => {
            eprintln!("jaggies: {e}");
            e.exit_code()
        }
        Err(_) => CliError::Internal(String::new()).exit_code(),
    };
    std::process::exit(code);
}
