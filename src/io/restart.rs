//! Restart files: the one module that knows their byte layout (bincode 2 with serde today; a
//! move to another serde format touches this file only).
//!
//! Layout (all integers little-endian):
//!
//! | bytes | what |
//! |---|---|
//! | 8 | magic `BLOKS3DR` |
//! | 4 | restart format version ([`FORMAT_VERSION`]) |
//! | 4 | header length H |
//! | 4 | CRC-32 of the header bytes |
//! | H | header ([`RestartHeader`], bincode) |
//! | 8 | payload length P |
//! | 4 | CRC-32 of the payload bytes |
//! | P | payload (the engine and interpreter state, bincode) |
//!
//! Files are written safely: a temporary file beside the target, fsync, rename, fsync of the
//! folder. A kill at any moment leaves the previous file whole and the new one whole or absent.

use serde::{Deserialize, Serialize, de::DeserializeOwned};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The magic bytes every bloks3d restart starts with.
pub const MAGIC: &[u8; 8] = b"BLOKS3DR";
/// The restart format version this build writes.
///
/// Version 2 (issue 4) added the pressure BC (`engine::bc::BcLaw::Pressure`, appended after the
/// older variants), so every version-1 payload decodes unchanged as version 2: this build reads
/// both ([`READS_VERSIONS`]). A build that reads only version 1 refuses a version-2 file with a
/// clear message instead of a decode error on a BC it does not know.
///
/// Version 3 (issue 16) appends the model extensions to the world (the HRTZ, WEAR and PLST
/// tables, the wear work of the surfaces, the work totals and each pair slot's plastic
/// overlap; docs/mechanisms.md), and names the tilt BC (`BcLaw::Tilt`, issue 15, appended
/// after `Pressure`, no state; `MasterControl::no_spin` is rebuilt from the BCs every cycle).
/// A version-1 or 2 payload is read with no mechanisms: the
/// world's decoder asks [`decoding_version`] which layout it reads.
///
/// Version 4 (issue 16, BRKG) appends breakage: the per-material Weibull table and its seed,
/// each stone's drawn strength, which blocks are fragments, and the break and fines counts
/// (docs/mechanisms.md). A version-1, 2 or 3 payload is read with no breakage.
///
/// Version 5 (issue 18) appends to the header the deck's absolute path and the run's working
/// folder ([`RestartHeader::deck_abs_path`], [`RestartHeader::run_dir`]), so that a resume
/// from another folder finds the deck, the run folder and the library; the payload is the
/// version-4 one. An older header reads with both empty.
///
/// Version 6 (issue 15, LDMP and CDMP) appends to the world the damping options
/// (`engine::Damping`: the blocks' local damping α, the per-pair dashpot ratio); an older
/// payload reads with both off.
///
/// Version 7 (issue 19, PBND) appends to the world its periodic axes (`engine::Periodic`); an
/// older payload reads with none.
///
/// Version 8 (issue 15, CPTD) appends to the world the contact points' depth rule
/// (`engine::PointDepth`); an older payload reads with the original's.
///
/// Version 9 (issue 15, VOLC) adds to that rule its third form, the overlap volume
/// (`engine::PointDepth::Volume`); the layout is version 8's, which reads as before.
pub const FORMAT_VERSION: u32 = 9;
/// The restart format versions this build reads.
pub const READS_VERSIONS: [u32; 9] = [1, 2, 3, 4, 5, 6, 7, 8, 9];

thread_local! {
    static DECODING: std::cell::Cell<u32> = const { std::cell::Cell::new(FORMAT_VERSION) };
}

/// The format version of the payload being decoded on this thread ([`FORMAT_VERSION`] outside
/// [`decode`]): the one switch by which a payload type reads an older layout.
pub fn decoding_version() -> u32 {
    DECODING.with(|v| v.get())
}

/// Sets [`decoding_version`] for the life of the guard.
struct DecodingAs(u32);

impl DecodingAs {
    fn new(version: u32) -> DecodingAs {
        DecodingAs(DECODING.with(|v| v.replace(version)))
    }
}

impl Drop for DecodingAs {
    fn drop(&mut self) {
        DECODING.with(|v| v.set(self.0));
    }
}

/// Where in a deck a restart was written.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct DeckPosition {
    /// Stage index within the deck file (0-based).
    pub stage: usize,
    /// Command index within the stage (0-based); the command that was running or last completed.
    pub command: usize,
    /// Cycle within the RUNN being executed (0 when not inside a RUNN).
    pub cycle_in_runn: u64,
    /// Whether the command at `command` has completed (resume starts at the next one).
    pub command_done: bool,
}

/// What a restart says about itself; readable without decoding the payload.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RestartHeader {
    /// Version of bloks3d that wrote the file.
    pub bloks3d_version: String,
    /// Path of the deck as given to `run`.
    pub deck_path: String,
    /// Hash of the deck text (hex), the deck's identity.
    pub deck_hash: String,
    /// Position in the deck.
    pub position: DeckPosition,
    /// Total cycles run so far (all RUNNs).
    pub total_cycles: u64,
    /// Simulated time (s).
    pub time: f64,
    /// Counts: live blocks, masters, planes, contacts.
    pub blocks: usize,
    /// Number of masters.
    pub masters: usize,
    /// Number of planes.
    pub planes: usize,
    /// Number of contacts.
    pub contacts: usize,
    /// Hash of the full physical state (hex).
    pub state_hash: String,
    /// The deck's absolute path when the restart was written (version 5; empty before).
    pub deck_abs_path: String,
    /// The working folder (absolute) of the run: relative paths of its settings (deck, run
    /// folder, library) are relative to it (version 5; empty before).
    pub run_dir: String,
}

/// The header of versions 1 to 4: [`RestartHeader`] without its version-5 fields.
#[derive(Deserialize)]
struct HeaderV4 {
    bloks3d_version: String,
    deck_path: String,
    deck_hash: String,
    position: DeckPosition,
    total_cycles: u64,
    time: f64,
    blocks: usize,
    masters: usize,
    planes: usize,
    contacts: usize,
    state_hash: String,
}

impl From<HeaderV4> for RestartHeader {
    fn from(h: HeaderV4) -> RestartHeader {
        RestartHeader {
            bloks3d_version: h.bloks3d_version,
            deck_path: h.deck_path,
            deck_hash: h.deck_hash,
            position: h.position,
            total_cycles: h.total_cycles,
            time: h.time,
            blocks: h.blocks,
            masters: h.masters,
            planes: h.planes,
            contacts: h.contacts,
            state_hash: h.state_hash,
            deck_abs_path: String::new(),
            run_dir: String::new(),
        }
    }
}

/// Decodes header bytes of format `version`.
fn decode_header_bytes(
    bytes: &[u8],
    version: u32,
) -> Result<RestartHeader, bincode::error::DecodeError> {
    let (h, used) = if version >= 5 {
        bincode::serde::decode_from_slice::<RestartHeader, _>(bytes, config())?
    } else {
        let (h, used) = bincode::serde::decode_from_slice::<HeaderV4, _>(bytes, config())?;
        (h.into(), used)
    };
    if used != bytes.len() {
        return Err(bincode::error::DecodeError::OtherString(format!(
            "{used} of {} header bytes decoded",
            bytes.len()
        )));
    }
    Ok(h)
}

/// Why a restart could not be read or written.
#[derive(Debug, thiserror::Error)]
pub enum RestartError {
    /// The file could not be opened, read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The file does not start with the bloks3d magic bytes.
    #[error(
        "{path}: not a bloks3d restart file (magic bytes are {found:?}, expected \"BLOKS3DR\"); legacy BLOKS3D binary restarts cannot be read"
    )]
    NotARestart {
        /// The file.
        path: PathBuf,
        /// The first bytes found.
        found: String,
    },
    /// The restart was written in a format version this build does not read.
    #[error(
        "{path}: restart format version {found} is not supported by this build (it reads versions {reads}); it was written by bloks3d {writer}"
    )]
    WrongVersion {
        /// The file.
        path: PathBuf,
        /// Version in the file.
        found: u32,
        /// Newest version this build reads.
        supported: u32,
        /// The versions this build reads ([`READS_VERSIONS`]), as a list.
        reads: String,
        /// bloks3d version that wrote it, if the header could be read.
        writer: String,
    },
    /// The file ends before the lengths in it say it should.
    #[error(
        "{path}: restart file is truncated: {what} needs {needed} bytes but only {available} remain (was the write interrupted?)"
    )]
    Truncated {
        /// The file.
        path: PathBuf,
        /// Which part is cut off.
        what: &'static str,
        /// Bytes needed.
        needed: u64,
        /// Bytes available.
        available: u64,
    },
    /// A checksum does not match: the file was changed or damaged.
    #[error(
        "{path}: restart file is corrupted: the {what} checksum is {found:08x} but the file says {stored:08x}"
    )]
    Corrupted {
        /// The file.
        path: PathBuf,
        /// Header or payload.
        what: &'static str,
        /// Checksum stored in the file.
        stored: u32,
        /// Checksum of the bytes found.
        found: u32,
    },
    /// Bytes after the payload.
    #[error("{path}: restart file has {extra} unexpected bytes after its payload")]
    TrailingBytes {
        /// The file.
        path: PathBuf,
        /// How many.
        extra: u64,
    },
    /// The bytes passed their checksum but do not decode (a build mismatch).
    #[error("{path}: restart {what} does not decode: {detail}")]
    Decode {
        /// The file.
        path: PathBuf,
        /// Header or payload.
        what: &'static str,
        /// Decoder message.
        detail: String,
    },
    /// The restart belongs to another deck.
    #[error(
        "{path}: restart was written by deck {found_path} (hash {found_hash}), not by this deck (hash {expected_hash}); pass --deck with the deck that wrote it"
    )]
    WrongDeck {
        /// The file.
        path: PathBuf,
        /// Deck path recorded in the restart.
        found_path: String,
        /// Deck hash recorded in the restart.
        found_hash: String,
        /// Hash of the deck given.
        expected_hash: String,
    },
    /// The state could not be encoded.
    #[error("{path}: could not encode the restart: {detail}")]
    Encode {
        /// The file.
        path: PathBuf,
        /// Encoder message.
        detail: String,
    },
}

fn config() -> bincode::config::Configuration {
    bincode::config::standard()
}

/// Encodes a complete restart file image.
pub fn encode<P: Serialize>(
    path: &Path,
    header: &RestartHeader,
    payload: &P,
) -> Result<Vec<u8>, RestartError> {
    let enc = |e: bincode::error::EncodeError| RestartError::Encode {
        path: path.to_path_buf(),
        detail: e.to_string(),
    };
    let h = bincode::serde::encode_to_vec(header, config()).map_err(enc)?;
    let p = bincode::serde::encode_to_vec(payload, config()).map_err(enc)?;
    let mut out = Vec::with_capacity(32 + h.len() + p.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(h.len() as u32).to_le_bytes());
    out.extend_from_slice(&crc32fast::hash(&h).to_le_bytes());
    out.extend_from_slice(&h);
    out.extend_from_slice(&(p.len() as u64).to_le_bytes());
    out.extend_from_slice(&crc32fast::hash(&p).to_le_bytes());
    out.extend_from_slice(&p);
    Ok(out)
}

/// Why `name` is not a plain restart name inside the run folder (`None` when it is one): a
/// restart name has no folder part (`/`, `\\`), is not `.` or `..`, does not start with `.`
/// (reserved for the run folder's lock and temporary files) and is not empty.
pub fn plain_name_problem(name: &str) -> Option<String> {
    if name.is_empty() {
        Some("a restart name is empty".into())
    } else if name.contains(['/', '\\', '\0']) {
        Some(format!(
            "'{}' has a folder part: restart names are plain file names inside the run folder",
            crate::deck::shorten(name, 60)
        ))
    } else if name.starts_with('.') {
        Some(format!(
            "'{}' starts with '.': such names are reserved for the run folder's own files",
            crate::deck::shorten(name, 60)
        ))
    } else {
        None
    }
}

/// Writes a restart file safely (temporary file, fsync, rename, fsync of the folder).
pub fn write<P: Serialize>(
    path: &Path,
    header: &RestartHeader,
    payload: &P,
) -> Result<(), RestartError> {
    let bytes = encode(path, header, payload)?;
    write_atomically(path, &bytes).map_err(|source| RestartError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Writes `bytes` to `path` so that `path` is always either its old content or the new one.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "restart".into());
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
    }
    std::fs::rename(&tmp, path)?;
    if let Ok(d) = std::fs::File::open(&dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

struct Reader<'a> {
    path: &'a Path,
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: u64, what: &'static str) -> Result<&'a [u8], RestartError> {
        let available = (self.bytes.len() - self.at) as u64;
        if n > available {
            return Err(RestartError::Truncated {
                path: self.path.to_path_buf(),
                what,
                needed: n,
                available,
            });
        }
        let s = &self.bytes[self.at..self.at + n as usize];
        self.at += n as usize;
        Ok(s)
    }
    fn u32(&mut self, what: &'static str) -> Result<u32, RestartError> {
        let b = self.take(4, what)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }
    fn u64(&mut self, what: &'static str) -> Result<u64, RestartError> {
        let b = self.take(8, what)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        Ok(u64::from_le_bytes(a))
    }
}

fn checked<'a>(r: &mut Reader<'a>, len: u64, what: &'static str) -> Result<&'a [u8], RestartError> {
    let stored = r.u32(what)?;
    let bytes = r.take(len, what)?;
    let found = crc32fast::hash(bytes);
    if found != stored {
        return Err(RestartError::Corrupted {
            path: r.path.to_path_buf(),
            what,
            stored,
            found,
        });
    }
    Ok(bytes)
}

/// Decodes the header of a restart image, checking magic, version and header checksum.
/// Returns the header and the reader positioned at the payload.
fn decode_header<'a>(
    path: &'a Path,
    bytes: &'a [u8],
) -> Result<(RestartHeader, u32, Reader<'a>), RestartError> {
    let mut r = Reader { path, bytes, at: 0 };
    let magic = r
        .take(8, "magic bytes")
        .map_err(|_| RestartError::NotARestart {
            path: path.to_path_buf(),
            found: String::from_utf8_lossy(&bytes[..bytes.len().min(8)]).into_owned(),
        })?;
    if magic != MAGIC {
        return Err(RestartError::NotARestart {
            path: path.to_path_buf(),
            found: String::from_utf8_lossy(magic).into_owned(),
        });
    }
    let version = r.u32("format version")?;
    let hlen = r.u32("header length")? as u64;
    let hbytes = checked(&mut r, hlen, "header")?;
    let header = decode_header_bytes(hbytes, version.min(FORMAT_VERSION));
    if !READS_VERSIONS.contains(&version) {
        return Err(RestartError::WrongVersion {
            path: path.to_path_buf(),
            found: version,
            supported: FORMAT_VERSION,
            reads: READS_VERSIONS
                .iter()
                .map(u32::to_string)
                .collect::<Vec<_>>()
                .join(", "),
            writer: header
                .map(|h| h.bloks3d_version)
                .unwrap_or_else(|_| "unknown".into()),
        });
    }
    let header = header.map_err(|e| RestartError::Decode {
        path: path.to_path_buf(),
        what: "header",
        detail: e.to_string(),
    })?;
    Ok((header, version, r))
}

/// Decodes a complete restart image.
pub fn decode<P: DeserializeOwned>(
    path: &Path,
    bytes: &[u8],
) -> Result<(RestartHeader, P), RestartError> {
    let (header, version, mut r) = decode_header(path, bytes)?;
    let plen = r.u64("payload length")?;
    let pbytes = checked(&mut r, plen, "payload")?;
    let extra = (bytes.len() - r.at) as u64;
    if extra > 0 {
        return Err(RestartError::TrailingBytes {
            path: path.to_path_buf(),
            extra,
        });
    }
    let _as = DecodingAs::new(version);
    let (payload, used) =
        bincode::serde::decode_from_slice(pbytes, config()).map_err(|e| RestartError::Decode {
            path: path.to_path_buf(),
            what: "payload",
            detail: e.to_string(),
        })?;
    if used != pbytes.len() {
        return Err(RestartError::Decode {
            path: path.to_path_buf(),
            what: "payload",
            detail: format!("{} of {} bytes decoded", used, pbytes.len()),
        });
    }
    Ok((header, payload))
}

fn read_bytes(path: &Path) -> Result<Vec<u8>, RestartError> {
    std::fs::read(path).map_err(|source| RestartError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Reads and fully checks a restart file.
pub fn read<P: DeserializeOwned>(path: &Path) -> Result<(RestartHeader, P), RestartError> {
    decode(path, &read_bytes(path)?)
}

/// Reads only the header (magic, version and header checksum are checked; the payload is not).
pub fn read_header(path: &Path) -> Result<RestartHeader, RestartError> {
    let bytes = read_bytes(path)?;
    decode_header(path, &bytes).map(|(h, _, _)| h)
}

/// Reads the header and verifies the payload checksum without decoding the payload.
pub fn read_header_verified(path: &Path) -> Result<RestartHeader, RestartError> {
    let bytes = read_bytes(path)?;
    let (header, _, mut r) = decode_header(path, &bytes)?;
    let plen = r.u64("payload length")?;
    checked(&mut r, plen, "payload")?;
    let extra = (bytes.len() - r.at) as u64;
    if extra > 0 {
        return Err(RestartError::TrailingBytes {
            path: path.to_path_buf(),
            extra,
        });
    }
    Ok(header)
}

/// The format version a restart file was written with (after checking it is one this build
/// reads and that both checksums hold); the file is read once.
pub fn file_version(path: &Path) -> Result<u32, RestartError> {
    let bytes = read_bytes(path)?;
    let (_, _, mut r) = decode_header(path, &bytes)?;
    let plen = r.u64("payload length")?;
    checked(&mut r, plen, "payload")?;
    // decode_header has read and accepted the 4 version bytes after the magic.
    let v: [u8; 4] = bytes[MAGIC.len()..MAGIC.len() + 4]
        .try_into()
        .map_err(|_| RestartError::Truncated {
            path: path.to_path_buf(),
            what: "format version",
            needed: 4,
            available: 0,
        })?;
    Ok(u32::from_le_bytes(v))
}

/// Refuses a restart whose deck identity differs from `deck_hash`.
pub fn check_deck(
    path: &Path,
    header: &RestartHeader,
    deck_hash: &str,
) -> Result<(), RestartError> {
    if header.deck_hash != deck_hash {
        return Err(RestartError::WrongDeck {
            path: path.to_path_buf(),
            found_path: header.deck_path.clone(),
            found_hash: header.deck_hash.clone(),
            expected_hash: deck_hash.to_string(),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    struct State {
        x: Vec<f64>,
        n: u64,
    }

    fn sample() -> (RestartHeader, State) {
        let h = RestartHeader {
            bloks3d_version: "0.1.0".into(),
            deck_path: "decks/a.deck".into(),
            deck_hash: "abc".into(),
            total_cycles: 7,
            ..Default::default()
        };
        (
            h,
            State {
                x: vec![0.1, -0.0, f64::MIN_POSITIVE, 1e300],
                n: 42,
            },
        )
    }

    #[test]
    fn round_trip_is_bit_exact() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r_10");
        let (h, s) = sample();
        write(&p, &h, &s).unwrap();
        let (h2, s2): (RestartHeader, State) = read(&p).unwrap();
        assert_eq!(h, h2);
        assert_eq!(
            s.x.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            s2.x.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
        assert_eq!(read_header(&p).unwrap(), h);
        // No temporary file is left behind.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn every_single_byte_corruption_is_refused() {
        let (h, s) = sample();
        let p = Path::new("r");
        let good = encode(p, &h, &s).unwrap();
        for i in 0..good.len() {
            let mut bad = good.clone();
            bad[i] ^= 0x5a;
            assert!(
                decode::<State>(p, &bad).is_err(),
                "byte {i} flipped but accepted"
            );
        }
    }

    #[test]
    fn each_damage_has_its_own_error() {
        let (h, s) = sample();
        let p = Path::new("r");
        let good = encode(p, &h, &s).unwrap();
        // Payload byte flipped: payload checksum.
        let mut bad = good.clone();
        let last = bad.len() - 1;
        bad[last] ^= 1;
        assert!(matches!(
            decode::<State>(p, &bad),
            Err(RestartError::Corrupted {
                what: "payload",
                ..
            })
        ));
        // Truncated.
        let e = decode::<State>(p, &good[..good.len() - 3]).unwrap_err();
        assert!(
            matches!(
                e,
                RestartError::Truncated {
                    what: "payload",
                    ..
                }
            ),
            "{e}"
        );
        assert!(e.to_string().contains("truncated"));
        // Wrong version: both numbers in the message.
        let mut bad = good.clone();
        bad[8..12].copy_from_slice(&99u32.to_le_bytes());
        let e = decode::<State>(p, &bad).unwrap_err();
        assert!(matches!(
            e,
            RestartError::WrongVersion {
                found: 99,
                supported: FORMAT_VERSION,
                ..
            }
        ));
        assert!(
            e.to_string().contains("99") && e.to_string().contains(&FORMAT_VERSION.to_string())
        );
        // Not a restart at all.
        assert!(matches!(
            decode::<State>(p, b"hello world, not a restart"),
            Err(RestartError::NotARestart { .. })
        ));
        assert!(matches!(
            decode::<State>(p, b""),
            Err(RestartError::NotARestart { .. })
        ));
        // Wrong deck.
        assert!(matches!(
            check_deck(p, &h, "def"),
            Err(RestartError::WrongDeck { .. })
        ));
        assert!(check_deck(p, &h, "abc").is_ok());
    }
}
