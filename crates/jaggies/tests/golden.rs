//! The generators' output, pinned bit for bit across builds: `tests/data/generator-digests.txt`
//! (how it was made, and what it does and does not check, is in its header). Every generator must
//! appear there, so that a new one is pinned when it is added.

use jaggies::sampling::{generate, Kind};
use std::collections::BTreeSet;

/// 64-bit FNV-1a over the little-endian bits of x then y of every point, as the file's header says.
fn fnv1a64(points: &[jaggies::Point]) -> u64 {
    let mut hash = 0xcbf2_9ce4_8422_2325u64;
    for p in points {
        for byte in p.x.to_le_bytes().into_iter().chain(p.y.to_le_bytes()) {
            hash ^= byte as u64;
            hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    hash
}

#[test]
fn every_generator_gives_the_pinned_points_bit_for_bit() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/generator-digests.txt");
    let text = std::fs::read_to_string(path).expect("the digests file");
    let mut pinned = BTreeSet::new();
    let mut mismatches = Vec::new();
    let mut lines = 0;
    for (number, line) in text.lines().enumerate().filter(|(_, l)| !l.starts_with('#') && !l.trim().is_empty()) {
        let fields: Vec<&str> = line.split_whitespace().collect();
        let [kind, n, seed, digest] = fields[..] else { panic!("{path}:{}: four fields expected", number + 1) };
        let kind: Kind = kind.parse().unwrap_or_else(|e| panic!("{path}:{}: {e}", number + 1));
        let (n, seed): (usize, u64) = (n.parse().unwrap(), seed.parse().unwrap());
        let expected = u64::from_str_radix(digest, 16).unwrap();
        let set = generate(kind, n, seed).unwrap();
        let actual = fnv1a64(set.points());
        if actual != expected {
            mismatches.push(format!("{kind} n = {n} seed = {seed}: {actual:016x}, pinned {expected:016x}"));
        }
        pinned.insert(kind.to_string());
        lines += 1;
    }
    assert!(lines >= 200, "the digests file has only {lines} entries");
    assert!(mismatches.is_empty(), "generators changed their output:\n{}", mismatches.join("\n"));
    let unpinned: Vec<String> = Kind::ALL.iter().map(|k| k.to_string()).filter(|k| !pinned.contains(k)).collect();
    assert!(unpinned.is_empty(), "generators without a pinned digest: {unpinned:?}");
}
