//! `illume`: render the lighting lecture from the command line.
//!
//! Exit codes: 0 success; 2 bad input or usage (a flag, a value out of range, a file that is
//! missing or malformed); 1 any other failure (e.g. the output cannot be written, or a
//! threshold of `illume diff` is not met).

mod args;
mod bench;
mod diff;
mod gallery;
mod llvmpipe;
mod progress;
mod render;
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

fn main() -> ExitCode {
    let cli = args::Cli::parse();
    let result = match cli.command {
        args::Command::Render(a) => render::run(&a),
        args::Command::Diff(a) => diff::run(&a),
        args::Command::Gallery(a) => gallery::run(&a),
        args::Command::Bench(a) => bench::run(&a),
        args::Command::View(a) => view::run(&a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Input(e)) => {
            eprintln!("illume: error: {e}");
            ExitCode::from(2)
        }
        Err(Failure::Other(e)) => {
            eprintln!("illume: error: {e}");
            ExitCode::from(1)
        }
        Err(Failure::Threshold(e)) => {
            eprintln!("illume: diff failed: {e}");
            ExitCode::from(1)
        }
    }
}
