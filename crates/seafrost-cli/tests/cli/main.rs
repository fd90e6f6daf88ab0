//! The `seafrost` command from the outside (one test binary; each module was its own file under tests/).
//!
//! Run one former file with a filter on its module: `cargo test -p seafrost-cli --test cli -- MODULE::`.

mod aa_cli;
mod camera_cli;
mod fuzz_cli;
mod grade_cli;
mod ocean_cli;
mod reliability_cli;
mod render_cli;
mod soak_cli;
mod support;
mod view_cli;
mod view_tools_cli;
