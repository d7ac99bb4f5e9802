//! Fuzzes the whole deck front end: parse, validate, fmt, render, in every dialect. Properties:
//! no panic; and where the text parses without error, `parse(fmt(x)) == parse(x)`.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Err(e) = bloks3d::commands::registry::front_end_property(data) {
        panic!("{e}");
    }
});
