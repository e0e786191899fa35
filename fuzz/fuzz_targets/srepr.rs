//! The `srepr` expression parser on arbitrary text: it must return an expression or an
//! `ImportError`, never panic, hang or exhaust memory.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sinew::sym::Arena;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let arena = Arena::new();
    if let Ok(e) = sinew::import::parse_expr(&arena, text, "t") {
        // Printing walks the whole result: it must terminate on anything the parser accepts.
        let _ = arena.display(e).to_string();
    }
});
