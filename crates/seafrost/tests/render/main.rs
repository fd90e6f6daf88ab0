//! Integration tests of seafrost: render (one test binary; each module was its own file under tests/).
//!
//! Run one former file with a filter on its module: `cargo test -p seafrost --test render -- MODULE::`.

#[path = "../common/mod.rs"]
mod common;

mod custom_pass;
mod floor;
mod layers;
mod noise_perlin;
mod redisplay;
mod render_errors;
mod render_images;
mod render_lighting;
mod render_shadows;
mod render_twins;
mod shaders;
mod transparency;
