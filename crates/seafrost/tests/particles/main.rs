//! Integration tests of seafrost: the GPU particle system (`seafrost::particles`) against its
//! CPU twin, on whichever backend `WGPU_BACKEND` picks (run with `vulkan` and with `gl`).
//!
//! Run one with a filter: `cargo test -p seafrost --test particles -- simulate::`.

#[path = "../common/mod.rs"]
mod common;

mod simulate;
mod soft;
mod sort;
mod spray;
