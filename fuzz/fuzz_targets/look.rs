//! Look files and look schedules from text: [`seafrost_fuzz::look`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| seafrost_fuzz::look(data));
