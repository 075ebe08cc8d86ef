use jaggies::internals::{quick_chain, ChainEvaluation};
use jaggies::sampling::{generate, Kind};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args[1].parse().unwrap();
    let budget: usize = args[2].parse().unwrap();
    let e = match args[3].as_str() {
        "keys" => ChainEvaluation::IncrementalFromKeys,
        "quick" => ChainEvaluation::Quick,
        _ => ChainEvaluation::Incremental,
    };
    let start = generate(Kind::Cmj, n, 1).unwrap();
    let t = std::time::Instant::now();
    let v = quick_chain(start.points(), budget, 7, e);
    println!("{v} {:?}", t.elapsed());
}
