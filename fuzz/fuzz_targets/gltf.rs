//! glTF/glb import from bytes: [`seafrost_fuzz::gltf`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| seafrost_fuzz::gltf(data));
