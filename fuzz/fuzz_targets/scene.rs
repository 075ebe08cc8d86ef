//! The TOML scene format: any input is a scene or an error, never a panic.
#![no_main]

use jaggies_render::scene::Scene;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = Scene::from_toml(text);
    }
});
