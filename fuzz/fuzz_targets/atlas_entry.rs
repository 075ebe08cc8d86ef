//! The atlas entry format: any input either reads as an entry or gives an error (never a panic),
//! errors quote a bounded amount of the input, an entry read back from its written form is the
//! same entry, and its split-start record reads without a panic.
#![no_main]

use jaggies::atlas::Entry;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    match Entry::parse(&text) {
        Ok(entry) => {
            let written = entry.to_text();
            assert_eq!(Entry::parse(&written).expect("what was written reads back"), entry);
            let _ = entry.split_from();
            let _ = entry.stale_split(Some(&Ok(entry.clone())));
            let _ = entry.stale_split(None);
        }
        Err(e) => assert!(e.message.len() < 400, "an error quotes at most a short part of the input"),
    }
});
