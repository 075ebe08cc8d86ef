//! The atlas on disk and in the binary: checking every entry, building better ones.
//!
//! The entries' format and their check are the library's ([`jaggies::atlas`]); this module finds
//! them (an atlas directory `<measure>/nNNN.txt`, or the copy embedded at build time from the
//! repository's `atlas/`), checks them all, and builds new ones: for each size, the best of
//! [`START_CANDIDATES`] `cmj` sets (or the entry for n/4 points split in fours), then the
//! optimiser with the budget, the result evaluated afresh, kept only if strictly better than the
//! entry it would replace.

use jaggies::atlas::{file_name, Entry, EntryError};
use jaggies::measures::Measure;
use jaggies::progress::Progress;
use jaggies::sampling::{generate, Kind};
use jaggies::Error;
use std::path::{Path, PathBuf};

/// The atlas built into the binary (the repository's `atlas/` when it was built): its entries and
/// pools, and the pools' format.
pub use jaggies_atlas_data::{
    describe_sizes, entry as embedded, pool as embedded_pool, pool_file_name, pool_sizes as embedded_pool_sizes,
    sizes as embedded_sizes, Pool, PoolMember,
};

/// The sizes the atlas covers: every n from 1 to 64, and the squares and powers of two above.
pub const SIZES: [usize; 70] = {
    let mut sizes = [0usize; 70];
    let mut k = 0;
    while k < 64 {
        sizes[k] = k + 1;
        k += 1;
    }
    let more = [81, 100, 128, 144, 196, 256];
    let mut j = 0;
    while j < more.len() {
        sizes[64 + j] = more[j];
        j += 1;
    }
    sizes
};

pub use jaggies::atlas::{Budget, START_CANDIDATES};

/// The entry in `dir` for `measure` and `n`: `None` when there is no file.
pub fn read(dir: &Path, measure: Measure, n: usize) -> Option<Result<Entry, EntryError>> {
    match read_regular(&dir.join(file_name(measure, n))) {
        Ok(None) => None,
        Ok(Some(text)) => Some(Entry::parse(&text)),
        Err(message) => Some(Err(EntryError { line: None, message })),
    }
}

/// The text of the file at `path` (through symlinks): `None` when there is none, and an error
/// when something is there that is not a readable regular file. Reading a FIFO would block, and a
/// device may never end; an unreadable entry must not pass for a missing one, which a build would
/// then write over.
fn read_regular(path: &Path) -> Result<Option<String>, String> {
    match std::fs::metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(format!("cannot read: {e}")),
        Ok(m) if !m.is_file() => Err("not a regular file".to_string()),
        Ok(_) => std::fs::read_to_string(path).map(Some).map_err(|e| format!("cannot read: {e}")),
    }
}

/// One entry's check.
#[derive(Clone, Debug)]
pub struct Checked {
    /// The entry's name inside the atlas.
    pub name: String,
    /// Its verified value, or what is wrong with it.
    pub outcome: Result<f64, String>,
}

/// The atlas's files as (name, text): every `<measure>/*.txt` of `dir`, in order.
pub fn files(dir: &Path) -> std::io::Result<Vec<(String, String)>> {
    let mut files = Vec::new();
    for measure in std::fs::read_dir(dir)? {
        let measure = measure?;
        if !measure.path().is_dir() {
            continue;
        }
        for entry in std::fs::read_dir(measure.path())? {
            let path: PathBuf = entry?.path();
            if path.extension().is_some_and(|e| e == "txt" || e == "json") {
                let name = format!(
                    "{}/{}",
                    measure.file_name().to_string_lossy(),
                    path.file_name().unwrap().to_string_lossy()
                );
                let text = read_regular(&path)
                    .and_then(|t| t.ok_or_else(|| "removed while reading".to_string()))
                    .map_err(|e| std::io::Error::other(format!("{name}: {e}")))?;
                files.push((name, text));
            }
        }
    }
    files.sort();
    Ok(files)
}

/// Checks one entry's text under its name: it parses, its claims are its points' values exactly,
/// its name is its measure and size, and a half-plane entry is at or below the grid of its size.
pub fn check(name: &str, text: &str) -> Checked {
    let outcome = (|| {
        let entry = Entry::parse(text).map_err(|e| e.to_string())?;
        let expected = file_name(entry.measure, entry.n());
        if name != expected {
            return Err(format!("a {} entry of {} points belongs in {expected}", entry.measure, entry.n()));
        }
        let measured = entry.verify().map_err(|e| e.to_string())?;
        if entry.measure == Measure::HalfPlane {
            let grid = jaggies::discrepancy(&generate(Kind::Grid, entry.n(), 0).map_err(|e| e.to_string())?).value;
            if measured.value() > grid {
                return Err(format!("{} is above the grid's {grid} at n = {}", entry.value, entry.n()));
            }
        }
        Ok(measured.value())
    })();
    Checked { name: name.to_string(), outcome }
}

/// Every entry of `dir`, checked, then every pool (`pools/<measure>/nNNN.json`) against its entry.
pub fn check_dir(dir: &Path) -> std::io::Result<Vec<Checked>> {
    let mut checked: Vec<Checked> = files(dir)?
        .iter()
        .filter(|(name, _)| !name.starts_with("pools/"))
        .map(|(name, text)| check(name, text))
        .collect();
    let pools = dir.join("pools");
    if pools.is_dir() {
        for (name, text) in files(&pools)? {
            let outcome = (|| {
                let pool: Pool = serde_json::from_str(&text).map_err(|e| e.to_string())?;
                let measure: Measure = pool.measure.parse().map_err(|e| format!("{e}"))?;
                if name != format!("{measure}/n{:03}.json", pool.n) {
                    return Err(format!(
                        "a pool of {} points belongs in pools/{}",
                        pool.n,
                        &pool_file_name(measure, pool.n)[6..]
                    ));
                }
                let best = read(dir, measure, pool.n)
                    .ok_or_else(|| format!("no atlas entry {} for this pool", file_name(measure, pool.n)))?
                    .map_err(|e| e.to_string())?;
                check_pool(&pool, &best)?;
                Ok(pool.members.len() as f64)
            })();
            checked.push(Checked { name: format!("pools/{name}"), outcome });
        }
    }
    Ok(checked)
}

/// The entries of `dir` whose command no longer reproduces them: each made by a split start from
/// an `n/4` entry ([`Entry::split_from`]) that has since changed or gone (the directory's, else
/// the binary's, as a build finds it): (the entry's name, why), naming both values; `only_from`
/// limits them to coarse entries of those sizes. The entries stay valid: their values are their
/// points', checked as ever. Entries that do not parse are [`check_dir`]'s to report.
pub fn stale_splits(dir: &Path, only_from: Option<&[usize]>) -> std::io::Result<Vec<(String, String)>> {
    let mut notes = Vec::new();
    for (name, text) in files(dir)?.iter().filter(|(name, _)| !name.starts_with("pools/")) {
        let Ok(entry) = Entry::parse(text) else { continue };
        let Some((m, _)) = entry.split_from() else { continue };
        if only_from.is_some_and(|sizes| !sizes.contains(&m)) {
            continue;
        }
        let coarse_now = read(dir, entry.measure, m).or_else(|| embedded(entry.measure, m));
        if let Some(note) = entry.stale_split(coarse_now.as_ref()) {
            notes.push((name.clone(), note));
        }
    }
    Ok(notes)
}

/// What building one size did.
#[derive(Clone, Debug)]
pub enum Built {
    /// A new or strictly better entry, to be written.
    Better {
        /// The new entry.
        entry: Entry,
        /// The value of the entry it replaces.
        previous: Option<f64>,
    },
    /// The search did not beat the entry there.
    Kept {
        /// The entry there, kept.
        entry: Entry,
        /// The value the search reached.
        found: f64,
    },
    /// The entry there already came from this method, budget and seed.
    Skipped {
        /// The entry there.
        entry: Entry,
    },
}

/// Builds the entry for `n`: skipped if the entry in `dir` came from the same method, budget and
/// seed (so a rerun resumes), else searched and compared with it. A split start splits `dir`'s
/// entry for `n/4` points, or the binary's where `dir` has none.
pub fn build(dir: &Path, n: usize, budget: &Budget, progress: &dyn Progress) -> Result<Built, Error> {
    // An entry that is not what it claims is refused, not compared with.
    let existing = verified(read(dir, budget.measure, n), Some(dir), budget.measure, n)?;
    if let Some(entry) = existing.as_ref().filter(|e| budget.made(e)) {
        return Ok(Built::Skipped { entry: entry.clone() });
    }
    let coarse = match budget.start {
        jaggies::atlas::Start::Split if n % 4 == 0 => coarse_entry(dir, budget.measure, n / 4)?,
        _ => None,
    };
    let entry = budget.search(n, coarse.as_ref(), progress)?;
    Ok(match existing {
        Some(previous) if !entry.improves_on(&previous) => Built::Kept { found: entry.value, entry: previous },
        previous => Built::Better { previous: previous.map(|p| p.value), entry },
    })
}

/// The entry a split start for `4·m` points splits: `dir`'s entry for `m` points, or else the
/// binary's, verified either way.
fn coarse_entry(dir: &Path, measure: Measure, m: usize) -> Result<Option<Entry>, Error> {
    match verified(read(dir, measure, m), Some(dir), measure, m)? {
        Some(entry) => Ok(Some(entry)),
        None => verified(embedded(measure, m), None, measure, m),
    }
}

/// The generators the atlas is compared with in [`report`]: the grid, and the means of the
/// randomised ones over seeds.
pub const COMPARED: [Kind; 6] =
    [Kind::Grid, Kind::Jittered, Kind::Cmj, Kind::Sobol, Kind::HaltonScrambled, Kind::Random];

/// One size of the atlas against the generators.
#[derive(Clone, Debug)]
pub struct ReportRow {
    /// Points.
    pub n: usize,
    /// The entry.
    pub entry: Entry,
    /// Per generator of [`COMPARED`]: its value (the grid) or its mean over the seeds.
    pub generators: Vec<f64>,
}

/// The atlas against the generators, size by size ([`report`]).
#[derive(Clone, Debug)]
pub struct Report {
    /// The measure.
    pub measure: Measure,
    /// Seeds per randomised generator.
    pub seeds: u64,
    /// One row per entry, by n.
    pub rows: Vec<ReportRow>,
}

/// Every `measure` entry of `dir`, verified, against the grid and the means of the randomised
/// generators over `seeds` seeds; each generator set is one unit of `progress`.
pub fn report(dir: &Path, measure: Measure, seeds: u64, progress: &dyn Progress) -> Result<Report, Error> {
    let mut rows = Vec::new();
    for entry in entries(Some(dir), measure)? {
        let n = entry.n();
        let mut generators = Vec::new();
        for kind in COMPARED {
            let runs = if kind.is_random() { seeds.max(1) } else { 1 };
            let mut sum = 0.0;
            for seed in 0..runs {
                let set = generate(kind, n, seed)?;
                sum += jaggies::measure(&set, measure, &Default::default(), &jaggies::Quiet)?.value();
                if !progress.advance(1) {
                    return Err(Error::Cancelled);
                }
            }
            generators.push(sum / runs as f64);
        }
        rows.push(ReportRow { n, entry, generators });
    }
    Ok(Report { measure, seeds, rows })
}

impl Report {
    /// The sizes whose entry is not below every generator's mean and at or below the grid.
    pub fn failures(&self) -> Vec<usize> {
        self.rows
            .iter()
            .filter(|r| {
                let grid = r.generators[0];
                r.entry.value > grid || r.generators[1..].iter().any(|&mean| r.entry.value >= mean)
            })
            .map(|r| r.n)
            .collect()
    }

    /// The page: what the atlas is, how to use and check it, and the table.
    pub fn markdown(&self, command: &str, stem: &str) -> String {
        use std::fmt::Write;
        let mut md = String::new();
        let _ = writeln!(md, "# The atlas: the best known {} sets\n", self.measure);
        let _ = writeln!(md, "Generated by `{command}` from the entries in `atlas/{}/`.\n", self.measure);
        let _ = writeln!(
            md,
            "Each entry is a text file with its exact value, the method, the budget, the seed and the command that \
             reproduces it. `jaggies atlas check` (part of `./test.sh`) re-verifies every entry exactly; \
             `jaggies best -n N` prints one (the copy built into the binary), `jaggies atlas build` searches \
             again and replaces an entry only with a strictly better one.\n"
        );
        let _ = writeln!(
            md,
            "From Python: `points, result = jaggies.best(n, measure=\"{0}\")` (the same points, bit for bit, and \
             a fresh exact evaluation), `jaggies.pool(n, measure=\"{0}\")` (a set per pixel) and \
             `jaggies.qmc.Atlas(measure=\"{0}\")` (a `scipy.stats.qmc` engine drawing from the pools).\n",
            self.measure
        );
        let failures = self.failures();
        if failures.is_empty() {
            let _ = writeln!(
                md,
                "Every entry is at or below the grid and below the mean of every randomised generator ({} seeds each) \
                 at its size.\n",
                self.seeds
            );
        } else {
            let _ = writeln!(md, "Not below every generator's mean, or above the grid, at n = {failures:?}.\n");
        }
        let _ = writeln!(md, "![D against n]({stem}.png)\n\n![c = D·n^(3/4) against n]({stem}-c.png)\n");
        let _ = writeln!(md, "Every entry, with its n and value:\n\n![the atlas's sets]({stem}-sets.png)\n");
        let names: Vec<String> =
            COMPARED.iter().map(|k| if k.is_random() { format!("{k} (mean)") } else { k.name().to_string() }).collect();
        let exponent = if self.measure == Measure::HalfPlane { "c = D·n^(3/4)" } else { "D·n^(3/4)" };
        let _ = writeln!(md, "| n | atlas | {exponent} | {} | method |", names.join(" | "));
        let _ = writeln!(md, "|---:|---:|---:|{}---|", "---:|".repeat(COMPARED.len()));
        for r in &self.rows {
            let values: Vec<String> = r.generators.iter().map(|&v| jaggies::text::format_significant(v, 4)).collect();
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {}, {} |",
                r.n,
                jaggies::text::format_significant(r.entry.value, 5),
                jaggies::text::format_significant(r.entry.value * (r.n as f64).powf(0.75), 4),
                values.join(" | "),
                r.entry.method,
                r.entry.budget
            );
        }
        md
    }

    /// Every entry's set drawn small, ten to a row, each with its n and value: a contact sheet.
    pub fn thumbnails(&self) -> Vec<u8> {
        use crate::figures::canvas::{Canvas, Rgb};
        let (columns, cell, side, label) = (10usize, 132.0, 112.0, 22.0);
        let rows = self.rows.len().div_ceil(columns);
        let mut canvas = Canvas::new(columns * cell as usize + 10, rows * (cell + label) as usize + 10, Rgb::WHITE);
        for (k, r) in self.rows.iter().enumerate() {
            let (x0, y0) = (10.0 + (k % columns) as f64 * cell, 10.0 + (k / columns) as f64 * (cell + label));
            canvas.fill_rect(x0, y0, side, side, Rgb::hex("#f4f4f4"));
            for (a, b) in [
                ((0.0, 0.0), (side, 0.0)),
                ((side, 0.0), (side, side)),
                ((side, side), (0.0, side)),
                ((0.0, side), (0.0, 0.0)),
            ] {
                canvas.line((x0 + a.0, y0 + a.1), (x0 + b.0, y0 + b.1), 1.0, Rgb::GREY);
            }
            let radius = if r.n > 100 {
                1.3
            } else if r.n > 30 {
                1.8
            } else {
                2.6
            };
            for p in &r.entry.points {
                canvas.disc((x0 + p.x * side, y0 + (1.0 - p.y) * side), radius, Rgb::BLACK);
            }
            let text = format!("{} {}", r.n, jaggies::text::format_significant(r.entry.value, 3));
            canvas.text(x0 as i64, (y0 + side + 5.0) as i64, 1, Rgb::BLACK, &text);
        }
        canvas.to_png()
    }

    /// D (or, with `normalised`, `c = D·n^(3/4)`) against n, log-log: the atlas and the generators.
    pub fn plot(&self, format: crate::figures::painter::Format, normalised: bool) -> Vec<u8> {
        use crate::figures::canvas::Rgb;
        use crate::figures::loglog::{self, Series, PALETTE};
        let scale = |n: usize, v: f64| if normalised { v * (n as f64).powf(0.75) } else { v };
        let mut series = vec![Series {
            name: "atlas".into(),
            points: self.rows.iter().map(|r| (r.n as f64, scale(r.n, r.entry.value))).collect(),
            colour: Rgb::hex(PALETTE[0]),
            dashed: false,
        }];
        for (k, kind) in COMPARED.iter().enumerate() {
            series.push(Series {
                name: if kind.is_random() { format!("{kind} (mean)") } else { kind.name().to_string() },
                points: self.rows.iter().map(|r| (r.n as f64, scale(r.n, r.generators[k]))).collect(),
                colour: Rgb::hex(PALETTE[(k + 1) % PALETTE.len()]),
                dashed: true,
            });
        }
        let title = if normalised {
            format!("the atlas ({}): c = D*n^(3/4)", self.measure)
        } else {
            format!("the atlas ({}) against the generators", self.measure)
        };
        let axis = if normalised { "c" } else { self.measure.name() };
        crate::figures::painter::draw_figure(format, loglog::WIDTH + 260.0, loglog::HEIGHT, |p| {
            loglog::draw_scaled(p, &title, axis, &series, if normalised { 0.75 } else { 0.0 })
        })
    }
}

/// Every `measure` entry of `dir` (or of the embedded atlas when `dir` is `None`), verified, by n.
pub fn entries(dir: Option<&Path>, measure: Measure) -> Result<Vec<Entry>, Error> {
    let mut out = Vec::new();
    for n in SIZES {
        let found = match dir {
            Some(dir) => read(dir, measure, n),
            None => embedded(measure, n),
        };
        out.extend(verified(found, dir, measure, n)?);
    }
    Ok(out)
}

/// The entry found, checked against its claims: an error names its file (in `dir`, the atlas
/// directory given, or in the embedded atlas).
fn verified(
    found: Option<Result<Entry, EntryError>>,
    dir: Option<&Path>,
    measure: Measure,
    n: usize,
) -> Result<Option<Entry>, Error> {
    let Some(entry) = found else { return Ok(None) };
    let fail = |e: EntryError| match dir {
        Some(dir) => Error::InvalidArgument {
            name: "dir",
            message: format!("{}: {e}", dir.join(file_name(measure, n)).display()),
        },
        // The binary's own copy, checked by the tests it was built with: not the user's input.
        None => Error::System(format!("the atlas built into the binary, {}: {e}", file_name(measure, n))),
    };
    let entry = entry.map_err(fail)?;
    entry.verify().map_err(fail)?;
    Ok(Some(entry))
}

/// The entries as a C/C++ header of `float` tables, the way renderers ship sample tables (pbrt-v4's
/// PMJ02BN tables): `JAGGIES_ATLAS_<N>[N][2]`, and an index of sizes, offsets into one flat table
/// and exact discrepancies. `float` rounds the doubles: a set's discrepancy in floats differs from
/// the exact value of the doubles by about `n·2⁻²⁴`.
pub fn export_c(entries: &[Entry]) -> String {
    use std::fmt::Write;
    let mut c = String::new();
    let measure = entries.first().map_or("halfplane", |e| e.measure.name());
    let _ = writeln!(c, "/* The jaggies atlas ({measure}): the best known sample sets, as float tables.");
    let _ = writeln!(
        c,
        " * Generated by `jaggies atlas export --format c`; every set is checked exactly by `jaggies atlas check`."
    );
    let _ = writeln!(c, " * Points are in [0, 1]^2, one pixel; discrepancies are of the double-precision sets. */");
    let _ = writeln!(c, "#ifndef JAGGIES_ATLAS_H\n#define JAGGIES_ATLAS_H\n");
    let _ = writeln!(c, "#define JAGGIES_ATLAS_COUNT {}\n", entries.len());
    let total: usize = entries.iter().map(Entry::n).sum();
    let _ = writeln!(
        c,
        "/* All sets, one after the other: set k is JAGGIES_ATLAS_SIZES[k] points from JAGGIES_ATLAS_OFFSETS[k]. */"
    );
    let _ = writeln!(c, "static const float JAGGIES_ATLAS_POINTS[{total}][2] = {{");
    for e in entries {
        let _ = writeln!(c, "    /* n = {} */", e.n());
        for p in &e.points {
            let _ = writeln!(c, "    {{{:?}f, {:?}f}},", p.x as f32, p.y as f32);
        }
    }
    let _ = writeln!(c, "}};\n");
    let list = |f: &dyn Fn(&Entry) -> String| entries.iter().map(f).collect::<Vec<_>>().join(", ");
    let mut offset = 0;
    let offsets: Vec<String> = entries
        .iter()
        .map(|e| {
            let o = offset;
            offset += e.n();
            o.to_string()
        })
        .collect();
    let _ =
        writeln!(c, "static const int JAGGIES_ATLAS_SIZES[{}] = {{{}}};", entries.len(), list(&|e| e.n().to_string()));
    let _ = writeln!(c, "static const int JAGGIES_ATLAS_OFFSETS[{}] = {{{}}};", entries.len(), offsets.join(", "));
    let _ = writeln!(
        c,
        "static const double JAGGIES_ATLAS_DISCREPANCY[{}] = {{{}}};",
        entries.len(),
        list(&|e| format!("{:?}", e.value))
    );
    let _ = writeln!(c, "\n#endif /* JAGGIES_ATLAS_H */");
    c
}

/// The entries as JSON: `measure`, and `entries` of `n`, `value`, `exact`, `method`, `budget`,
/// `seed`, `command` and `points` (`[x, y]` doubles, exact).
pub fn export_json(entries: &[Entry]) -> String {
    let list: Vec<serde_json::Value> = entries
        .iter()
        .map(|e| {
            serde_json::json!({
                "n": e.n(), "value": e.value, "exact": e.exact, "method": e.method, "budget": e.budget,
                "seed": e.seed, "command": e.command,
                "points": e.points.iter().map(|p| [p.x, p.y]).collect::<Vec<_>>(),
            })
        })
        .collect();
    let measure = entries.first().map_or("halfplane", |e| e.measure.name());
    let mut text = serde_json::to_string_pretty(&serde_json::json!({ "measure": measure, "entries": list })).unwrap();
    text.push('\n');
    text
}

/// The entries as one numpy `.npy` array of float64 rows `(n, x, y)`: every set's points, one
/// after the other (`a[a[:, 0] == 16, 1:]` is the 16-point set).
pub fn export_npy(entries: &[Entry]) -> Vec<u8> {
    let rows: usize = entries.iter().map(Entry::n).sum();
    let mut header = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({rows}, 3), }}");
    // Magic, version 1.0, a little-endian u16 header length; header padded so the data is aligned to 64.
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut out = b"\x93NUMPY\x01\x00".to_vec();
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    for e in entries {
        for p in &e.points {
            for v in [e.n() as f64, p.x, p.y] {
                out.extend_from_slice(&v.to_le_bytes());
            }
        }
    }
    out
}

/// Pools: for per-pixel use, sets within [`POOL_WITHIN`] of the atlas entry.
pub const POOL_WITHIN: f64 = 0.05;
/// The fewest members a pool of a size up to [`POOL_SIZES_UP_TO`] has.
pub const POOL_MEMBERS: usize = 16;
/// Pools are built for every n up to this.
pub const POOL_SIZES_UP_TO: usize = 64;

fn member(points: Vec<jaggies::Point>, measure: Measure, origin: String) -> Result<(PoolMember, Entry), Error> {
    let entry = Entry::new(points, measure, "", "", 0, "")?;
    let member = PoolMember {
        origin,
        value: entry.value,
        exact: entry.exact.clone(),
        points: entry.points.iter().map(|p| [p.x, p.y]).collect(),
    };
    Ok((member, entry))
}

/// What [`build_pool`] made: the pool, and the entry it is built around when one of the pool's
/// independent runs beat the entry it was given.
#[derive(Clone, Debug)]
pub struct PoolBuilt {
    /// The pool, around [`PoolBuilt::better`] when there is one, else around the given entry.
    pub pool: Pool,
    /// The best of the runs that are strictly better than the given entry (exactly compared,
    /// the first on a tie): the entry `jaggies atlas build` writes with the run's seed
    /// ([`Budget::entry`]), to be written in its place.
    pub better: Option<Entry>,
}

/// Builds the pool of `n` around `best`: the 8 symmetries of the entry, then of each of `runs`
/// independent optimisations (`budget` evaluations from their own best-of-K start; run `r` is
/// `jaggies atlas build` with the seed its members' origin names) that end within
/// [`POOL_WITHIN`]; distinct sets only, each evaluated exactly. When a run is strictly better than
/// `best`, the pool is built around that run's entry instead ([`PoolBuilt::better`]), `best`
/// joining it as one more optimisation.
pub fn build_pool(best: &Entry, runs: u64, budget: &Budget, progress: &dyn Progress) -> Result<PoolBuilt, Error> {
    let n = best.n();
    // The runs first: a run better than the entry becomes the entry the pool is built around.
    let mut found = Vec::new();
    let mut better: Option<Entry> = None;
    for run in 0..runs {
        let seed = jaggies::sampling::rng::hash(budget.seed, &[0x9001, run]);
        let run_budget = Budget { seed, ..*budget };
        let points = run_budget.optimised(n, None, progress)?;
        let entry = run_budget.entry(points.clone())?;
        if entry.improves_on(better.as_ref().unwrap_or(best)) {
            better = Some(entry);
        }
        found.push((points, format!("run {run} (seed {seed})")));
    }
    let centre = better.as_ref().unwrap_or(best);
    let limit = centre.value * (1.0 + POOL_WITHIN);
    let mut members: Vec<PoolMember> = Vec::new();
    let add = |points: &[jaggies::Point], what: &str, members: &mut Vec<PoolMember>| -> Result<(), Error> {
        for s in 0..8u8 {
            let mirrored: Vec<jaggies::Point> = points.iter().map(|&p| jaggies::atlas::symmetry(s, p)).collect();
            let (m, _) = member(mirrored, budget.measure, format!("symmetry {s} of {what}"))?;
            let sorted = in_order(&m.points);
            let duplicate = members.iter().any(|o| in_order(&o.points) == sorted);
            if !duplicate && m.value <= limit {
                members.push(m);
            }
        }
        Ok(())
    };
    add(&centre.points, "the atlas entry", &mut members)?;
    if better.is_some() {
        add(&best.points, "the previous atlas entry", &mut members)?;
    }
    for (points, what) in &found {
        add(points, what, &mut members)?;
    }
    // Small sets have few distinct near-optimal neighbours among optima (the 1-point optimum is
    // the centre, the 4-point one the grid, both symmetric): fill up with small perturbations of
    // the entry that stay within the bound, shrinking the step when they do not.
    let mut rng = jaggies::sampling::rng::Rng::stream(budget.seed, &[0x9002, n as u64]);
    let mut step = 0.02 / (n as f64).sqrt();
    let mut tries = 0;
    while members.len() < POOL_MEMBERS && tries < 4000 {
        tries += 1;
        let moved: Vec<jaggies::Point> = centre
            .points
            .iter()
            .map(|p| {
                let mut shift = |v: f64| (v + step * (2.0 * rng.unit() - 1.0)).clamp(0.0, 1.0);
                jaggies::Point::new(shift(p.x), shift(p.y))
            })
            .collect();
        let (m, _) = member(moved, budget.measure, format!("a perturbation of the atlas entry (step {step:.2e})"))?;
        let sorted = in_order(&m.points);
        if members.iter().any(|o| in_order(&o.points) == sorted) {
            continue;
        }
        if m.value <= limit {
            members.push(m);
        } else if tries % 50 == 0 {
            step *= 0.5;
        }
    }
    let pool = Pool { n, measure: budget.measure.name().to_string(), best: centre.value, members };
    Ok(PoolBuilt { pool, better })
}

/// How far below its entry, relatively, a pool member may be: a turned or mirrored copy of the
/// entry is the entry's set only up to the rounding of `1 − x` and `1 − y`, which moves the value
/// by about 10⁻¹⁵; an optimisation that found a better set is below it by far more.
const BELOW_ENTRY_BY_ROUNDING: f64 = 1e-9;

/// Checks a pool against its entry: every member's claims exact, within [`POOL_WITHIN`] of the
/// entry and not below it (beyond the rounding of its symmetric copies), of the entry's size,
/// distinct, and at least [`POOL_MEMBERS`] of them.
pub fn check_pool(pool: &Pool, best: &Entry) -> Result<(), String> {
    if pool.n != best.n() || pool.best != best.value {
        return Err(format!(
            "the pool is of n = {} around {}, the entry is n = {} with {}",
            pool.n,
            pool.best,
            best.n(),
            best.value
        ));
    }
    if pool.members.len() < POOL_MEMBERS {
        return Err(format!("{} members, fewer than {POOL_MEMBERS}", pool.members.len()));
    }
    let limit = best.value * (1.0 + POOL_WITHIN);
    let mut seen: Vec<Vec<[i64; 2]>> = Vec::new();
    for (k, m) in pool.members.iter().enumerate() {
        let points = m.points.iter().map(|&[x, y]| jaggies::Point::new(x, y)).collect::<Vec<_>>();
        if points.len() != pool.n {
            return Err(format!("member {k} has {} points", points.len()));
        }
        let (fresh, _) = member(points, best.measure, m.origin.clone()).map_err(|e| format!("member {k}: {e}"))?;
        if fresh.value.to_bits() != m.value.to_bits() || fresh.exact != m.exact {
            return Err(format!(
                "member {k} ({}): its value is {}, not the {} claimed",
                m.origin, fresh.value, m.value
            ));
        }
        if fresh.value < best.value * (1.0 - BELOW_ENTRY_BY_ROUNDING) {
            return Err(format!(
                "member {k} ({}): {} is below the entry's {}, so the entry is not the best known set; \
                 `jaggies atlas pool` with the pool's settings makes such a run the entry",
                m.origin, fresh.value, best.value
            ));
        }
        if fresh.value > limit {
            return Err(format!(
                "member {k} ({}): {} is more than 5% above the entry's {}",
                m.origin, fresh.value, best.value
            ));
        }
        let sorted = in_order(&m.points);
        if seen.contains(&sorted) {
            return Err(format!("member {k} ({}) repeats another member", m.origin));
        }
        seen.push(sorted);
    }
    Ok(())
}

/// A set's shape: its points rounded to multiples of 2⁻³² and sorted, equal for two orderings of
/// the same set and for two sets within about 10⁻¹⁰ of each other. A pool member must differ
/// from the others by more: a set turned by a quarter turn of its own symmetry differs from it
/// only by the rounding of `1 − y`, and is a repeat, not a new member.
fn in_order(points: &[[f64; 2]]) -> Vec<[i64; 2]> {
    let scale = (1u64 << 32) as f64;
    let mut sorted: Vec<[i64; 2]> =
        points.iter().map(|&[x, y]| [(x * scale).round() as i64, (y * scale).round() as i64]).collect();
    sorted.sort_unstable();
    sorted
}
