//! The `bloks3d` command (`bloks3d --help`); everything it does is in the library.

fn main() {
    std::process::exit(bloks3d::cli::main());
}
