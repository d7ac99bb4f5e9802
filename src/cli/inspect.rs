//! `bloks3d inspect RESTART`: prints a restart's header, counts, deck position and state hash,
//! after checking both checksums.

use crate::io::restart;
use std::path::PathBuf;

/// Arguments of `bloks3d inspect`.
#[derive(clap::Args)]
pub struct Args {
    /// The restart file.
    pub restart: PathBuf,
}

/// Prints `name: value` lines; exit 0, or 1 when the file is refused.
pub fn run(args: Args) -> anyhow::Result<i32> {
    match restart::read_header_verified(&args.restart) {
        Ok(h) => {
            println!("file: {}", args.restart.display());
            let v = restart::file_version(&args.restart).unwrap_or(restart::FORMAT_VERSION);
            println!("format_version: {v}");
            println!("bloks3d_version: {}", h.bloks3d_version);
            println!("deck: {}", h.deck_path);
            if !h.deck_abs_path.is_empty() {
                println!("deck_absolute: {}", h.deck_abs_path);
            }
            if !h.run_dir.is_empty() {
                println!("run_dir: {}", h.run_dir);
            }
            println!("deck_hash: {}", h.deck_hash);
            // Numbered from 1, as `check`, the run log and the progress lines number them.
            println!(
                "position: stage {} command {} cycle {}{}",
                h.position.stage + 1,
                h.position.command + 1,
                h.position.cycle_in_runn,
                if h.position.command_done {
                    " (command done)"
                } else {
                    ""
                }
            );
            println!("cycle: {}", h.total_cycles);
            println!("time: {:e}", h.time);
            println!("blocks: {}", h.blocks);
            println!("masters: {}", h.masters);
            println!("planes: {}", h.planes);
            println!("contacts: {}", h.contacts);
            println!("state_hash: {}", h.state_hash);
            Ok(0)
        }
        Err(e) => {
            eprintln!("error: {e}");
            Ok(1)
        }
    }
}
