//! `seafrost grade`'s image decoding from bytes: [`seafrost_fuzz::grade_image`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| seafrost_fuzz::grade_image(data));
