//! Integration tests of seafrost: post (one test binary; each module was its own file under tests/).
//!
//! Run one former file with a filter on its module: `cargo test -p seafrost --test post -- MODULE::`.

#[path = "../common/mod.rs"]
mod common;

mod antialiasing;
mod grade_cube;
mod grade_gpu;
mod grade_look;
mod grade_perf;
mod grade_renderer;
mod grade_stream;
mod own_device;
mod pass_formats;
mod post_blur_first_person;
mod post_blur_gather_twin;
mod post_blur_identity;
mod post_blur_leak;
mod post_blur_quad;
mod post_blur_quality;
mod post_blur_settings;
mod post_shafts_accumulation;
mod post_shafts_behind;
mod scopes;
mod taa;
mod taa_ghost;
