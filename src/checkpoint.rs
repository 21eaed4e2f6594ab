//! Checkpoints: a versioned, checksummed binary format for the state of a run, written
//! atomically and read back with every byte checked.
//!
//! A checkpoint file is, little-endian throughout:
//!
//! | offset     | bytes | content                                              |
//! |------------|-------|------------------------------------------------------|
//! | 0          | 8     | magic `IKSPHCKP`                                     |
//! | 8          | 4     | format version ([`FORMAT_VERSION`])                  |
//! | 12         | 4     | reserved, 0                                          |
//! | 16         | 8     | payload length L                                     |
//! | 24         | L     | payload ([`Encoder`] / [`Decoder`] values)           |
//! | 24 + L     | 8     | FNV-1a 64 checksum of bytes 0 .. 24 + L              |
//!
//! The payload is a sequence of serde values in the compact [postcard](https://docs.rs/postcard)
//! format ([`Encoder`] / [`Decoder`]): varint integers and lengths, IEEE-754 bit patterns (so
//! every `f64`, NaN included, comes back with the same bits), length-prefixed sequences.
//! Reading never trusts a length (see [`Decoder`]), so a hostile file cannot make the reader
//! panic, hang or exhaust memory (the checkpoint fuzz tests). Anything that derives
//! `Serialize` and `Deserialize` goes in, e.g. a custom criterion's history.
//!
//! [`Simulation::save_state`](crate::Simulation::save_state) and
//! [`Simulation::restore_state`](crate::Simulation::restore_state) put a simulation's dynamic
//! state into a payload; [`crate::scene`] adds the loading run and the output schedule, and
//! `iksph run --resume DIR` continues from it with bitwise the same result (docs/reliability.md).

use crate::math::Vector;
use serde::Serialize;
use serde::de::DeserializeOwned;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

/// First eight bytes of every checkpoint file.
pub const MAGIC: &[u8; 8] = b"IKSPHCKP";
/// The format version this build writes and reads. Bumped whenever the payload layout changes
/// (5: snapshots carry each particle's dissipated energy; 4: the crack band's softening records and damage, samples carry the fracture energy;
/// 3: samples carry the lateral strain; 2: the postcard payload of iksph 0.2; 1 was a
/// hand-written encoding).
pub const FORMAT_VERSION: u32 = 5;
/// Header bytes before the payload.
const HEADER: usize = 24;
/// Checksum bytes after the payload.
const TRAILER: usize = 8;

/// Why a checkpoint cannot be used. Every variant names the file; none is ever a panic.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CheckpointError {
    /// The file cannot be read or written.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating-system error.
        message: String,
    },
    /// The file does not start with [`MAGIC`].
    #[error("{path} is not an iksph checkpoint (it does not start with \"IKSPHCKP\")")]
    NotACheckpoint {
        /// The file.
        path: PathBuf,
    },
    /// Written in another format version.
    #[error(
        "{path} is checkpoint format version {found}; this iksph reads version {expected} only"
    )]
    Version {
        /// The file.
        path: PathBuf,
        /// Version in the file.
        found: u32,
        /// [`FORMAT_VERSION`].
        expected: u32,
    },
    /// Shorter (or longer) than its header announces: a partial write or a damaged copy.
    #[error("{path} is truncated or padded: {len} bytes, its header announces {expected}")]
    Truncated {
        /// The file.
        path: PathBuf,
        /// Bytes in the file.
        len: u64,
        /// Bytes the header announces.
        expected: u64,
    },
    /// The checksum does not match the contents.
    #[error(
        "{path} is corrupted: its checksum is {stored:016x} but its contents hash to {computed:016x}"
    )]
    Checksum {
        /// The file.
        path: PathBuf,
        /// Checksum stored in the file.
        stored: u64,
        /// Checksum of the contents.
        computed: u64,
    },
    /// The payload does not decode (only possible for a file crafted with a valid checksum).
    #[error("{path}: malformed checkpoint payload at byte {offset}: {what}")]
    Malformed {
        /// The file.
        path: PathBuf,
        /// Payload offset where decoding stopped.
        offset: usize,
        /// What was wrong.
        what: String,
    },
    /// A value could not be written in the payload format (only possible for a custom type).
    #[error("cannot encode a checkpoint value: {what}")]
    Encode {
        /// What the encoder said.
        what: String,
    },
    /// A valid checkpoint of something else: another scene, another build, another particle
    /// count.
    #[error("{path} belongs to another run: its {what} is {found}, this run's is {expected}")]
    Mismatch {
        /// The file.
        path: PathBuf,
        /// What differs (e.g. "scene digest").
        what: String,
        /// This run's value.
        expected: String,
        /// The checkpoint's value.
        found: String,
    },
}

impl CheckpointError {
    /// The same error, naming `path` as the file.
    pub fn at(mut self, path: &Path) -> Self {
        match &mut self {
            Self::Io { path: p, .. }
            | Self::NotACheckpoint { path: p }
            | Self::Version { path: p, .. }
            | Self::Truncated { path: p, .. }
            | Self::Checksum { path: p, .. }
            | Self::Malformed { path: p, .. }
            | Self::Mismatch { path: p, .. } => *p = path.to_path_buf(),
            Self::Encode { .. } => {}
        }
        self
    }

    /// A [`CheckpointError::Mismatch`] (the path is set by [`CheckpointError::at`]).
    pub fn mismatch(what: &str, expected: impl ToString, found: impl ToString) -> Self {
        Self::Mismatch {
            path: PathBuf::new(),
            what: what.to_string(),
            expected: expected.to_string(),
            found: found.to_string(),
        }
    }
}

/// FNV-1a, 64 bit (Fowler–Noll–Vo): the checkpoint checksum and the state digest.
#[derive(Copy, Clone, Debug)]
pub(crate) struct Fnv1a(pub(crate) u64);

impl Default for Fnv1a {
    fn default() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv1a {
    pub(crate) fn bytes(&mut self, b: &[u8]) {
        for &b in b {
            self.0 = (self.0 ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    pub(crate) fn word(&mut self, w: u64) {
        self.bytes(&w.to_le_bytes());
    }
    pub(crate) fn words(&mut self, w: impl IntoIterator<Item = u64>) {
        w.into_iter().for_each(|w| self.word(w));
    }
    pub(crate) fn f64s(&mut self, v: impl IntoIterator<Item = f64>) {
        self.words(v.into_iter().map(f64::to_bits));
    }
    pub(crate) fn vectors(&mut self, v: &[Vector]) {
        self.f64s(v.iter().flat_map(|p| [p.x, p.y]));
    }
}

/// FNV-1a 64 of `bytes` (e.g. of a scene's exact text, to tie a checkpoint to its scene).
pub fn digest(bytes: &[u8]) -> u64 {
    let mut h = Fnv1a::default();
    h.bytes(bytes);
    h.0
}

/// Builds a checkpoint payload: a sequence of serde values in the
/// [postcard](https://docs.rs/postcard) format (varint integers and lengths, IEEE-754 bit
/// patterns for floats, so every `f64`, NaN included, comes back with the same bits).
#[derive(Clone, Debug, Default)]
pub struct Encoder {
    bytes: Vec<u8>,
}

impl Encoder {
    /// Append one value.
    ///
    /// # Errors
    /// [`CheckpointError::Encode`] when the value cannot be written in the format (a custom
    /// type whose `Serialize` writes a sequence of unknown length, say).
    pub fn put<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<&mut Self, CheckpointError> {
        let bytes = std::mem::take(&mut self.bytes);
        self.bytes = postcard::to_extend(value, bytes).map_err(|e| CheckpointError::Encode {
            what: e.to_string(),
        })?;
        Ok(self)
    }
    /// The payload so far.
    pub fn as_bytes(&self) -> &[u8] {
        &self.bytes
    }
    /// The payload.
    pub fn into_bytes(self) -> Vec<u8> {
        self.bytes
    }
}

/// Reads a checkpoint payload written by [`Encoder`]; every read is bounds-checked.
///
/// Decoding never trusts a length before allocating: serde preallocates at most 1 MiB for a
/// sequence, whatever its announced length, so a sequence longer than the bytes left fails
/// when the bytes run out; and a sequence whose element takes no bytes (a criterion history of
/// `()`) is read with [`Decoder::vec_of_len`], which checks the length against the simulation's
/// first, so a hostile length cannot make the reader loop.
///
/// ```
/// use iksph::checkpoint::{Decoder, Encoder};
/// let mut e = Encoder::default();
/// e.put(&vec![0.25f64, f64::NAN])?.put("ü")?;
/// let mut d = Decoder::new(e.as_bytes());
/// let back: Vec<f64> = d.get()?;
/// assert_eq!((back[0], back[1].is_nan()), (0.25, true));
/// assert_eq!(d.get::<String>()?, "ü");
/// d.finish()?;
/// # Ok::<(), iksph::checkpoint::CheckpointError>(())
/// ```
#[derive(Clone, Debug)]
pub struct Decoder<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Decoder<'a> {
    /// Read `bytes` from the start.
    pub fn new(bytes: &'a [u8]) -> Self {
        Self { bytes, pos: 0 }
    }
    /// Read one value.
    ///
    /// # Errors
    /// [`CheckpointError::Malformed`] (with the payload offset) when the bytes do not decode.
    pub fn get<T: DeserializeOwned>(&mut self) -> Result<T, CheckpointError> {
        match postcard::take_from_bytes::<T>(&self.bytes[self.pos..]) {
            Ok((v, rest)) => {
                self.pos = self.bytes.len() - rest.len();
                Ok(v)
            }
            Err(e) => Err(self.malformed(e.to_string())),
        }
    }
    /// Bytes not yet read.
    pub fn remaining(&self) -> usize {
        self.bytes.len() - self.pos
    }
    /// A [`CheckpointError::Malformed`] at the current offset.
    pub fn malformed(&self, what: impl Into<String>) -> CheckpointError {
        CheckpointError::Malformed {
            path: PathBuf::new(),
            offset: self.pos,
            what: what.into(),
        }
    }
    /// Read a sequence that must hold exactly `expected` elements (`what` names it in the
    /// error): the length is checked before any element is read.
    pub fn vec_of_len<T: DeserializeOwned>(
        &mut self,
        what: &str,
        expected: usize,
    ) -> Result<Vec<T>, CheckpointError> {
        // A sequence starts with its length, encoded as a `u64` is.
        let len = match postcard::take_from_bytes::<u64>(&self.bytes[self.pos..]) {
            Ok((len, _)) => len,
            Err(e) => return Err(self.malformed(e.to_string())),
        };
        if len != expected as u64 {
            return Err(CheckpointError::mismatch(
                &format!("{what} count"),
                expected,
                len,
            ));
        }
        self.get()
    }
    /// Succeeds only when every byte was read.
    pub fn finish(self) -> Result<(), CheckpointError> {
        if self.remaining() == 0 {
            Ok(())
        } else {
            Err(self.malformed(format!("{} unread bytes at the end", self.remaining())))
        }
    }
}

/// The whole file for `payload`: header, payload, checksum.
pub fn encode_file(payload: &[u8]) -> Vec<u8> {
    let mut b = Vec::with_capacity(HEADER + payload.len() + TRAILER);
    b.extend_from_slice(MAGIC);
    b.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    b.extend_from_slice(&0u32.to_le_bytes());
    b.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    b.extend_from_slice(payload);
    let sum = digest(&b);
    b.extend_from_slice(&sum.to_le_bytes());
    b
}

/// Check a whole file's header, length and checksum and return its payload. The errors carry
/// no path; [`read`] adds it.
pub fn decode_file(bytes: &[u8]) -> Result<&[u8], CheckpointError> {
    let path = PathBuf::new();
    let head = &bytes[..bytes.len().min(MAGIC.len())];
    if !MAGIC.starts_with(head) || bytes.is_empty() {
        return Err(if bytes.is_empty() {
            CheckpointError::Truncated {
                path,
                len: 0,
                expected: (HEADER + TRAILER) as u64,
            }
        } else {
            CheckpointError::NotACheckpoint { path }
        });
    }
    let word = |at: usize, n: usize| -> Option<u64> {
        let s = bytes.get(at..at + n)?;
        let mut a = [0u8; 8];
        a[..n].copy_from_slice(s);
        Some(u64::from_le_bytes(a))
    };
    let len = bytes.len() as u64;
    let Some(version) = word(8, 4) else {
        return Err(CheckpointError::Truncated {
            path,
            len,
            expected: (HEADER + TRAILER) as u64,
        });
    };
    if version != FORMAT_VERSION as u64 {
        return Err(CheckpointError::Version {
            path,
            found: version as u32,
            expected: FORMAT_VERSION,
        });
    }
    let Some(payload) = word(16, 8) else {
        return Err(CheckpointError::Truncated {
            path,
            len,
            expected: (HEADER + TRAILER) as u64,
        });
    };
    let expected = payload.saturating_add((HEADER + TRAILER) as u64);
    if expected != len {
        return Err(CheckpointError::Truncated {
            path,
            len,
            expected,
        });
    }
    let end = bytes.len() - TRAILER;
    let stored = word(end, 8).unwrap_or_default();
    let computed = digest(&bytes[..end]);
    if stored != computed {
        return Err(CheckpointError::Checksum {
            path,
            stored,
            computed,
        });
    }
    if word(12, 4) != Some(0) {
        return Err(CheckpointError::Malformed {
            path,
            offset: 0,
            what: "the reserved header word is not 0".into(),
        });
    }
    Ok(&bytes[HEADER..end])
}

/// Read and check a checkpoint file; returns its payload.
///
/// What is read is bounded by the header: the first 24 bytes are read and checked
/// (magic, version) first, and then exactly the length the header announces (plus the
/// checksum) and no more — a file whose announced payload exceeds [`MAX_PAYLOAD`], or that is
/// shorter or longer than announced, is refused before its payload is allocated.
pub fn read(path: &Path) -> Result<Vec<u8>, CheckpointError> {
    let io = |e: std::io::Error| CheckpointError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let mut f = std::fs::File::open(path).map_err(io)?;
    let len = f.metadata().map_err(io)?.len();
    let mut head = Vec::with_capacity(HEADER);
    (&mut f)
        .take(HEADER as u64)
        .read_to_end(&mut head)
        .map_err(io)?;
    let payload = check_header(&head, len).map_err(|e| e.at(path))?;
    let mut bytes = head;
    bytes
        .try_reserve_exact(payload as usize + TRAILER)
        .map_err(|_| CheckpointError::Malformed {
            path: path.to_path_buf(),
            offset: 16,
            what: format!("a payload of {payload} bytes does not fit in memory"),
        })?;
    f.take(payload + TRAILER as u64)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    decode_file(&bytes)
        .map(<[u8]>::to_vec)
        .map_err(|e| e.at(path))
}

/// The largest payload [`read`] accepts: 64 GiB (a checkpoint holds ≈ 100 B per particle and a
/// few snapshots of ≈ 25 B per particle: 10⁸ particles are ≈ 20 GB).
pub const MAX_PAYLOAD: u64 = 64 << 30;

/// Check the header bytes of a file of `len` bytes: magic, version, and an announced payload
/// that fits [`MAX_PAYLOAD`] and the file's size. Returns the payload length.
fn check_header(head: &[u8], len: u64) -> Result<u64, CheckpointError> {
    let path = PathBuf::new();
    if head.len() < HEADER {
        // Too short to hold a header: let `decode_file` name it (not a checkpoint, or
        // truncated).
        return decode_file(head).map(|_| 0);
    }
    if &head[..MAGIC.len()] != MAGIC {
        return Err(CheckpointError::NotACheckpoint { path });
    }
    let version = u32::from_le_bytes(head[8..12].try_into().unwrap_or_default());
    if version != FORMAT_VERSION {
        return Err(CheckpointError::Version {
            path,
            found: version,
            expected: FORMAT_VERSION,
        });
    }
    let payload = u64::from_le_bytes(head[16..24].try_into().unwrap_or_default());
    let expected = payload.saturating_add((HEADER + TRAILER) as u64);
    if payload > MAX_PAYLOAD || expected != len {
        return Err(CheckpointError::Truncated {
            path,
            len,
            expected,
        });
    }
    Ok(payload)
}

/// Where [`write()`] stops when told to (a testing aid for crash safety; see
/// docs/reliability.md).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum WriteStop {
    /// Write everything.
    Never,
    /// Write half of the file into the temporary file, then call the hook (which is expected
    /// never to return: the process waits there to be killed).
    Halfway,
}

/// Write `payload` as a checkpoint at `path`, atomically: into a temporary file in the same
/// folder, flushed to disk, then renamed over `path`. A crash at any moment leaves either the
/// previous checkpoint or the new one, never a mixture; a stale temporary file is ignored by
/// [`read`] and removed by the next write. `halfway` is called after half the bytes when
/// `stop` is [`WriteStop::Halfway`].
pub fn write(
    path: &Path,
    payload: &[u8],
    stop: WriteStop,
    halfway: impl FnOnce(),
) -> Result<(), CheckpointError> {
    let io = |e: std::io::Error| CheckpointError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let bytes = encode_file(payload);
    let tmp = temporary(path);
    {
        let mut f = std::fs::File::create(&tmp).map_err(io)?;
        let half = bytes.len() / 2;
        f.write_all(&bytes[..half]).map_err(io)?;
        if stop == WriteStop::Halfway {
            f.sync_all().map_err(io)?;
            halfway();
        }
        f.write_all(&bytes[half..]).map_err(io)?;
        f.sync_all().map_err(io)?;
    }
    crate::files::rename_durably(&tmp, path).map_err(io)
}

/// The temporary file [`write()`] uses for `path`.
pub fn temporary(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.partial"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::failure::FailureMode;
    use crate::math::Vector;

    #[test]
    fn round_trip_keeps_every_bit() {
        let mut e = Encoder::default();
        let v = vec![Vector::new(1.0, -0.0), Vector::new(f64::NAN, f64::INFINITY)];
        e.put(&v)
            .unwrap()
            .put(&Some(FailureMode::Shear))
            .unwrap()
            .put("ü")
            .unwrap();
        let file = encode_file(e.as_bytes());
        let mut d = Decoder::new(decode_file(&file).unwrap());
        let back: Vec<Vector> = d.get().unwrap();
        assert_eq!(back[0].y.to_bits(), (-0.0f64).to_bits());
        assert!(back[1].x.is_nan());
        assert_eq!(
            d.get::<Option<FailureMode>>().unwrap(),
            Some(FailureMode::Shear)
        );
        assert_eq!(d.get::<String>().unwrap(), "ü");
        d.finish().unwrap();
    }

    #[test]
    fn every_damage_is_named() {
        let file = encode_file(&[7u8; 40]);
        assert!(matches!(
            decode_file(&file[..file.len() - 1]),
            Err(CheckpointError::Truncated { .. })
        ));
        let mut flipped = file.clone();
        flipped[30] ^= 1;
        assert!(matches!(
            decode_file(&flipped),
            Err(CheckpointError::Checksum { .. })
        ));
        let mut other = file.clone();
        other[8] = 9;
        assert!(matches!(
            decode_file(&other),
            Err(CheckpointError::Version { found: 9, .. })
        ));
        assert!(matches!(
            decode_file(b"\x89PNG\r\n\x1a\n...."),
            Err(CheckpointError::NotACheckpoint { .. })
        ));
    }

    #[test]
    fn read_is_bounded_by_the_header() {
        let dir = std::env::temp_dir().join(format!("iksph_ck_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("c.bin");
        // A header announcing 2^62 payload bytes, in a 32-byte file: refused at the header.
        let mut file = encode_file(&[1u8; 0]);
        file[16..24].copy_from_slice(&(1u64 << 62).to_le_bytes());
        std::fs::write(&p, &file).unwrap();
        assert!(matches!(read(&p), Err(CheckpointError::Truncated { .. })));
        // A real one reads back.
        std::fs::write(&p, encode_file(b"abc")).unwrap();
        assert_eq!(read(&p).unwrap(), b"abc");
        // Not a checkpoint: refused after the first 24 bytes.
        std::fs::write(&p, vec![0u8; 1000]).unwrap();
        assert!(matches!(
            read(&p),
            Err(CheckpointError::NotACheckpoint { .. })
        ));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_huge_length_is_refused_before_allocating() {
        let mut e = Encoder::default();
        e.put(&u64::MAX).unwrap();
        let r: Result<Vec<f64>, _> = Decoder::new(e.as_bytes()).get();
        assert!(matches!(r, Err(CheckpointError::Malformed { .. })));
        // Zero-sized elements: the length is checked against the expected count first.
        let r: Result<Vec<()>, _> = Decoder::new(e.as_bytes()).vec_of_len("history", 3);
        assert!(matches!(r, Err(CheckpointError::Mismatch { .. })));
    }
}
