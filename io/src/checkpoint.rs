//! Checkpoint files: the complete evolving state of a run, for a restart that continues bit for
//! bit as the run would have (decision note 0015).
//!
//! A checkpoint holds the level's snapshot ([`LevelSnapshot`]), the adaptor's
//! ([`AdaptorSnapshot`], when the run refines), an opaque blob of the run driver's own state
//! (history so far, next output times, diagnostic tallies) and the resolved deck text. The file
//! is a small binary container:
//!
//! | bytes          | content                                                             |
//! |----------------|---------------------------------------------------------------------|
//! | 0 – 15         | signature `\x89DIDYMOS-CKPT\r\n\x1a`                                |
//! | 16 – 19        | format version, u32 little-endian ([`FORMAT_VERSION`])              |
//! | 20 – 23        | mesh dimension D, u32 little-endian                                 |
//! | 24 – 24 + L    | payload: the head (writer, time, cycle, deck) and the body (level,  |
//! |                | adaptor, driver blob), in the encoding below                        |
//! | then 8         | L, u64 little-endian                                                |
//! | then 8         | CRC-64/XZ of every byte before it, u64 little-endian                |
//! | last 8         | end marker `CKPT-END`                                               |
//!
//! The payload follows the serde structure of the snapshots, field by field in declaration
//! order, with no names or tags: integers and floats fixed-width little-endian (an `f64` as its
//! IEEE-754 bits, so every value, NaN payloads and signed zeros included, comes back
//! identical), `bool` one byte, strings, byte blobs, sequences and maps a u64 count then the
//! items, tuples and fixed arrays their items only, `Option` a byte 0/1 then the value, an enum
//! variant its u32 index then its fields.
//!
//! Files are written under a temporary name, flushed to disk and renamed
//! ([`crate::atomic::write_via_temporary`]), so the real name only ever holds a complete
//! checkpoint: the previous one until the new one is whole. Reading checks, in order, the
//! signature, the version (at a fixed place in every version), the dimension, the end marker
//! and length (a cut-short file), the checksum (any damaged byte), and that the payload decodes
//! to exactly its length.

use crate::atomic::{write_via_temporary, AtomicError, WriteError};
use didymos_physics::hydro::{AdaptorSnapshot, LevelSnapshot};
use serde::de::{self, DeserializeSeed, IntoDeserializer, Visitor};
use serde::ser::{self, Serialize};
use serde::Deserialize;
use std::fmt;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Version of the checkpoint format this build writes and reads. Raised whenever the layout of
/// the file or of any snapshot changes.
pub const FORMAT_VERSION: u32 = 1;

const MAGIC: [u8; 16] = *b"\x89DIDYMOS-CKPT\r\n\x1a";
const END: [u8; 8] = *b"CKPT-END";
const HEADER: usize = 24;
const TRAILER: usize = 24;

/// Everything a restart needs.
#[derive(Clone, Debug, PartialEq)]
pub struct Checkpoint<const D: usize> {
    /// The resolved deck the run was built from (TOML text).
    pub deck: String,
    /// The level's evolving state.
    pub level: LevelSnapshot<D>,
    /// The adaptor's tree, when the run refines.
    pub adaptor: Option<AdaptorSnapshot<D>>,
    /// The run driver's own state, opaque here.
    pub driver: Vec<u8>,
}

/// What [`read_info`] tells about a checkpoint without knowing its dimension.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckpointInfo {
    /// Format version.
    pub version: u32,
    /// Mesh dimension.
    pub dims: usize,
    /// The program and version that wrote it.
    pub writer: String,
    /// Simulated time of the state, s.
    pub time: f64,
    /// Cycle of the state.
    pub cycle: u64,
    /// The resolved deck (TOML text).
    pub deck: String,
    /// Size of the file, bytes.
    pub bytes: u64,
}

/// Error writing or reading a checkpoint.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    /// The file cannot be read.
    #[error("cannot read checkpoint {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// Writing the (temporary) file failed; the previous checkpoint under the real name is
    /// untouched.
    #[error("cannot write checkpoint {path}: {source}")]
    Write {
        /// The file being written.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// Creating the directory or renaming the finished file failed.
    #[error(transparent)]
    Io(#[from] WriteError),
    /// The file does not start with the checkpoint signature.
    #[error("{path} is not a didymos checkpoint (no checkpoint signature)")]
    NotACheckpoint {
        /// The file.
        path: PathBuf,
    },
    /// The file is of another format version.
    #[error(
        "{path} is a checkpoint of format version {found}; this build reads version {expected} \
         (restart with the version that wrote it)"
    )]
    Version {
        /// The file.
        path: PathBuf,
        /// Its version.
        found: u32,
        /// The version this build reads.
        expected: u32,
    },
    /// The file is of a run of another mesh dimension.
    #[error("{path} is a checkpoint of a {found}-D run, not {expected}-D")]
    Dimension {
        /// The file.
        path: PathBuf,
        /// Its dimension.
        found: u32,
        /// The dimension asked for.
        expected: usize,
    },
    /// The file is shorter than its contents (cut short, or never completed).
    #[error("{path} is truncated or incomplete: {detail}")]
    Truncated {
        /// The file.
        path: PathBuf,
        /// What is missing.
        detail: String,
    },
    /// The checksum does not match: some byte was damaged.
    #[error("{path} is corrupt: its checksum is {found:#018x}, the stored one {stored:#018x}")]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// Checksum of the contents.
        found: u64,
        /// Checksum stored in the file.
        stored: u64,
    },
    /// The contents are whole but do not decode to this build's snapshots.
    #[error("{path}: the checkpoint does not match this build's state layout: {detail}")]
    Layout {
        /// The file.
        path: PathBuf,
        /// Where decoding failed.
        detail: String,
    },
}

/// Writes `c` to `path` atomically (temporary name, flush to disk, rename); returns the size
/// of the file, bytes.
pub fn write_checkpoint<const D: usize>(
    path: &Path,
    c: &Checkpoint<D>,
) -> Result<u64, CheckpointError> {
    write_checkpoint_with_hook(path, c, &mut |_| Ok(()))
}

/// [`write_checkpoint`], calling `hook` with the number of bytes written so far after every
/// write into the temporary file (64 KiB at a time); an error from `hook` aborts the write as a failing disk
/// would (the temporary file is removed, `path` keeps what it held). For progress reports and
/// for tests of interrupted writes.
pub fn write_checkpoint_with_hook<const D: usize>(
    path: &Path,
    c: &Checkpoint<D>,
    hook: &mut dyn FnMut(u64) -> std::io::Result<()>,
) -> Result<u64, CheckpointError> {
    let mut size = 0;
    write_via_temporary(path, |tmp| -> Result<(), CheckpointError> {
        let werr = |source| CheckpointError::Write {
            path: tmp.to_path_buf(),
            source,
        };
        let file = std::fs::File::create(tmp).map_err(werr)?;
        size = encode(&file, c, hook).map_err(|e| match e {
            CodecError::Io(source) => werr(source),
            CodecError::Msg(m) => werr(std::io::Error::other(m)),
        })?;
        file.sync_all().map_err(werr)
    })
    .map_err(|e| match e {
        AtomicError::Io(e) => CheckpointError::Io(e),
        AtomicError::Inner(e) => e,
    })?;
    // The rename is durable once the directory is: best effort (not every file system lets a
    // directory be synced).
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        if let Ok(d) = std::fs::File::open(dir) {
            let _ = d.sync_all();
        }
    }
    Ok(size)
}

/// Reads a checkpoint of a `D`-dimensional run.
pub fn read_checkpoint<const D: usize>(path: &Path) -> Result<Checkpoint<D>, CheckpointError> {
    let bytes = read_file(path)?;
    let (dims, payload) = verify(path, &bytes)?;
    if dims as usize != D {
        return Err(CheckpointError::Dimension {
            path: path.to_path_buf(),
            found: dims,
            expected: D,
        });
    }
    let layout = |e: CodecError| CheckpointError::Layout {
        path: path.to_path_buf(),
        detail: e.to_string(),
    };
    let mut dec = Decoder {
        buf: payload,
        pos: 0,
    };
    let head = Head::deserialize(&mut dec).map_err(layout)?;
    let body = Body::<D>::deserialize(&mut dec).map_err(layout)?;
    dec.finish().map_err(layout)?;
    Ok(Checkpoint {
        deck: head.deck,
        level: body.level,
        adaptor: body.adaptor,
        driver: body.driver.0,
    })
}

/// Reads the head of a checkpoint (after checking the whole file): what a restart needs to
/// build the run before it reads the state with [`read_checkpoint`].
pub fn read_info(path: &Path) -> Result<CheckpointInfo, CheckpointError> {
    let bytes = read_file(path)?;
    let (dims, payload) = verify(path, &bytes)?;
    let mut dec = Decoder {
        buf: payload,
        pos: 0,
    };
    let head = Head::deserialize(&mut dec).map_err(|e| CheckpointError::Layout {
        path: path.to_path_buf(),
        detail: e.to_string(),
    })?;
    Ok(CheckpointInfo {
        version: FORMAT_VERSION,
        dims: dims as usize,
        writer: head.writer,
        time: head.time,
        cycle: head.cycle,
        deck: head.deck,
        bytes: bytes.len() as u64,
    })
}

fn read_file(path: &Path) -> Result<Vec<u8>, CheckpointError> {
    std::fs::read(path).map_err(|source| CheckpointError::Read {
        path: path.to_path_buf(),
        source,
    })
}

/// Checks the container; returns the dimension and the payload.
fn verify<'a>(path: &Path, bytes: &'a [u8]) -> Result<(u32, &'a [u8]), CheckpointError> {
    let truncated = |detail: String| CheckpointError::Truncated {
        path: path.to_path_buf(),
        detail,
    };
    let n = bytes.len();
    if n < MAGIC.len() {
        return if MAGIC.starts_with(bytes) {
            Err(truncated(format!("{n} bytes, not even the signature")))
        } else {
            Err(CheckpointError::NotACheckpoint {
                path: path.to_path_buf(),
            })
        };
    }
    if bytes[..MAGIC.len()] != MAGIC {
        return Err(CheckpointError::NotACheckpoint {
            path: path.to_path_buf(),
        });
    }
    if n < HEADER {
        return Err(truncated(format!("{n} bytes, the header has {HEADER}")));
    }
    let u32_at =
        |o: usize| u32::from_le_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]);
    let u64_at = |o: usize| {
        let mut a = [0u8; 8];
        a.copy_from_slice(&bytes[o..o + 8]);
        u64::from_le_bytes(a)
    };
    let version = u32_at(16);
    if version != FORMAT_VERSION {
        return Err(CheckpointError::Version {
            path: path.to_path_buf(),
            found: version,
            expected: FORMAT_VERSION,
        });
    }
    let dims = u32_at(20);
    if n < HEADER + TRAILER || bytes[n - END.len()..] != END {
        return Err(truncated(format!(
            "{n} bytes and no end marker: the file was cut short"
        )));
    }
    let len = u64_at(n - TRAILER);
    if len != (n - HEADER - TRAILER) as u64 {
        return Err(truncated(format!(
            "the payload should have {len} bytes, the file holds {}",
            n - HEADER - TRAILER
        )));
    }
    let stored = u64_at(n - 16);
    let found = crc64(&bytes[..n - 16]);
    if found != stored {
        return Err(CheckpointError::Corrupt {
            path: path.to_path_buf(),
            found,
            stored,
        });
    }
    Ok((dims, &bytes[HEADER..n - TRAILER]))
}

/// The first part of the payload, readable without knowing the dimension.
#[derive(serde::Serialize, serde::Deserialize)]
struct Head {
    writer: String,
    time: f64,
    cycle: u64,
    deck: String,
}

#[derive(serde::Serialize)]
struct BodyRef<'a, const D: usize> {
    level: &'a LevelSnapshot<D>,
    adaptor: &'a Option<AdaptorSnapshot<D>>,
    driver: BlobRef<'a>,
}

#[derive(serde::Deserialize)]
struct Body<const D: usize> {
    level: LevelSnapshot<D>,
    adaptor: Option<AdaptorSnapshot<D>>,
    driver: Blob,
}

/// A byte blob written as one run of bytes (not a sequence of numbers).
struct BlobRef<'a>(&'a [u8]);

impl Serialize for BlobRef<'_> {
    fn serialize<S: ser::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_bytes(self.0)
    }
}

struct Blob(Vec<u8>);

impl<'de> Deserialize<'de> for Blob {
    fn deserialize<De: de::Deserializer<'de>>(d: De) -> Result<Self, De::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = Blob;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a byte blob")
            }
            fn visit_bytes<E: de::Error>(self, v: &[u8]) -> Result<Blob, E> {
                Ok(Blob(v.to_vec()))
            }
            fn visit_byte_buf<E: de::Error>(self, v: Vec<u8>) -> Result<Blob, E> {
                Ok(Blob(v))
            }
        }
        d.deserialize_byte_buf(V)
    }
}

/// Writes the whole file into `w`: header, payload, trailer. Returns its size, bytes.
fn encode<const D: usize, W: Write>(
    w: W,
    c: &Checkpoint<D>,
    hook: &mut dyn FnMut(u64) -> std::io::Result<()>,
) -> Result<u64, CodecError> {
    // The checksum and the hook see the writes into the file: 64 KiB at a time.
    let sink = Sink {
        inner: w,
        crc: !0,
        written: 0,
        hook,
    };
    let mut w = std::io::BufWriter::with_capacity(1 << 16, sink);
    w.write_all(&MAGIC)?;
    w.write_all(&FORMAT_VERSION.to_le_bytes())?;
    w.write_all(&(D as u32).to_le_bytes())?;
    let head = Head {
        writer: format!("didymos-io {}", env!("CARGO_PKG_VERSION")),
        time: c.level.time,
        cycle: c.level.cycle,
        deck: c.deck.clone(),
    };
    let body = BodyRef {
        level: &c.level,
        adaptor: &c.adaptor,
        driver: BlobRef(&c.driver),
    };
    {
        let mut enc = Encoder { w: &mut w };
        head.serialize(&mut enc)?;
        body.serialize(&mut enc)?;
    }
    w.flush()?;
    let len = w.get_ref().written - HEADER as u64;
    w.write_all(&len.to_le_bytes())?;
    w.flush()?;
    let crc = !w.get_ref().crc;
    w.write_all(&crc.to_le_bytes())?;
    w.write_all(&END)?;
    w.flush()?;
    Ok(len + (HEADER + TRAILER) as u64)
}

/// A writer that keeps the running CRC of what passes and reports progress.
struct Sink<'h, W: Write> {
    inner: W,
    /// Running CRC register (not yet complemented).
    crc: u64,
    written: u64,
    hook: &'h mut dyn FnMut(u64) -> std::io::Result<()>,
}

impl<W: Write> Write for Sink<'_, W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let k = self.inner.write(buf)?;
        self.crc = crc64_update(self.crc, &buf[..k]);
        self.written += k as u64;
        (self.hook)(self.written)?;
        Ok(k)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

// --- CRC-64/XZ ------------------------------------------------------------------------------
// The CRC-64 of ECMA-182 in its reflected form as xz uses it (poly 0x42F0E1EBA9EA3693,
// reflected 0xC96C5795D7870F42, init and final xor all ones; check value of "123456789"
// 0x995DC9BBDF1939FA, CRC RevEng catalogue), table-driven eight bytes at a time.

const CRC_TABLES: [[u64; 256]; 8] = crc_tables();

const fn crc_tables() -> [[u64; 256]; 8] {
    let mut t = [[0u64; 256]; 8];
    let mut i = 0;
    while i < 256 {
        let mut c = i as u64;
        let mut k = 0;
        while k < 8 {
            c = if c & 1 != 0 {
                (c >> 1) ^ 0xC96C_5795_D787_0F42
            } else {
                c >> 1
            };
            k += 1;
        }
        t[0][i] = c;
        i += 1;
    }
    let mut i = 0;
    while i < 256 {
        let mut s = 1;
        while s < 8 {
            let prev = t[s - 1][i];
            t[s][i] = (prev >> 8) ^ t[0][(prev & 0xff) as usize];
            s += 1;
        }
        i += 1;
    }
    t
}

fn crc64_update(mut crc: u64, bytes: &[u8]) -> u64 {
    let t = &CRC_TABLES;
    let mut chunks = bytes.chunks_exact(8);
    for c in &mut chunks {
        let mut a = [0u8; 8];
        a.copy_from_slice(c);
        let v = crc ^ u64::from_le_bytes(a);
        crc = t[7][(v & 0xff) as usize]
            ^ t[6][((v >> 8) & 0xff) as usize]
            ^ t[5][((v >> 16) & 0xff) as usize]
            ^ t[4][((v >> 24) & 0xff) as usize]
            ^ t[3][((v >> 32) & 0xff) as usize]
            ^ t[2][((v >> 40) & 0xff) as usize]
            ^ t[1][((v >> 48) & 0xff) as usize]
            ^ t[0][(v >> 56) as usize];
    }
    for &b in chunks.remainder() {
        crc = (crc >> 8) ^ t[0][((crc ^ b as u64) & 0xff) as usize];
    }
    crc
}

/// CRC-64/XZ of `bytes`.
fn crc64(bytes: &[u8]) -> u64 {
    !crc64_update(!0, bytes)
}

// --- The payload encoding -------------------------------------------------------------------

/// Error of the payload encoding.
#[derive(Debug)]
enum CodecError {
    Io(std::io::Error),
    Msg(String),
}

impl fmt::Display for CodecError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CodecError::Io(e) => write!(f, "{e}"),
            CodecError::Msg(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for CodecError {}

impl From<std::io::Error> for CodecError {
    fn from(e: std::io::Error) -> Self {
        CodecError::Io(e)
    }
}

impl ser::Error for CodecError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        CodecError::Msg(msg.to_string())
    }
}

impl de::Error for CodecError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        CodecError::Msg(msg.to_string())
    }
}

struct Encoder<W: Write> {
    w: W,
}

impl<W: Write> Encoder<W> {
    fn put(&mut self, b: &[u8]) -> Result<(), CodecError> {
        self.w.write_all(b).map_err(CodecError::Io)
    }

    fn len(&mut self, n: usize) -> Result<(), CodecError> {
        self.put(&(n as u64).to_le_bytes())
    }
}

impl<W: Write> ser::Serializer for &mut Encoder<W> {
    type Ok = ();
    type Error = CodecError;
    type SerializeSeq = Self;
    type SerializeTuple = Self;
    type SerializeTupleStruct = Self;
    type SerializeTupleVariant = Self;
    type SerializeMap = Self;
    type SerializeStruct = Self;
    type SerializeStructVariant = Self;

    fn is_human_readable(&self) -> bool {
        false
    }
    fn serialize_bool(self, v: bool) -> Result<(), CodecError> {
        self.put(&[v as u8])
    }
    fn serialize_i8(self, v: i8) -> Result<(), CodecError> {
        self.put(&v.to_le_bytes())
    }
    fn serialize_i16(self, v: i16) -> Result<(), CodecError> {
        self.put(&v.to_le_bytes())
    }
    fn serialize_i32(self, v: i32) -> Result<(), CodecError> {
        self.put(&v.to_le_bytes())
    }
    fn serialize_i64(self, v: i64) -> Result<(), CodecError> {
        self.put(&v.to_le_bytes())
    }
    fn serialize_i128(self, v: i128) -> Result<(), CodecError> {
        self.put(&v.to_le_bytes())
    }
    fn serialize_u8(self, v: u8) -> Result<(), CodecError> {
        self.put(&[v])
    }
    fn serialize_u16(self, v: u16) -> Result<(), CodecError> {
        self.put(&v.to_le_bytes())
    }
    fn serialize_u32(self, v: u32) -> Result<(), CodecError> {
        self.put(&v.to_le_bytes())
    }
    fn serialize_u64(self, v: u64) -> Result<(), CodecError> {
        self.put(&v.to_le_bytes())
    }
    fn serialize_u128(self, v: u128) -> Result<(), CodecError> {
        self.put(&v.to_le_bytes())
    }
    fn serialize_f32(self, v: f32) -> Result<(), CodecError> {
        self.put(&v.to_bits().to_le_bytes())
    }
    fn serialize_f64(self, v: f64) -> Result<(), CodecError> {
        self.put(&v.to_bits().to_le_bytes())
    }
    fn serialize_char(self, v: char) -> Result<(), CodecError> {
        self.put(&(v as u32).to_le_bytes())
    }
    fn serialize_str(self, v: &str) -> Result<(), CodecError> {
        self.len(v.len())?;
        self.put(v.as_bytes())
    }
    fn serialize_bytes(self, v: &[u8]) -> Result<(), CodecError> {
        self.len(v.len())?;
        self.put(v)
    }
    fn serialize_none(self) -> Result<(), CodecError> {
        self.put(&[0])
    }
    fn serialize_some<T: ?Sized + Serialize>(self, v: &T) -> Result<(), CodecError> {
        self.put(&[1])?;
        v.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), CodecError> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), CodecError> {
        Ok(())
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        index: u32,
        _: &'static str,
    ) -> Result<(), CodecError> {
        self.put(&index.to_le_bytes())
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        v: &T,
    ) -> Result<(), CodecError> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        index: u32,
        _: &'static str,
        v: &T,
    ) -> Result<(), CodecError> {
        self.put(&index.to_le_bytes())?;
        v.serialize(self)
    }
    fn serialize_seq(self, len: Option<usize>) -> Result<Self, CodecError> {
        let n = len.ok_or_else(|| CodecError::Msg("a sequence of unknown length".into()))?;
        self.len(n)?;
        Ok(self)
    }
    fn serialize_tuple(self, _: usize) -> Result<Self, CodecError> {
        Ok(self)
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Self, CodecError> {
        Ok(self)
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        index: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self, CodecError> {
        self.put(&index.to_le_bytes())?;
        Ok(self)
    }
    fn serialize_map(self, len: Option<usize>) -> Result<Self, CodecError> {
        let n = len.ok_or_else(|| CodecError::Msg("a map of unknown length".into()))?;
        self.len(n)?;
        Ok(self)
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, CodecError> {
        Ok(self)
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        index: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self, CodecError> {
        self.put(&index.to_le_bytes())?;
        Ok(self)
    }
}

macro_rules! compound {
    ($tr:ident, $method:ident $(, $key:ident)?) => {
        impl<W: Write> ser::$tr for &mut Encoder<W> {
            type Ok = ();
            type Error = CodecError;
            fn $method<T: ?Sized + Serialize>(
                &mut self,
                $($key: &'static str,)?
                v: &T,
            ) -> Result<(), CodecError> {
                $(let _ = $key;)?
                v.serialize(&mut **self)
            }
            fn end(self) -> Result<(), CodecError> {
                Ok(())
            }
        }
    };
}

compound!(SerializeSeq, serialize_element);
compound!(SerializeTuple, serialize_element);
compound!(SerializeTupleStruct, serialize_field);
compound!(SerializeTupleVariant, serialize_field);
compound!(SerializeStruct, serialize_field, key);
compound!(SerializeStructVariant, serialize_field, key);

impl<W: Write> ser::SerializeMap for &mut Encoder<W> {
    type Ok = ();
    type Error = CodecError;
    fn serialize_key<T: ?Sized + Serialize>(&mut self, k: &T) -> Result<(), CodecError> {
        k.serialize(&mut **self)
    }
    fn serialize_value<T: ?Sized + Serialize>(&mut self, v: &T) -> Result<(), CodecError> {
        v.serialize(&mut **self)
    }
    fn end(self) -> Result<(), CodecError> {
        Ok(())
    }
}

struct Decoder<'de> {
    buf: &'de [u8],
    pos: usize,
}

impl<'de> Decoder<'de> {
    fn take(&mut self, n: usize) -> Result<&'de [u8], CodecError> {
        let left = self.buf.len() - self.pos;
        if n > left {
            return Err(CodecError::Msg(format!(
                "{n} bytes wanted at payload offset {}, {left} left",
                self.pos
            )));
        }
        let s = &self.buf[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], CodecError> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }

    /// A count, which cannot exceed the bytes left (every counted item takes at least one).
    fn count(&mut self) -> Result<usize, CodecError> {
        let at = self.pos;
        let n = u64::from_le_bytes(self.array()?);
        let left = (self.buf.len() - self.pos) as u64;
        if n > left {
            return Err(CodecError::Msg(format!(
                "a count of {n} at payload offset {at}, with {left} bytes left"
            )));
        }
        Ok(n as usize)
    }

    fn finish(&self) -> Result<(), CodecError> {
        if self.pos == self.buf.len() {
            Ok(())
        } else {
            Err(CodecError::Msg(format!(
                "{} bytes left over after the contents",
                self.buf.len() - self.pos
            )))
        }
    }
}

/// Sequence, tuple, struct and map access: `left` items to go.
struct Items<'a, 'de> {
    de: &'a mut Decoder<'de>,
    left: usize,
}

impl<'de> de::SeqAccess<'de> for Items<'_, 'de> {
    type Error = CodecError;
    fn next_element_seed<T: DeserializeSeed<'de>>(
        &mut self,
        seed: T,
    ) -> Result<Option<T::Value>, CodecError> {
        if self.left == 0 {
            return Ok(None);
        }
        self.left -= 1;
        seed.deserialize(&mut *self.de).map(Some)
    }
    fn size_hint(&self) -> Option<usize> {
        Some(self.left)
    }
}

impl<'de> de::MapAccess<'de> for Items<'_, 'de> {
    type Error = CodecError;
    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, CodecError> {
        if self.left == 0 {
            return Ok(None);
        }
        self.left -= 1;
        seed.deserialize(&mut *self.de).map(Some)
    }
    fn next_value_seed<V: DeserializeSeed<'de>>(
        &mut self,
        seed: V,
    ) -> Result<V::Value, CodecError> {
        seed.deserialize(&mut *self.de)
    }
    fn size_hint(&self) -> Option<usize> {
        Some(self.left)
    }
}

impl<'de> de::EnumAccess<'de> for &mut Decoder<'de> {
    type Error = CodecError;
    type Variant = Self;
    fn variant_seed<V: DeserializeSeed<'de>>(
        self,
        seed: V,
    ) -> Result<(V::Value, Self), CodecError> {
        let index = u32::from_le_bytes(self.array()?);
        let de: de::value::U32Deserializer<CodecError> = index.into_deserializer();
        let v = seed.deserialize(de)?;
        Ok((v, self))
    }
}

impl<'de> de::VariantAccess<'de> for &mut Decoder<'de> {
    type Error = CodecError;
    fn unit_variant(self) -> Result<(), CodecError> {
        Ok(())
    }
    fn newtype_variant_seed<T: DeserializeSeed<'de>>(
        self,
        seed: T,
    ) -> Result<T::Value, CodecError> {
        seed.deserialize(self)
    }
    fn tuple_variant<V: Visitor<'de>>(self, len: usize, v: V) -> Result<V::Value, CodecError> {
        v.visit_seq(Items {
            de: self,
            left: len,
        })
    }
    fn struct_variant<V: Visitor<'de>>(
        self,
        fields: &'static [&'static str],
        v: V,
    ) -> Result<V::Value, CodecError> {
        v.visit_seq(Items {
            de: self,
            left: fields.len(),
        })
    }
}

macro_rules! fixed {
    ($method:ident, $visit:ident, $t:ty) => {
        fn $method<V: Visitor<'de>>(self, v: V) -> Result<V::Value, CodecError> {
            v.$visit(<$t>::from_le_bytes(self.array()?))
        }
    };
}

impl<'de> de::Deserializer<'de> for &mut Decoder<'de> {
    type Error = CodecError;

    fn is_human_readable(&self) -> bool {
        false
    }
    fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, CodecError> {
        Err(CodecError::Msg(
            "the encoding is not self-describing; the type must say what comes".into(),
        ))
    }
    fn deserialize_bool<V: Visitor<'de>>(self, v: V) -> Result<V::Value, CodecError> {
        match self.take(1)?[0] {
            0 => v.visit_bool(false),
            1 => v.visit_bool(true),
            b => Err(CodecError::Msg(format!("{b} is not a boolean"))),
        }
    }
    fixed!(deserialize_i8, visit_i8, i8);
    fixed!(deserialize_i16, visit_i16, i16);
    fixed!(deserialize_i32, visit_i32, i32);
    fixed!(deserialize_i64, visit_i64, i64);
    fixed!(deserialize_i128, visit_i128, i128);
    fixed!(deserialize_u8, visit_u8, u8);
    fixed!(deserialize_u16, visit_u16, u16);
    fixed!(deserialize_u32, visit_u32, u32);
    fixed!(deserialize_u64, visit_u64, u64);
    fixed!(deserialize_u128, visit_u128, u128);
    fn deserialize_f32<V: Visitor<'de>>(self, v: V) -> Result<V::Value, CodecError> {
        v.visit_f32(f32::from_bits(u32::from_le_bytes(self.array()?)))
    }
    fn deserialize_f64<V: Visitor<'de>>(self, v: V) -> Result<V::Value, CodecError> {
        v.visit_f64(f64::from_bits(u64::from_le_bytes(self.array()?)))
    }
    fn deserialize_char<V: Visitor<'de>>(self, v: V) -> Result<V::Value, CodecError> {
        let c = u32::from_le_bytes(self.array()?);
        v.visit_char(
            char::from_u32(c).ok_or_else(|| CodecError::Msg(format!("{c:#x} is not a char")))?,
        )
    }
    fn deserialize_str<V: Visitor<'de>>(self, v: V) -> Result<V::Value, CodecError> {
        let n = self.count()?;
        let s = std::str::from_utf8(self.take(n)?)
            .map_err(|e| CodecError::Msg(format!("a string that is not UTF-8: {e}")))?;
        v.visit_borrowed_str(s)
    }
    fn deserialize_string<V: Visitor<'de>>(self, v: V) -> Result<V::Value, CodecError> {
        self.deserialize_str(v)
    }
    fn deserialize_bytes<V: Visitor<'de>>(self, v: V) -> Result<V::Value, CodecError> {
        let n = self.count()?;
        v.visit_borrowed_bytes(self.take(n)?)
    }
    fn deserialize_byte_buf<V: Visitor<'de>>(self, v: V) -> Result<V::Value, CodecError> {
        self.deserialize_bytes(v)
    }
    fn deserialize_option<V: Visitor<'de>>(self, v: V) -> Result<V::Value, CodecError> {
        match self.take(1)?[0] {
            0 => v.visit_none(),
            1 => v.visit_some(self),
            b => Err(CodecError::Msg(format!("{b} is not an option tag"))),
        }
    }
    fn deserialize_unit<V: Visitor<'de>>(self, v: V) -> Result<V::Value, CodecError> {
        v.visit_unit()
    }
    fn deserialize_unit_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        v: V,
    ) -> Result<V::Value, CodecError> {
        v.visit_unit()
    }
    fn deserialize_newtype_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        v: V,
    ) -> Result<V::Value, CodecError> {
        v.visit_newtype_struct(self)
    }
    fn deserialize_seq<V: Visitor<'de>>(self, v: V) -> Result<V::Value, CodecError> {
        let left = self.count()?;
        v.visit_seq(Items { de: self, left })
    }
    fn deserialize_tuple<V: Visitor<'de>>(self, len: usize, v: V) -> Result<V::Value, CodecError> {
        v.visit_seq(Items {
            de: self,
            left: len,
        })
    }
    fn deserialize_tuple_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        len: usize,
        v: V,
    ) -> Result<V::Value, CodecError> {
        v.visit_seq(Items {
            de: self,
            left: len,
        })
    }
    fn deserialize_map<V: Visitor<'de>>(self, v: V) -> Result<V::Value, CodecError> {
        let left = self.count()?;
        v.visit_map(Items { de: self, left })
    }
    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        fields: &'static [&'static str],
        v: V,
    ) -> Result<V::Value, CodecError> {
        v.visit_seq(Items {
            de: self,
            left: fields.len(),
        })
    }
    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _: &'static str,
        _: &'static [&'static str],
        v: V,
    ) -> Result<V::Value, CodecError> {
        v.visit_enum(self)
    }
    fn deserialize_identifier<V: Visitor<'de>>(self, _: V) -> Result<V::Value, CodecError> {
        Err(CodecError::Msg(
            "identifiers are not encoded (fields are positional)".into(),
        ))
    }
    fn deserialize_ignored_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, CodecError> {
        Err(CodecError::Msg(
            "cannot skip a value of unknown type".into(),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // The standard check value of CRC-64/XZ: the CRC of the ASCII bytes "123456789" is
    // 0x995DC9BBDF1939FA (CRC RevEng catalogue). Exact; also for every split of the input
    // into two updates (the eight-byte path and the byte path must agree).
    #[test]
    fn crc64_xz_check_value() {
        let s = b"123456789";
        assert_eq!(crc64(s), 0x995D_C9BB_DF19_39FA);
        for k in 0..=s.len() {
            assert_eq!(
                !crc64_update(crc64_update(!0, &s[..k]), &s[k..]),
                0x995D_C9BB_DF19_39FA
            );
        }
        assert_eq!(crc64(b""), 0);
    }

    #[derive(Debug, PartialEq, serde::Serialize, serde::Deserialize)]
    enum Shape {
        Unit,
        New(f64),
        Pair(i8, u16),
        Named { a: Option<u32>, b: char },
    }

    #[derive(Debug, PartialEq, serde::Serialize, serde::Deserialize)]
    struct Sample {
        flag: bool,
        x: f64,
        v: Vec<f64>,
        s: String,
        shapes: Vec<Shape>,
        arr: [u64; 3],
        map: std::collections::BTreeMap<String, i64>,
        opt: Option<Box<Sample>>,
    }

    // Every serde shape the snapshots use (and more) comes back equal, floats bit for bit
    // (−0, NaN with a payload, subnormals); the encoded size is the documented one.
    #[test]
    fn payload_encoding_round_trips() {
        let nan = f64::from_bits(0x7ff8_0000_dead_beef);
        let v = Sample {
            flag: true,
            x: -0.0,
            v: vec![nan, f64::MIN_POSITIVE / 3.0, f64::INFINITY, 1.0 / 3.0],
            s: "ρ in kg/m³".into(),
            shapes: vec![
                Shape::Unit,
                Shape::New(2.5),
                Shape::Pair(-3, 7),
                Shape::Named {
                    a: Some(9), b: 'é'
                },
            ],
            arr: [1, 2, 3],
            map: [("a".to_string(), -1i64)].into_iter().collect(),
            opt: None,
        };
        let mut buf = Vec::new();
        v.serialize(&mut Encoder { w: &mut buf }).unwrap();
        // flag 1, x 8, v 8 + 32, s 8 + its UTF-8 bytes, shapes 8 + 4 + (4 + 8) + (4 + 1 + 2)
        // + (4 + 1 + 4 + 4), arr 24, map 8 + (8 + 1) + 8, opt 1.
        let s_len = 8 + v.s.len();
        assert_eq!(
            buf.len(),
            1 + 8 + 40 + s_len + 8 + 4 + 12 + 7 + 13 + 24 + 25 + 1
        );
        let mut dec = Decoder { buf: &buf, pos: 0 };
        let back = Sample::deserialize(&mut dec).unwrap();
        dec.finish().unwrap();
        assert_eq!(back.x.to_bits(), (-0.0f64).to_bits());
        let bits = |s: &Sample| s.v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back), bits(&v));
        assert_eq!(back.shapes, v.shapes);
        assert_eq!((back.s, back.arr, back.map), (v.s, v.arr, v.map));
        // A count beyond the bytes left is refused before any allocation.
        let mut bad = buf.clone();
        bad[9..17].copy_from_slice(&u64::MAX.to_le_bytes());
        let e = Sample::deserialize(&mut Decoder { buf: &bad, pos: 0 }).unwrap_err();
        assert!(e.to_string().contains("count"), "{e}");
    }
}
