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
//! The payload is a sequence of [`Persist`] values: fixed-width integers and IEEE-754 bit
//! patterns (so every `f64`, NaN included, comes back with the same bits), and length-prefixed
//! sequences. Reading never trusts a length: a sequence longer than the bytes left is refused
//! before anything is allocated, so a hostile file cannot make the reader panic, hang or
//! exhaust memory (tests/fuzz_checkpoint.rs).
//!
//! [`Simulation::save_state`](crate::Simulation::save_state) and
//! [`Simulation::restore_state`](crate::Simulation::restore_state) put a simulation's dynamic
//! state into a payload; [`crate::scene`] adds the loading run and the output schedule, and
//! `iksph run --resume DIR` continues from it with bitwise the same result (docs/reliability.md).

use crate::failure::FailureMode;
use crate::math::{Stress, Vector};
use std::io::Write;
use std::path::{Path, PathBuf};

/// First eight bytes of every checkpoint file.
pub const MAGIC: &[u8; 8] = b"IKSPHCKP";
/// The format version this build writes and reads. Bumped whenever the payload layout changes.
pub const FORMAT_VERSION: u32 = 1;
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

/// Builds a checkpoint payload.
#[derive(Clone, Debug, Default)]
pub struct Encoder {
    bytes: Vec<u8>,
}

impl Encoder {
    /// Append one value.
    pub fn put<T: Persist>(&mut self, value: &T) -> &mut Self {
        value.put(self);
        self
    }
    /// Append raw bytes.
    pub fn raw(&mut self, bytes: &[u8]) -> &mut Self {
        self.bytes.extend_from_slice(bytes);
        self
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

/// Reads a checkpoint payload; every read is bounds-checked.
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
    pub fn get<T: Persist>(&mut self) -> Result<T, CheckpointError> {
        T::get(self)
    }
    /// The next `n` raw bytes.
    pub fn raw(&mut self, n: usize) -> Result<&'a [u8], CheckpointError> {
        if n > self.remaining() {
            return Err(self.malformed(format!("{n} bytes needed, {} left", self.remaining())));
        }
        let s = &self.bytes[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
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
    /// Read a sequence length and check that it fits in what is left (at least `min_size`
    /// bytes per element), before anything is allocated.
    pub fn len_prefix(&mut self, min_size: usize) -> Result<usize, CheckpointError> {
        let at = self.pos;
        let n = u64::get(self)?;
        let fits = usize::try_from(n)
            .ok()
            .filter(|&n| n <= self.remaining() / min_size.max(1));
        fits.ok_or_else(|| CheckpointError::Malformed {
            path: PathBuf::new(),
            offset: at,
            what: format!("a sequence of {n} elements is longer than the file"),
        })
    }
    /// Read a sequence that must hold exactly `expected` elements (`what` names it in the
    /// error).
    pub fn vec_of_len<T: Persist>(
        &mut self,
        what: &str,
        expected: usize,
    ) -> Result<Vec<T>, CheckpointError> {
        let v: Vec<T> = self.get()?;
        if v.len() != expected {
            return Err(CheckpointError::mismatch(
                &format!("{what} count"),
                expected,
                v.len(),
            ));
        }
        Ok(v)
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

/// A value that goes into a checkpoint payload and comes back with the same bits.
///
/// Implement it for a custom [`FailureCriterion::History`](crate::failure::FailureCriterion)
/// to checkpoint simulations with that criterion:
///
/// ```
/// use iksph::checkpoint::{CheckpointError, Decoder, Encoder, Persist};
/// #[derive(Copy, Clone, Default, PartialEq, Debug)]
/// struct Damage(f64);
/// impl Persist for Damage {
///     const MIN_SIZE: usize = 8;
///     fn put(&self, e: &mut Encoder) { e.put(&self.0); }
///     fn get(d: &mut Decoder) -> Result<Self, CheckpointError> { Ok(Damage(d.get()?)) }
/// }
/// let mut e = Encoder::default();
/// e.put(&vec![Damage(0.25), Damage(f64::NAN)]);
/// let back: Vec<Damage> = Decoder::new(e.as_bytes()).get()?;
/// assert_eq!(back[0], Damage(0.25));
/// assert!(back[1].0.is_nan());
/// # Ok::<(), CheckpointError>(())
/// ```
pub trait Persist: Sized {
    /// The fewest bytes one encoded value takes (guards sequence lengths when reading).
    const MIN_SIZE: usize;
    /// Append the value.
    fn put(&self, e: &mut Encoder);
    /// Read a value written by [`Persist::put`].
    fn get(d: &mut Decoder) -> Result<Self, CheckpointError>;
}

macro_rules! persist_int {
    ($($t:ty),*) => {$(
        impl Persist for $t {
            const MIN_SIZE: usize = std::mem::size_of::<$t>();
            fn put(&self, e: &mut Encoder) {
                e.raw(&self.to_le_bytes());
            }
            fn get(d: &mut Decoder) -> Result<Self, CheckpointError> {
                let b = d.raw(std::mem::size_of::<$t>())?;
                let mut a = [0u8; std::mem::size_of::<$t>()];
                a.copy_from_slice(b);
                Ok(<$t>::from_le_bytes(a))
            }
        }
    )*};
}
persist_int!(u8, u32, u64);

impl Persist for f64 {
    const MIN_SIZE: usize = 8;
    fn put(&self, e: &mut Encoder) {
        e.put(&self.to_bits());
    }
    fn get(d: &mut Decoder) -> Result<Self, CheckpointError> {
        Ok(f64::from_bits(d.get()?))
    }
}

impl Persist for usize {
    const MIN_SIZE: usize = 8;
    fn put(&self, e: &mut Encoder) {
        e.put(&(*self as u64));
    }
    fn get(d: &mut Decoder) -> Result<Self, CheckpointError> {
        let v: u64 = d.get()?;
        usize::try_from(v).map_err(|_| d.malformed(format!("{v} does not fit in usize")))
    }
}

impl Persist for bool {
    const MIN_SIZE: usize = 1;
    fn put(&self, e: &mut Encoder) {
        e.put(&u8::from(*self));
    }
    fn get(d: &mut Decoder) -> Result<Self, CheckpointError> {
        match d.get::<u8>()? {
            0 => Ok(false),
            1 => Ok(true),
            b => Err(d.malformed(format!("{b} is not a boolean"))),
        }
    }
}

impl Persist for () {
    const MIN_SIZE: usize = 0;
    fn put(&self, _: &mut Encoder) {}
    fn get(_: &mut Decoder) -> Result<Self, CheckpointError> {
        Ok(())
    }
}

impl Persist for Vector {
    const MIN_SIZE: usize = 16;
    fn put(&self, e: &mut Encoder) {
        e.put(&self.x).put(&self.y);
    }
    fn get(d: &mut Decoder) -> Result<Self, CheckpointError> {
        Ok(Vector::new(d.get()?, d.get()?))
    }
}

impl Persist for FailureMode {
    const MIN_SIZE: usize = 1;
    fn put(&self, e: &mut Encoder) {
        e.put(&(*self as u8));
    }
    fn get(d: &mut Decoder) -> Result<Self, CheckpointError> {
        match d.get::<u8>()? {
            0 => Ok(FailureMode::Intact),
            1 => Ok(FailureMode::Tensile),
            2 => Ok(FailureMode::Shear),
            3 => Ok(FailureMode::PreExisting),
            b => Err(d.malformed(format!("{b} is not a failure mode"))),
        }
    }
}

impl Persist for String {
    const MIN_SIZE: usize = 8;
    fn put(&self, e: &mut Encoder) {
        e.put(&self.len()).raw(self.as_bytes());
    }
    fn get(d: &mut Decoder) -> Result<Self, CheckpointError> {
        let n = d.len_prefix(1)?;
        let b = d.raw(n)?;
        String::from_utf8(b.to_vec()).map_err(|_| d.malformed("a string is not UTF-8"))
    }
}

impl<T: Persist> Persist for Vec<T> {
    const MIN_SIZE: usize = 8;
    fn put(&self, e: &mut Encoder) {
        e.put(&self.len());
        for v in self {
            v.put(e);
        }
    }
    fn get(d: &mut Decoder) -> Result<Self, CheckpointError> {
        let n = d.len_prefix(T::MIN_SIZE)?;
        let mut v = Vec::with_capacity(n);
        for _ in 0..n {
            v.push(T::get(d)?);
        }
        Ok(v)
    }
}

impl<T: Persist> Persist for Option<T> {
    const MIN_SIZE: usize = 1;
    fn put(&self, e: &mut Encoder) {
        e.put(&self.is_some());
        if let Some(v) = self {
            v.put(e);
        }
    }
    fn get(d: &mut Decoder) -> Result<Self, CheckpointError> {
        Ok(if d.get::<bool>()? {
            Some(T::get(d)?)
        } else {
            None
        })
    }
}

impl<A: Persist, B: Persist> Persist for (A, B) {
    const MIN_SIZE: usize = A::MIN_SIZE + B::MIN_SIZE;
    fn put(&self, e: &mut Encoder) {
        self.0.put(e);
        self.1.put(e);
    }
    fn get(d: &mut Decoder) -> Result<Self, CheckpointError> {
        Ok((A::get(d)?, B::get(d)?))
    }
}

impl<T: Persist + Copy + Default, const N: usize> Persist for [T; N] {
    const MIN_SIZE: usize = N * T::MIN_SIZE;
    fn put(&self, e: &mut Encoder) {
        self.iter().for_each(|v| v.put(e));
    }
    fn get(d: &mut Decoder) -> Result<Self, CheckpointError> {
        let mut a = [T::default(); N];
        for v in &mut a {
            *v = T::get(d)?;
        }
        Ok(a)
    }
}

/// `impl Persist` for a struct from one list of its fields: `put` writes them in that order,
/// `get` reads them back in the same order (struct-expression fields are evaluated in the order
/// written), so the two can never disagree. `MIN_SIZE` is the sum over the fields' types.
macro_rules! persist_struct {
    ($t:ty { $($field:ident: $ft:ty),* $(,)? }) => {
        impl $crate::checkpoint::Persist for $t {
            const MIN_SIZE: usize = 0 $(+ <$ft as $crate::checkpoint::Persist>::MIN_SIZE)*;
            fn put(&self, e: &mut $crate::checkpoint::Encoder) {
                $( e.put::<$ft>(&self.$field); )*
            }
            fn get(
                d: &mut $crate::checkpoint::Decoder,
            ) -> Result<Self, $crate::checkpoint::CheckpointError> {
                Ok(Self { $( $field: d.get::<$ft>()? ),* })
            }
        }
    };
}
pub(crate) use persist_struct;

persist_struct!(Stress {
    xx: f64,
    yy: f64,
    xy: f64,
    zz: f64
});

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
pub fn read(path: &Path) -> Result<Vec<u8>, CheckpointError> {
    let bytes = std::fs::read(path).map_err(|e| CheckpointError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    decode_file(&bytes)
        .map(<[u8]>::to_vec)
        .map_err(|e| e.at(path))
}

/// Where [`write`] stops when told to (a testing aid for crash safety; see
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
    std::fs::rename(&tmp, path).map_err(io)
}

/// The temporary file [`write`] uses for `path`.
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

    #[test]
    fn round_trip_keeps_every_bit() {
        let mut e = Encoder::default();
        let v = vec![Vector::new(1.0, -0.0), Vector::new(f64::NAN, f64::INFINITY)];
        e.put(&v)
            .put(&Some(FailureMode::Shear))
            .put(&"ü".to_string());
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
    fn a_huge_length_is_refused_before_allocating() {
        let mut e = Encoder::default();
        e.put(&u64::MAX);
        let r: Result<Vec<f64>, _> = Decoder::new(e.as_bytes()).get();
        assert!(matches!(r, Err(CheckpointError::Malformed { .. })));
    }
}
