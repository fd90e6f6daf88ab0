//! Integration tests of seafrost: water (one test binary; each module was its own file under tests/).
//!
//! Run one former file with a filter on its module: `cargo test -p seafrost --test water -- MODULE::`.

#[path = "../common/mod.rs"]
mod common;

mod lens_water;
mod transparent_water;
mod underwater;
mod underwater_images;
mod water_bodies;
mod water_bodies_wake;
mod water_clock;
mod water_decals;
mod water_dropped_crate;
mod water_interaction;
mod water_motion;
mod water_reflection;
mod water_refraction;
mod water_rollers;
mod water_shore;
mod water_sines;
mod water_surface;
mod water_swash;
