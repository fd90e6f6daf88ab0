//! `.cube` LUTs from text: [`seafrost_fuzz::cube`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| seafrost_fuzz::cube(data));
