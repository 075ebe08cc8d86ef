//! The atlas as data: the repository's `atlas/` directory, built into the crate.
//!
//! # Design note
//!
//! *What.* The atlas's entries (`<measure>/nNNN.txt`, the format of [`jaggies::atlas`]) and its
//! pools (`pools/<measure>/nNNN.json`, [`Pool`]) as they stand in the repository when the crate
//! is built, so every front end answers "the best known set of n points" without the source
//! tree: the command line (`jaggies best`, `render --pattern atlas`, the demo), the explorer and
//! the Python package (`jaggies.best`, `jaggies.pool`, `jaggies.qmc.Atlas`), and the references of
//! a progressive sequence ([`progressive_references`]).
//!
//! *Why a crate of its own.* The command line reaches the atlas through the studies crate, which
//! also draws figures and renders; the Python extension needs the data and none of that. One
//! copy of the files and one parser here means every front end hands out the same sets, bit for
//! bit.
//!
//! *How.* `build.rs` walks `../../atlas` and writes one `include_str!` per file (sorted by name);
//! [`entry`] and [`pool`] find a file by name and parse it. Nothing is checked here: the test
//! suite's `jaggies atlas check` re-verifies every file exactly, so a wrong entry cannot land.
//! Lookups are a linear scan of about 400 names, far below the cost of using what they return.
//!
//! *Invariants.* [`files`] is sorted by name, and its names are the paths inside `atlas/` with
//! `/` separators.
//!
//! ```
//! let entry = jaggies_atlas_data::entry(jaggies::Measure::HalfPlane, 16).unwrap().unwrap();
//! assert_eq!(entry.points.len(), 16);
//! assert!(jaggies_atlas_data::entry(jaggies::Measure::HalfPlane, 65).is_none());
//! ```

#![forbid(unsafe_code)]

use jaggies::atlas::{file_name, Entry, EntryError};
use jaggies::Measure;

include!(concat!(env!("OUT_DIR"), "/atlas_files.rs"));

/// Every file of the atlas, as (name inside the atlas, text), sorted by name.
pub fn files() -> &'static [(&'static str, &'static str)] {
    EMBEDDED
}

fn text(name: &str) -> Option<&'static str> {
    EMBEDDED.iter().find(|(file, _)| *file == name).map(|(_, text)| *text)
}

/// The built-in entry's file for `measure` and `n`, as text: `None` when the atlas has no entry
/// of that size.
pub fn entry_text(measure: Measure, n: usize) -> Option<&'static str> {
    text(&file_name(measure, n))
}

/// The built-in entry for `measure` and `n`: `None` when the atlas has no entry of that size.
pub fn entry(measure: Measure, n: usize) -> Option<Result<Entry, EntryError>> {
    entry_text(measure, n).map(Entry::parse)
}

/// The sizes with a file whose name is `prefix` followed by `nNNN.` and an extension, ascending.
fn sizes_under(prefix: &str) -> Vec<usize> {
    EMBEDDED
        .iter()
        .filter_map(|(name, _)| name.strip_prefix(prefix)?.strip_prefix('n')?.split_once('.')?.0.parse().ok())
        .collect()
}

/// The sizes the built-in atlas has an entry for under `measure`, ascending.
pub fn sizes(measure: Measure) -> Vec<usize> {
    sizes_under(&format!("{measure}/"))
}

/// The sizes the built-in atlas has a pool for under `measure`, ascending.
pub fn pool_sizes(measure: Measure) -> Vec<usize> {
    sizes_under(&format!("pools/{measure}/"))
}

/// Sizes as a reader says them, runs of consecutive sizes joined: `1 to 64, 81, 100`.
///
/// ```
/// assert_eq!(jaggies_atlas_data::describe_sizes(&[1, 2, 3, 81, 100, 101]), "1 to 3, 81, 100, 101");
/// assert_eq!(jaggies_atlas_data::describe_sizes(&[]), "none");
/// ```
pub fn describe_sizes(sizes: &[usize]) -> String {
    let mut parts = Vec::new();
    let mut k = 0;
    while k < sizes.len() {
        let mut end = k;
        while end + 1 < sizes.len() && sizes[end + 1] == sizes[end] + 1 {
            end += 1;
        }
        // A run of two is clearer as two sizes than as "a to b".
        if end >= k + 2 {
            parts.push(format!("{} to {}", sizes[k], sizes[end]));
        } else {
            parts.extend(sizes[k..=end].iter().map(|s| s.to_string()));
        }
        k = end + 1;
    }
    if parts.is_empty() {
        "none".to_string()
    } else {
        parts.join(", ")
    }
}

/// The atlas's half-plane values at sizes `1..=n`, the references of a progressive sequence of
/// `n` points (`jaggies atlas progressive -n N`, `jaggies.progressive(N)`), or an
/// [`jaggies::Error::InvalidArgument`] naming `n` when a size has no entry.
pub fn progressive_references(n: usize) -> Result<Vec<f64>, jaggies::Error> {
    if n == 0 {
        return Err(jaggies::Error::InvalidArgument { name: "n", message: "a sequence has at least one point".into() });
    }
    (1..=n)
        .map(|k| match entry(Measure::HalfPlane, k) {
            Some(Ok(entry)) => Ok(entry.value),
            _ => Err(jaggies::Error::InvalidArgument {
                name: "n",
                message: format!(
                    "a progressive sequence is measured against the atlas at every size up to n, and the atlas \
                     has no half-plane entry for {k} (it has every size from 1 to 64)"
                ),
            }),
        })
        .collect()
}

/// One set of a pool, with its exact value and where it came from.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PoolMember {
    /// How it was made: `symmetry 3 of the atlas entry`, `symmetry 0 of run 2`.
    pub origin: String,
    /// Its value, correctly rounded.
    pub value: f64,
    /// Its exact value `p/q` (exact measures).
    pub exact: Option<String>,
    /// The points.
    pub points: Vec<[f64; 2]>,
}

/// The pool of one size (`pools/<measure>/nNNN.json` in an atlas directory): distinct sets near
/// the entry's value, for drawing a different set in each pixel.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pool {
    /// Points per set.
    pub n: usize,
    /// The measure.
    pub measure: String,
    /// The atlas entry's value the members are near.
    pub best: f64,
    /// The sets.
    pub members: Vec<PoolMember>,
}

/// A pool's file name inside an atlas directory: `pools/halfplane/n016.json`.
pub fn pool_file_name(measure: Measure, n: usize) -> String {
    format!("pools/{measure}/n{n:03}.json")
}

/// The built-in pool for `measure` and `n`: `None` when the atlas has no pool of that size, and
/// the parser's message when the file is not a pool.
pub fn pool(measure: Measure, n: usize) -> Option<Result<Pool, String>> {
    text(&pool_file_name(measure, n)).map(|text| serde_json::from_str(text).map_err(|e| e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_names_are_sorted_and_every_entry_and_pool_parses_as_its_name_says() {
        let names: Vec<&str> = files().iter().map(|(name, _)| *name).collect();
        assert!(names.windows(2).all(|w| w[0] < w[1]), "names out of order");
        let mut entries = 0;
        let mut pools = 0;
        for measure in [Measure::HalfPlane, Measure::RandomEdge, Measure::Star] {
            for n in 1..=256 {
                if let Some(e) = entry(measure, n) {
                    let e = e.unwrap_or_else(|e| panic!("{measure} {n}: {e}"));
                    assert_eq!((e.points.len(), e.measure), (n, measure));
                    entries += 1;
                }
                if let Some(p) = pool(measure, n) {
                    let p = p.unwrap_or_else(|e| panic!("pool {measure} {n}: {e}"));
                    assert_eq!((p.n, p.measure.as_str()), (n, measure.name()));
                    assert!(p.members.iter().all(|m| m.points.len() == n));
                    pools += 1;
                }
            }
        }
        // Every file is one of the two kinds, found by its own size and measure.
        assert_eq!(entries + pools, files().len());
        let listed: usize = [Measure::HalfPlane, Measure::RandomEdge, Measure::Star]
            .iter()
            .map(|&m| sizes(m).len() + pool_sizes(m).len())
            .sum();
        assert_eq!(listed, files().len());
    }

    #[test]
    fn the_half_plane_atlas_covers_every_size_the_issue_asks_for() {
        let mut wanted: Vec<usize> = (1..=64).collect();
        wanted.extend([81, 100, 128, 144, 196, 256]);
        assert_eq!(sizes(Measure::HalfPlane), wanted);
        assert_eq!(pool_sizes(Measure::HalfPlane), (1..=64).collect::<Vec<_>>());
        assert_eq!(describe_sizes(&wanted), "1 to 64, 81, 100, 128, 144, 196, 256");
    }
}
