//! The `seafrost` command: render, view, bench, ocean, grade.

mod cmd;
mod error;

use clap::{Parser, Subcommand};
use error::CliError;

#[derive(Parser, Debug)]
#[command(name = "seafrost", version, about = "Crysis next-gen effects on wgpu")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Render headless and report per-pass GPU time, draw calls and triangles.
    Bench(cmd::bench::BenchArgs),
    /// Render frames of a scene to PNG (tonemapped) or EXR (linear HDR).
    Render(cmd::render::RenderArgs),
    /// Simulate the CPU ocean and write displacement/J as float32 OpenEXR.
    Ocean(cmd::ocean::OceanArgs),
    /// Open a window with a fly camera and live settings panels.
    View(cmd::view::ViewArgs),
    /// Grade an image with a look, or bake/apply .cube LUTs.
    Grade(cmd::grade::GradeArgs),
}

fn main() {
    quiet_headless_start();
    // EGL reports, at error level, each platform display it tries before the one that works
    // ("eglInitialize ... DRI2: failed to load driver" on a machine without a GPU); what
    // matters reaches us as a `GpuError`. `RUST_LOG` still shows them.
    env_logger::Builder::from_env(
        env_logger::Env::default().default_filter_or("warn,wgpu_hal::gles::egl=off"),
    )
    .init();
    let cli = Cli::parse(); // clap exits with code 2 on usage errors
    let result = match &cli.command {
        Command::Render(a) => cmd::render::run(a),
        Command::Bench(a) => cmd::bench::run(a),
        Command::Ocean(a) => cmd::ocean::run(a),
        Command::Grade(a) => cmd::grade::run(a),
        Command::View(a) => cmd::view::run(a),
    };
    if let Err(e) = result {
        let code = e.exit_code();
        eprintln!("seafrost: error: {e}");
        std::process::exit(code);
    }
}

/// On a machine without a display session (`XDG_RUNTIME_DIR` unset: a server, CI, a
/// container), Mesa's Vulkan device-selection layer connects to Wayland to learn the default
/// GPU, and libwayland prints "error: XDG_RUNTIME_DIR is invalid or not set in the
/// environment." twice, on a command that then succeeds. There is no session to ask, and wgpu
/// chooses the adapter itself, so the layer is switched off (its documented
/// `NODEVICE_SELECT`), unless the user set it either way. `view` needs a display and keeps it.
fn quiet_headless_start() {
    let headless = std::env::args().nth(1).is_some_and(|c| c != "view");
    if headless
        && std::env::var_os("XDG_RUNTIME_DIR").is_none()
        && std::env::var_os("NODEVICE_SELECT").is_none()
    {
        // SAFETY: first thing in `main`, before any other thread exists.
        unsafe { std::env::set_var("NODEVICE_SELECT", "1") };
    }
}

#[allow(dead_code)]
fn _assert_error_type(_: CliError) {}
