//! Commands the original accepts that bloks3d refuses, each with its reason. A refused command is
//! reported as an error, never skipped in silence; the reader then goes on at the next command.

use super::{Command, CommandSpec, Layer, ParseCx};
use crate::deck::{PResult, Reader};

fn parse(r: &mut Reader<'_>, _cx: &ParseCx<'_>) -> PResult<Box<dyn Command>> {
    Err(r.error(r.here(), "this command is not carried out by bloks3d"))
}

const fn refused(name: &'static str, layer: Layer, reason: &'static str) -> CommandSpec {
    CommandSpec {
        name,
        layer,
        about: reason,
        parse,
        refused: Some(reason),
        unparsed: super::Unparsed::ForgetsCounts,
        leftover_help: None,
    }
}

/// WSNG: single-precision restart.
pub const WSNG: CommandSpec = refused(
    "WSNG",
    Layer::Base2005,
    "WSNG writes a single-precision restart that the original marks unfinished and RRST cannot read; use WRST",
);
/// MBLKD.
pub const MBLKD: CommandSpec = refused(
    "MBLKD",
    Layer::Later2017,
    "MBLKD (a later, liwei command) is not carried out by bloks3d",
);
/// RUNSTATIC.
pub const RUNSTATIC: CommandSpec = refused(
    "RUNSTATIC",
    Layer::Later2017,
    "RUNSTATIC (a later, liwei command) drives the hard-coded master 97 of one triaxial set-up; bloks3d does not carry it out",
);
/// RUNDYNAMIC.
pub const RUNDYNAMIC: CommandSpec = refused(
    "RUNDYNAMIC",
    Layer::Later2017,
    "RUNDYNAMIC (a later, liwei command) drives the hard-coded master 97 of one triaxial set-up; bloks3d does not carry it out",
);
/// APIDCF.
pub const APIDCF: CommandSpec = refused(
    "APIDCF",
    Layer::Later2017,
    "APIDCF (a later, liwei command: a PID force on sleeper blocks, with shared error states) is not carried out by bloks3d",
);
/// ACPM.
pub const ACPM: CommandSpec = refused(
    "ACPM",
    Layer::Later2017,
    "ACPM (a later, liwei command) loads hard-coded membrane blocks 1-96 of one triaxial set-up; bloks3d does not carry it out",
);
