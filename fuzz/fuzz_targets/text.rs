//! The sample-set text format: any input either reads as a sample set or gives an error (never a
//! panic), errors quote a bounded amount of the input, and what reads back from the written form
//! is the same set.
#![no_main]

use jaggies::text::{format_points, parse_points};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    match parse_points(&text) {
        Ok(set) => {
            let written = format_points(set.points(), Some("round trip"));
            assert_eq!(parse_points(&written).expect("what was written reads back"), set);
        }
        Err(e) => assert!(e.message.len() < 400, "an error quotes at most a short part of the input"),
    }
});
