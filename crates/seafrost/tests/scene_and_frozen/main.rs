//! Integration tests of seafrost: scene_and_frozen (one test binary; each module was its own file under tests/).
//!
//! Run one former file with a filter on its module: `cargo test -p seafrost --test scene_and_frozen -- MODULE::`.

#[path = "../common/mod.rs"]
mod common;

mod frozen_cost;
mod frozen_layer;
mod frozen_render;
mod fuzz_corpus;
mod scene_antialiasing;
mod scene_assets;
mod scene_file;
mod scene_file_decals;
mod scene_file_emitters;
mod scene_file_floating;
mod scene_file_water;
mod scene_gltf;
mod scene_island;
mod scene_island_flight;
mod scene_limits;
mod scene_props;
