//! Integration tests of seafrost-ocean (one test binary; each module was its own file under tests/).
//!
//! Run one former file with a filter on its module: `cargo test -p seafrost-ocean --test ocean -- MODULE::`.

mod common;
mod determinism;
mod errors;
mod examples;
mod physics;
mod sines;
mod tessendorf;
mod wgsl;
