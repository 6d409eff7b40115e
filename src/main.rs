//! The `lagrange` binary: parse the command line, dispatch, exit with the command's code.
#![forbid(unsafe_code)]
use clap::Parser;

fn main() {
    let cli = lagrange::cli::Cli::parse();
    let code = lagrange::cli::run(cli, &mut std::io::stdout().lock(), &mut std::io::stderr().lock());
    std::process::exit(code);
}
