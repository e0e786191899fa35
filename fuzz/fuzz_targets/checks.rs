//! The `sympy-ode-checks/1` reader on arbitrary text, then its validation against the model it
//! was seeded from (the tiny contact model of `tests/data/models`).
#![no_main]

use libfuzzer_sys::fuzz_target;

const MODEL: &str = include_str!("../../tests/data/models/contact.json");

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(checks) = sinew::import::parse_checks(text) {
        let model = sinew::import::parse_model(MODEL).expect("contact.json is valid");
        let _ = checks.validate(&model);
    }
});
