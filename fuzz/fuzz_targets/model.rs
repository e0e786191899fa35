//! The `sympy-ode/1` model reader on arbitrary text (seeded with real model files).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let _ = sinew::import::parse_model(text);
});
