//! Command-line front end: argument definitions and one function per subcommand.
//!
//! Each command returns its exit code; output goes to the writer it is given, so tests and
//! the binary share the same code.

mod args;
mod commands;
mod coursework;

pub use args::{Cli, Command};
pub use commands::{run, show_text, validated, verdict_text};
