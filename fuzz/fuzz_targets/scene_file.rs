//! The scene-file loader from text: [`seafrost_fuzz::scene_file`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| seafrost_fuzz::scene_file(data));
