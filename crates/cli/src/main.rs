//! `illume`: render the lighting lecture from the command line.
//!
//! Exit codes: 0 success; 2 bad input or usage (a flag, a value out of range, a file that is
//! missing or malformed); 1 any other failure (e.g. the output cannot be written, or a
//! threshold of `illume diff` is not met); 130 interrupted (Ctrl-C, SIGTERM), with no
//! temporary file left behind.

#![forbid(unsafe_code)]

/// `println!` through [`print_stdout`]: a closed pipe is not an error, any other failure
/// is a [`Failure`]; use as `outln!(...)?`.
macro_rules! outln {
    () => {
        $crate::print_stdout("\n")
    };
    ($($arg:tt)*) => {
        $crate::print_stdout(&format!("{}\n", format_args!($($arg)*)))
    };
}

/// `eprintln!` that ignores a closed or failing stderr, where `eprintln!` would panic: a
/// message is worth a line, not a crash.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}

mod args;
mod bench;
mod diff;
mod display;
#[cfg(test)]
mod front_ends;
mod gallery;
mod llvmpipe;
mod pool;
mod progress;
mod render;
mod scene_args;
mod view;

use clap::Parser;
use std::process::ExitCode;

/// A failure, with the exit code it maps to.
#[derive(Debug)]
pub enum Failure {
    /// Bad input or usage: exit code 2.
    Input(illume_scene::InputError),
    /// Anything else: exit code 1.
    Other(String),
    /// A threshold of `illume diff` failed: exit code 1.
    Threshold(String),
}

impl From<illume_scene::InputError> for Failure {
    fn from(e: illume_scene::InputError) -> Failure {
        Failure::Input(e)
    }
}

/// Writes `text` to standard output. A closed pipe (`illume diff a b | head -1`) is not an
/// error: the reader wanted no more, so the rest is dropped quietly; any other failure
/// (`> /dev/full`) is one.
pub fn print_stdout(text: &str) -> Result<(), Failure> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(Failure::Other(format!("cannot write to standard output: {e}"))),
    }
}

/// Sets the pixel loops' instruction set for the run (`--simd`).
fn choose_simd(arg: args::SimdArg) -> Result<(), Failure> {
    use illume_raster::simd::Simd;
    let simd = match arg {
        args::SimdArg::Auto => return Ok(()),
        args::SimdArg::Portable => Simd::Portable,
        args::SimdArg::Avx2 => Simd::Avx2,
    };
    simd.set().map_err(|s| {
        illume_scene::InputError::at_key(
            "--simd",
            format!("this CPU has no {}; use auto or portable", s.name()),
        )
        .into()
    })
}

fn main() -> ExitCode {
    // Before anything runs on it: the global pool's workers get stacks a debug build's pixel
    // loops fit in (see illume_raster::THREAD_STACK).
    pool::init_global_pool();
    // Ctrl-C, SIGTERM or SIGHUP: remove the outputs' temporary files, then end as an
    // interrupted program does (exit code 130).
    let _ = ctrlc::set_handler(|| {
        illume_raster::output::remove_pending();
        std::process::exit(130);
    });
    let cli = args::Cli::parse();
    // What files may refer to, for the whole run (see illume_scene::confine).
    let scene = match &cli.command {
        args::Command::Render(a) => Some(&a.scene),
        args::Command::Bench(a) => Some(&a.scene),
        args::Command::View(a) => Some(&a.scene),
        args::Command::Diff(_) | args::Command::Gallery(_) => None,
    };
    illume_scene::confine::set_allow_outside(scene.is_some_and(|s| s.allow_outside));
    // OBJ files without normals: face normals unless --normals average (see illume_scene::obj).
    illume_scene::obj::set_average_missing_normals(
        scene.is_some_and(|s| s.normals == args::NormalsArg::Average),
    );
    let result = match choose_simd(cli.simd) {
        Err(e) => Err(e),
        Ok(()) => match cli.command {
            args::Command::Render(a) => render::run(&a),
            args::Command::Diff(a) => diff::run(&a),
            args::Command::Gallery(a) => gallery::run(&a),
            args::Command::Bench(a) => bench::run(&a),
            args::Command::View(a) => view::run(&a),
        },
    };
    // The message goes to stderr if it can (a closed stderr must not turn the exit code
    // into a panic's 101).
    let say = |text: String| {
        use std::io::Write;
        let _ = writeln!(std::io::stderr(), "{text}");
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Input(e)) => {
            say(format!("illume: error: {e}"));
            ExitCode::from(2)
        }
        Err(Failure::Other(e)) => {
            say(format!("illume: error: {e}"));
            ExitCode::from(1)
        }
        Err(Failure::Threshold(e)) => {
            say(format!("illume: diff failed: {e}"));
            ExitCode::from(1)
        }
    }
}
