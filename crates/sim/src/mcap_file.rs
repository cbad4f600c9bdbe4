//! The MCAP container of a run's file (docs/interop.md §1): records, chunks, indexes, summary
//! and CRCs, written in one pass with each chunk compressed by one zstd call.
//!
//! # Why not the `mcap` crate's writer
//!
//! The `mcap` crate's `Writer` streams every record into zstd's streaming encoder as it comes,
//! in several small writes per message (the opcode, the length, each header field, the data):
//! a `ZSTD_compressStream2` call each, and zstd's ring buffer then compresses through its slower
//! external-dictionary path. On a run's file (seven messages per sample, 2.3 kB of CDR) that was
//! about a third of the writer's time (benches/README.md, "MCAP against Parquet"). Here a
//! chunk's records are appended to one buffer as plain bytes, and when the buffer passes
//! [`CHUNK_SIZE`] it is compressed in one call (zstd's one-shot `ZSTD_compress2`, the size
//! known up front) and written with its message indexes. The `mcap` crate still provides the
//! record types, their serialisation (`binrw`) and the reader that the tests check the files
//! with.
//!
//! # The layout
//!
//! The same as the `mcap` crate's writer with its default options (what rosbag2 also writes):
//!
//! - the data section: the magic, a `Header` (profile, library); the schemas and channels in the
//!   chunk open when they are added (the first, in practice); `Metadata` and `Attachment`
//!   records between chunks (each closes the chunk being filled); each `Chunk` followed by one
//!   `MessageIndex` per channel with messages in it (channel-id order); a `DataEnd` holding the
//!   CRC-32 of everything before it;
//! - the summary section: every schema and channel again, the `Statistics`, the `ChunkIndex`,
//!   `AttachmentIndex` and `MetadataIndex` records, one `SummaryOffset` per group; the `Footer`
//!   (the summary's start, the summary offsets' start, the CRC-32 of the summary section
//!   through the footer's two offsets) and the magic.
//!
//! A chunk record holds its uncompressed size and CRC-32 and the zstd frame of its records;
//! a message index entry gives each message's log time and its offset in the uncompressed
//! records. Schema ids count from 1 (identical schemas share one), channel ids from 1.
//!
//! Nothing depends on the machine: one thread, a fixed level, no wall-clock time — identical
//! input gives identical bytes. Memory: the chunk being filled (≈ 1 MiB), its compressed
//! frame, and one index entry per chunk, attachment and metadata record.

use std::collections::BTreeMap;
use std::io::{Cursor, Write};

use binrw::BinWrite;
use mcap::McapError;
use mcap::records::{
    AttachmentHeader, AttachmentIndex, Channel, ChunkHeader, ChunkIndex, DataEnd, Header, Metadata,
    MetadataIndex, SchemaHeader, Statistics, SummaryOffset, op,
};

/// The uncompressed size past which a chunk is closed, bytes (the `mcap` crate's default,
/// 1 MiB: docs/interop.md §1.1). A chunk ends with the first message that takes it past this.
pub const CHUNK_SIZE: usize = 1 << 20;

/// The compression of the chunks, as MCAP names it.
const COMPRESSION: &str = "zstd";

/// A record's opcode and length prefix, bytes.
const RECORD_PREFIX: u64 = 1 + 8;

/// A message record's fixed fields after the prefix (channel id, sequence, log and publish
/// time), bytes.
const MESSAGE_HEADER: u64 = 2 + 4 + 8 + 8;

/// A schema's content (what makes two schemas the same one).
#[derive(Debug, Clone, PartialEq, Eq)]
struct SchemaContent {
    name: String,
    encoding: String,
    data: Vec<u8>,
}

/// The chunk being filled: its records as bytes, the time span of its messages and their index
/// entries per channel.
#[derive(Debug, Default)]
struct OpenChunk {
    /// the uncompressed records
    records: Vec<u8>,
    /// the least and greatest log time of its messages, ns (None before the first)
    bounds: Option<(u64, u64)>,
    /// per channel: (log time ns, offset of the message record in `records`), in order; the
    /// vectors are kept (emptied) from chunk to chunk
    index: BTreeMap<u16, Vec<(u64, u64)>>,
}

/// A streaming MCAP writer ([module docs](self)): records go to `out` as chunks fill; what it
/// holds is the open chunk and the summary's indexes.
pub struct McapFile<W: Write> {
    out: W,
    /// bytes written to `out`
    position: u64,
    /// CRC-32 of the data section written so far (from the magic)
    data_crc: crc32fast::Hasher,
    chunk: OpenChunk,
    /// the compressed frame of the chunk being written (kept for the next)
    frame: Vec<u8>,
    /// scratch for serialising a record's body
    body: Vec<u8>,
    compressor: zstd::bulk::Compressor<'static>,
    /// the schemas, id − 1 their index
    schemas: Vec<SchemaContent>,
    /// the channels, id − 1 their index
    channels: Vec<Channel>,
    chunk_indexes: Vec<ChunkIndex>,
    attachment_indexes: Vec<AttachmentIndex>,
    metadata_indexes: Vec<MetadataIndex>,
    /// messages per channel (the channels with at least one)
    message_counts: BTreeMap<u16, u64>,
    /// the least and greatest log time of all messages, ns
    bounds: Option<(u64, u64)>,
}

impl<W: Write> std::fmt::Debug for McapFile<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("McapFile")
            .field("position", &self.position)
            .field("chunks", &self.chunk_indexes.len())
            .finish_non_exhaustive()
    }
}

/// Serialises `value` (little-endian, as the MCAP records are) onto the end of `buf`.
fn serialise<T>(value: &T, buf: &mut Vec<u8>) -> Result<(), McapError>
where
    T: BinWrite,
    for<'a> T::Args<'a>: Default,
{
    let mut cursor = Cursor::new(buf);
    cursor.set_position(cursor.get_ref().len() as u64);
    value.write_le(&mut cursor)?;
    Ok(())
}

/// Appends one record of `op` per item of `items` to `out`, each serialised through `body`.
fn put_records<'i, T>(
    out: &mut Vec<u8>,
    body: &mut Vec<u8>,
    op: u8,
    items: impl IntoIterator<Item = &'i T>,
) -> Result<(), McapError>
where
    T: BinWrite + 'i,
    for<'a> T::Args<'a>: Default,
{
    for item in items {
        body.clear();
        serialise(item, body)?;
        put_record(out, op, body);
    }
    Ok(())
}

/// Appends a record: `op`, the length of `body`, `body`.
fn put_record(buf: &mut Vec<u8>, op: u8, body: &[u8]) {
    buf.push(op);
    buf.extend_from_slice(&(body.len() as u64).to_le_bytes());
    buf.extend_from_slice(body);
}

/// `len` as a u32 length field of a record of `opcode`, or the error naming both.
fn length32(len: usize, opcode: u8) -> Result<u32, McapError> {
    u32::try_from(len).map_err(|_| McapError::RecordTooLarge {
        opcode,
        len: len as u64,
    })
}

fn widen(bounds: Option<(u64, u64)>, t: u64) -> Option<(u64, u64)> {
    Some(match bounds {
        None => (t, t),
        Some((a, b)) => (a.min(t), b.max(t)),
    })
}

impl<W: Write> McapFile<W> {
    /// A file on `out` with the `Header` record of `profile` and `library` written, chunks
    /// compressed by zstd at `zstd_level`.
    ///
    /// # Errors
    /// The output's I/O error, or zstd's refusal of the level.
    pub fn new(out: W, profile: &str, library: &str, zstd_level: i32) -> Result<Self, McapError> {
        let mut file = Self {
            out,
            position: 0,
            data_crc: crc32fast::Hasher::new(),
            chunk: OpenChunk::default(),
            frame: Vec::new(),
            body: Vec::new(),
            compressor: zstd::bulk::Compressor::new(zstd_level)?,
            schemas: Vec::new(),
            channels: Vec::new(),
            chunk_indexes: Vec::new(),
            attachment_indexes: Vec::new(),
            metadata_indexes: Vec::new(),
            message_counts: BTreeMap::new(),
            bounds: None,
        };
        file.emit(mcap::MAGIC)?;
        file.body.clear();
        serialise(
            &Header {
                profile: profile.to_owned(),
                library: library.to_owned(),
            },
            &mut file.body,
        )?;
        let mut record = Vec::new();
        put_record(&mut record, op::HEADER, &file.body);
        file.emit(&record)?;
        Ok(file)
    }

    /// Writes `bytes` to the data section (counted and in its CRC).
    fn emit(&mut self, bytes: &[u8]) -> Result<(), McapError> {
        self.out.write_all(bytes)?;
        self.data_crc.update(bytes);
        self.position += bytes.len() as u64;
        Ok(())
    }

    /// Adds a schema (`name`, `encoding`, its `data`) and returns its id; a schema with the same
    /// content added before keeps its id and is not written again.
    ///
    /// # Errors
    /// More than 65 535 schemas, or a name or definition too long for MCAP's length fields.
    pub fn add_schema(
        &mut self,
        name: &str,
        encoding: &str,
        data: &[u8],
    ) -> Result<u16, McapError> {
        if let Some(i) = self
            .schemas
            .iter()
            .position(|s| s.name == name && s.encoding == encoding && s.data == data)
        {
            return u16::try_from(i + 1).map_err(|_| McapError::TooManySchemas);
        }
        let id = u16::try_from(self.schemas.len() + 1).map_err(|_| McapError::TooManySchemas)?;
        let content = SchemaContent {
            name: name.to_owned(),
            encoding: encoding.to_owned(),
            data: data.to_vec(),
        };
        schema_body(id, &content, &mut self.body)?;
        put_record(&mut self.chunk.records, op::SCHEMA, &self.body);
        self.schemas.push(content);
        Ok(id)
    }

    /// Adds a channel on `topic` of schema `schema_id` (0: none), messages in `encoding`, with
    /// `metadata`, and returns its id.
    ///
    /// # Errors
    /// An unknown schema, or more than 65 535 channels.
    pub fn add_channel(
        &mut self,
        schema_id: u16,
        topic: &str,
        encoding: &str,
        metadata: &BTreeMap<String, String>,
    ) -> Result<u16, McapError> {
        if usize::from(schema_id) > self.schemas.len() {
            return Err(McapError::UnknownSchema(topic.to_owned(), schema_id));
        }
        let id = u16::try_from(self.channels.len() + 1).map_err(|_| McapError::TooManyChannels)?;
        let channel = Channel {
            id,
            schema_id,
            topic: topic.to_owned(),
            message_encoding: encoding.to_owned(),
            metadata: metadata.clone(),
        };
        self.body.clear();
        serialise(&channel, &mut self.body)?;
        put_record(&mut self.chunk.records, op::CHANNEL, &self.body);
        self.channels.push(channel);
        Ok(id)
    }

    /// Writes a message on `channel` (an id [`Self::add_channel`] returned), its log and publish
    /// time ns and its encoded `data`. The chunk is written first if it has passed
    /// [`CHUNK_SIZE`].
    ///
    /// # Errors
    /// An unknown channel, or the output's I/O error when a chunk is written.
    pub fn write_message(
        &mut self,
        channel: u16,
        sequence: u32,
        log_time: u64,
        publish_time: u64,
        data: &[u8],
    ) -> Result<(), McapError> {
        if channel == 0 || usize::from(channel) > self.channels.len() {
            return Err(McapError::UnknownChannel(sequence, channel));
        }
        if self.chunk.records.len() > CHUNK_SIZE {
            self.close_chunk()?;
        }
        let chunk = &mut self.chunk;
        let offset = chunk.records.len() as u64;
        chunk
            .index
            .entry(channel)
            .or_default()
            .push((log_time, offset));
        chunk.bounds = widen(chunk.bounds, log_time);
        let records = &mut chunk.records;
        records.push(op::MESSAGE);
        records.extend_from_slice(&(MESSAGE_HEADER + data.len() as u64).to_le_bytes());
        records.extend_from_slice(&channel.to_le_bytes());
        records.extend_from_slice(&sequence.to_le_bytes());
        records.extend_from_slice(&log_time.to_le_bytes());
        records.extend_from_slice(&publish_time.to_le_bytes());
        records.extend_from_slice(data);
        *self.message_counts.entry(channel).or_insert(0) += 1;
        self.bounds = widen(self.bounds, log_time);
        Ok(())
    }

    /// Writes a `Metadata` record (after the open chunk, which it closes).
    ///
    /// # Errors
    /// The output's I/O error.
    pub fn write_metadata(&mut self, metadata: &Metadata) -> Result<(), McapError> {
        self.close_chunk()?;
        self.body.clear();
        serialise(metadata, &mut self.body)?;
        let mut record = Vec::with_capacity(self.body.len() + 9);
        put_record(&mut record, op::METADATA, &self.body);
        let offset = self.position;
        self.emit(&record)?;
        self.metadata_indexes.push(MetadataIndex {
            offset,
            length: record.len() as u64,
            name: metadata.name.clone(),
        });
        Ok(())
    }

    /// Writes an `Attachment` record (after the open chunk, which it closes): `name`,
    /// `media_type`, its times ns and `data`, with the record's CRC-32.
    ///
    /// # Errors
    /// The output's I/O error.
    pub fn attach(
        &mut self,
        name: &str,
        media_type: &str,
        log_time: u64,
        create_time: u64,
        data: &[u8],
    ) -> Result<(), McapError> {
        self.close_chunk()?;
        let header = AttachmentHeader {
            log_time,
            create_time,
            name: name.to_owned(),
            media_type: media_type.to_owned(),
        };
        self.body.clear();
        serialise(&header, &mut self.body)?;
        self.body
            .extend_from_slice(&(data.len() as u64).to_le_bytes());
        self.body.extend_from_slice(data);
        let crc = crc32fast::hash(&self.body);
        self.body.extend_from_slice(&crc.to_le_bytes());
        let mut record = Vec::with_capacity(self.body.len() + 9);
        put_record(&mut record, op::ATTACHMENT, &self.body);
        let offset = self.position;
        self.emit(&record)?;
        self.attachment_indexes.push(AttachmentIndex {
            offset,
            length: record.len() as u64,
            log_time,
            create_time,
            data_size: data.len() as u64,
            name: header.name,
            media_type: header.media_type,
        });
        Ok(())
    }

    /// Compresses the open chunk (if it has records) and writes it with its message indexes.
    fn close_chunk(&mut self) -> Result<(), McapError> {
        if self.chunk.records.is_empty() {
            return Ok(());
        }
        let uncompressed_size = self.chunk.records.len() as u64;
        let uncompressed_crc = crc32fast::hash(&self.chunk.records);
        self.frame.clear();
        self.frame
            .reserve(zstd::zstd_safe::compress_bound(self.chunk.records.len()));
        self.compressor
            .compress_to_buffer(&self.chunk.records, &mut self.frame)?;
        let (start, end) = self.chunk.bounds.unwrap_or((0, 0));
        let header = ChunkHeader {
            message_start_time: start,
            message_end_time: end,
            uncompressed_size,
            uncompressed_crc,
            compression: COMPRESSION.to_owned(),
            compressed_size: self.frame.len() as u64,
        };
        self.body.clear();
        serialise(&header, &mut self.body)?;
        let chunk_start_offset = self.position;
        let record_length = (self.body.len() + self.frame.len()) as u64;
        let mut prefix = [0u8; 9];
        prefix[0] = op::CHUNK;
        prefix[1..].copy_from_slice(&record_length.to_le_bytes());
        self.emit(&prefix)?;
        let body = std::mem::take(&mut self.body);
        let frame = std::mem::take(&mut self.frame);
        let written = self.emit(&body).and_then(|()| self.emit(&frame));
        (self.body, self.frame) = (body, frame);
        written?;

        // the message indexes, one per channel with messages in this chunk
        let indexes_start = self.position;
        let mut offsets = BTreeMap::new();
        let mut index_record = Vec::new();
        for (&channel, entries) in &mut self.chunk.index {
            if entries.is_empty() {
                continue;
            }
            offsets.insert(channel, self.position + index_record.len() as u64);
            let bytes = length32(entries.len() * 16, op::MESSAGE_INDEX)?;
            index_record.push(op::MESSAGE_INDEX);
            index_record.extend_from_slice(&(2 + 4 + u64::from(bytes)).to_le_bytes());
            index_record.extend_from_slice(&channel.to_le_bytes());
            index_record.extend_from_slice(&bytes.to_le_bytes());
            for &(t, offset) in entries.iter() {
                index_record.extend_from_slice(&t.to_le_bytes());
                index_record.extend_from_slice(&offset.to_le_bytes());
            }
            entries.clear();
        }
        self.emit(&index_record)?;
        self.chunk_indexes.push(ChunkIndex {
            message_start_time: start,
            message_end_time: end,
            chunk_start_offset,
            chunk_length: RECORD_PREFIX + record_length,
            message_index_offsets: offsets,
            message_index_length: self.position - indexes_start,
            compression: COMPRESSION.to_owned(),
            compressed_size: header.compressed_size,
            uncompressed_size,
        });
        self.chunk.records.clear();
        self.chunk.bounds = None;
        Ok(())
    }

    /// Writes the last chunk, the `DataEnd`, the summary and the footer, and hands back the
    /// output (flushed).
    ///
    /// # Errors
    /// The output's I/O error.
    pub fn finish(mut self) -> Result<W, McapError> {
        self.close_chunk()?;
        let mut record = Vec::new();
        self.body.clear();
        serialise(
            &DataEnd {
                data_section_crc: self.data_crc.clone().finalize(),
            },
            &mut self.body,
        )?;
        put_record(&mut record, op::DATA_END, &self.body);
        self.emit(&record)?;

        let summary_start = self.position;
        // the summary section, then the footer, built in memory (it is small) with its CRC
        let mut summary = Vec::new();
        let mut groups = Vec::new();
        let mut group = |summary: &mut Vec<u8>, opcode: u8, from: usize| {
            if summary.len() > from {
                groups.push(SummaryOffset {
                    group_opcode: opcode,
                    group_start: summary_start + from as u64,
                    group_length: (summary.len() - from) as u64,
                });
            }
        };
        let from = summary.len();
        for (i, schema) in self.schemas.iter().enumerate() {
            let id = u16::try_from(i + 1).map_err(|_| McapError::TooManySchemas)?;
            schema_body(id, schema, &mut self.body)?;
            put_record(&mut summary, op::SCHEMA, &self.body);
        }
        group(&mut summary, op::SCHEMA, from);
        let from = summary.len();
        put_records(&mut summary, &mut self.body, op::CHANNEL, &self.channels)?;
        group(&mut summary, op::CHANNEL, from);
        let (start, end) = self.bounds.unwrap_or((0, 0));
        let count = |n: usize| length32(n, op::STATISTICS);
        let statistics = Statistics {
            message_count: self.message_counts.values().sum(),
            schema_count: u16::try_from(self.schemas.len())
                .map_err(|_| McapError::TooManySchemas)?,
            channel_count: count(self.channels.len())?,
            attachment_count: count(self.attachment_indexes.len())?,
            metadata_count: count(self.metadata_indexes.len())?,
            chunk_count: count(self.chunk_indexes.len())?,
            message_start_time: start,
            message_end_time: end,
            channel_message_counts: std::mem::take(&mut self.message_counts),
        };
        let from = summary.len();
        put_records(&mut summary, &mut self.body, op::STATISTICS, [&statistics])?;
        group(&mut summary, op::STATISTICS, from);
        let from = summary.len();
        put_records(
            &mut summary,
            &mut self.body,
            op::CHUNK_INDEX,
            &self.chunk_indexes,
        )?;
        group(&mut summary, op::CHUNK_INDEX, from);
        let from = summary.len();
        put_records(
            &mut summary,
            &mut self.body,
            op::ATTACHMENT_INDEX,
            &self.attachment_indexes,
        )?;
        group(&mut summary, op::ATTACHMENT_INDEX, from);
        let from = summary.len();
        put_records(
            &mut summary,
            &mut self.body,
            op::METADATA_INDEX,
            &self.metadata_indexes,
        )?;
        group(&mut summary, op::METADATA_INDEX, from);
        let summary_offset_start = summary_start + summary.len() as u64;
        put_records(&mut summary, &mut self.body, op::SUMMARY_OFFSET, &groups)?;
        // the footer: its CRC covers the summary section and the footer up to the CRC
        summary.push(op::FOOTER);
        summary.extend_from_slice(&(8u64 + 8 + 4).to_le_bytes());
        summary.extend_from_slice(&summary_start.to_le_bytes());
        summary.extend_from_slice(&summary_offset_start.to_le_bytes());
        let crc = crc32fast::hash(&summary);
        summary.extend_from_slice(&crc.to_le_bytes());
        summary.extend_from_slice(mcap::MAGIC);
        self.out.write_all(&summary)?;
        self.out.flush()?;
        Ok(self.out)
    }
}

/// A schema record's body into `buf` (cleared): id, name, encoding, the data's length and the
/// data.
fn schema_body(id: u16, schema: &SchemaContent, buf: &mut Vec<u8>) -> Result<(), McapError> {
    buf.clear();
    serialise(
        &SchemaHeader {
            id,
            name: schema.name.clone(),
            encoding: schema.encoding.clone(),
        },
        buf,
    )?;
    let len = length32(schema.data.len(), op::SCHEMA)?;
    buf.extend_from_slice(&len.to_le_bytes());
    buf.extend_from_slice(&schema.data);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use mcap::records::Record;
    use proptest::prelude::*;
    use std::borrow::Cow;

    /// What a file is made of, written the same way through both writers.
    #[derive(Debug, Clone)]
    struct Plan {
        /// (channel index into the plan's three channels, log time ns, data)
        messages: Vec<(usize, u64, Vec<u8>)>,
        metadata_first: bool,
        attachment: Option<Vec<u8>>,
    }

    const LEVEL: i32 = -3;

    fn meta(name: &str) -> Metadata {
        Metadata {
            name: name.to_owned(),
            metadata: BTreeMap::from([("k".to_owned(), "v".to_owned())]),
        }
    }

    fn channel_meta() -> BTreeMap<String, String> {
        BTreeMap::from([("offered_qos_profiles".to_owned(), "- depth: 1".to_owned())])
    }

    /// Two schemas (one added twice), three channels.
    const SCHEMAS: [(&str, &[u8]); 3] = [
        ("a/msg/A", b"float64 x"),
        ("b/msg/B", b"int32 y"),
        ("a/msg/A", b"float64 x"),
    ];

    fn ours(plan: &Plan) -> Vec<u8> {
        let mut f = McapFile::new(Vec::new(), "ros2", "lib", LEVEL).unwrap();
        if plan.metadata_first {
            f.write_metadata(&meta("first")).unwrap();
        }
        let s: Vec<u16> = SCHEMAS
            .iter()
            .map(|(n, d)| f.add_schema(n, "ros2msg", d).unwrap())
            .collect();
        let c: Vec<u16> = ["/a", "/b", "/c"]
            .iter()
            .zip(&s)
            .map(|(t, &s)| f.add_channel(s, t, "cdr", &channel_meta()).unwrap())
            .collect();
        for (i, (ch, t, data)) in plan.messages.iter().enumerate() {
            f.write_message(c[*ch], i as u32, *t, t + 1, data).unwrap();
        }
        f.write_metadata(&meta("last")).unwrap();
        if let Some(a) = &plan.attachment {
            f.attach("a.json", "application/json", 5, 6, a).unwrap();
        }
        f.finish().unwrap()
    }

    /// The same through the `mcap` crate's writer, on one thread at the same level.
    fn crates(plan: &Plan) -> Vec<u8> {
        let mut w = mcap::WriteOptions::new()
            .profile("ros2")
            .library("lib")
            .compression(Some(mcap::Compression::Zstd))
            .compression_level(LEVEL as u32)
            .compression_threads(0)
            .chunk_size(Some(CHUNK_SIZE as u64))
            .create(Cursor::new(Vec::new()))
            .unwrap();
        if plan.metadata_first {
            w.write_metadata(&meta("first")).unwrap();
        }
        let s: Vec<u16> = SCHEMAS
            .iter()
            .map(|(n, d)| w.add_schema(n, "ros2msg", d).unwrap())
            .collect();
        let c: Vec<u16> = ["/a", "/b", "/c"]
            .iter()
            .zip(&s)
            .map(|(t, &s)| w.add_channel(s, t, "cdr", &channel_meta()).unwrap())
            .collect();
        for (i, (ch, t, data)) in plan.messages.iter().enumerate() {
            w.write_to_known_channel(
                &mcap::records::MessageHeader {
                    channel_id: c[*ch],
                    sequence: i as u32,
                    log_time: *t,
                    publish_time: t + 1,
                },
                data,
            )
            .unwrap();
        }
        w.write_metadata(&meta("last")).unwrap();
        if let Some(a) = &plan.attachment {
            w.attach(&mcap::Attachment {
                log_time: 5,
                create_time: 6,
                name: "a.json".to_owned(),
                media_type: "application/json".to_owned(),
                data: Cow::Borrowed(a),
            })
            .unwrap();
        }
        w.finish().unwrap();
        w.into_inner().into_inner()
    }

    /// The records of the data section before the DataEnd, each chunk's compressed frame
    /// replaced by its decompressed records and its compressed size by 0 (what differs between
    /// two zstd encoders of the same bytes).
    fn data_records(bytes: &[u8]) -> Vec<(String, Vec<u8>)> {
        let mut out = Vec::new();
        for r in mcap::read::LinearReader::new(bytes).unwrap() {
            match r.unwrap() {
                Record::Chunk { mut header, data } => {
                    let plain = zstd::decode_all(&*data).unwrap();
                    assert_eq!(plain.len() as u64, header.uncompressed_size);
                    assert_eq!(crc32fast::hash(&plain), header.uncompressed_crc);
                    header.compressed_size = 0;
                    out.push((format!("{header:?}"), plain));
                }
                // the summary follows, its offsets shifted by the compressed sizes: summary()
                Record::DataEnd(_) => break,
                other => out.push((format!("{other:?}"), Vec::new())),
            }
        }
        out
    }

    /// The summary with the offsets that depend on the compressed sizes taken out: each chunk
    /// index's message index offsets relative to the chunk's end.
    fn summary(bytes: &[u8]) -> String {
        let s = mcap::Summary::read(bytes).unwrap().expect("a summary");
        let chunks: Vec<_> = s
            .chunk_indexes
            .iter()
            .map(|c| {
                let end = c.chunk_start_offset + c.chunk_length;
                let rel: Vec<_> = c
                    .message_index_offsets
                    .iter()
                    .map(|(ch, o)| (*ch, o - end))
                    .collect();
                (
                    c.message_start_time,
                    c.message_end_time,
                    rel,
                    c.message_index_length,
                    c.compression.clone(),
                    c.uncompressed_size,
                )
            })
            .collect();
        let mut schemas: Vec<_> = s.schemas.values().map(|x| format!("{x:?}")).collect();
        schemas.sort();
        let mut channels: Vec<_> = s
            .channels
            .iter()
            .map(|(id, x)| format!("{id} {x:?}"))
            .collect();
        channels.sort();
        let names = |v: Vec<String>| v.join(",");
        format!(
            "{:?}\n{}\n{}\n{chunks:?}\n{:?}\n{:?}",
            s.stats,
            names(schemas),
            names(channels),
            s.attachment_indexes
                .iter()
                .map(|a| (a.length, a.data_size, &a.name, &a.media_type))
                .collect::<Vec<_>>(),
            s.metadata_indexes
                .iter()
                .map(|m| (m.length, &m.name))
                .collect::<Vec<_>>(),
        )
    }

    /// The CRCs the crate's reader does not check: the data section's (in DataEnd) and the
    /// summary section's (in the footer); the chunks' and the attachments' through the reader.
    fn check_crcs(bytes: &[u8]) {
        let footer = mcap::read::footer(bytes).unwrap();
        let summary_start = usize::try_from(footer.summary_start).unwrap();
        // DataEnd: opcode, length 4, the CRC: the 13 bytes before the summary
        let data_end = summary_start - 13;
        assert_eq!(bytes[data_end], op::DATA_END);
        let saved = u32::from_le_bytes(bytes[summary_start - 4..summary_start].try_into().unwrap());
        assert_eq!(
            saved,
            crc32fast::hash(&bytes[..data_end]),
            "data section CRC"
        );
        // the footer's CRC is the 4 bytes before the closing magic
        let crc_at = bytes.len() - 8 - 4;
        let saved = u32::from_le_bytes(bytes[crc_at..crc_at + 4].try_into().unwrap());
        assert_eq!(saved, footer.summary_crc);
        assert_eq!(
            saved,
            crc32fast::hash(&bytes[summary_start..crc_at]),
            "summary CRC"
        );
        let strict = mcap::read::Options::ValidateChunkCrcs.into();
        for m in mcap::MessageStream::new_with_options(bytes, strict).unwrap() {
            m.unwrap();
        }
        let s = mcap::Summary::read(bytes).unwrap().unwrap();
        for a in &s.attachment_indexes {
            mcap::read::attachment(bytes, a).unwrap();
        }
        for m in &s.metadata_indexes {
            mcap::read::metadata(bytes, m).unwrap();
        }
    }

    fn check(plan: &Plan) {
        let (a, b) = (ours(plan), crates(plan));
        check_crcs(&a);
        check_crcs(&b);
        // (not assert_eq!: a difference would print megabytes)
        let (ra, rb) = (data_records(&a), data_records(&b));
        assert_eq!(ra.len(), rb.len());
        for (x, y) in ra.iter().zip(&rb) {
            assert_eq!(x.0, y.0);
            assert!(x.1 == y.1, "the records of {} differ", x.0);
        }
        assert_eq!(summary(&a), summary(&b));
        // the messages through the index, as a reader that seeks finds them
        let s = mcap::Summary::read(&a).unwrap().unwrap();
        let mut seen = 0;
        for c in s
            .chunk_indexes
            .iter()
            .filter(|c| !c.message_index_offsets.is_empty())
        {
            for (_, entries) in s.read_message_indexes(&a, c).unwrap() {
                for e in entries {
                    let m = s.seek_message(&a, c, &e).unwrap();
                    let (_, t, data) = &plan.messages[m.sequence as usize];
                    assert_eq!((m.log_time, &*m.data), (*t, data.as_slice()));
                    seen += 1;
                }
            }
        }
        assert_eq!(seen, plan.messages.len());
        assert_eq!(ours(plan), a, "the same input, the same bytes");
    }

    /// Several chunks of messages alike enough to compress, metadata before and after, an
    /// attachment: record for record what the `mcap` crate writes, but for the compressed bytes.
    #[test]
    fn a_file_is_the_crates_record_for_record() {
        let messages = (0..3000u64)
            .map(|i| {
                let data: Vec<u8> = (0..(i % 7) * 300).map(|j| (j % 13) as u8).collect();
                ((i % 3) as usize, i / 2 * 1_000_000, data)
            })
            .collect();
        let plan = Plan {
            messages,
            metadata_first: true,
            attachment: Some(b"{\"a\": 1}".to_vec()),
        };
        check(&plan);
        let chunks = mcap::Summary::read(&ours(&plan))
            .unwrap()
            .unwrap()
            .chunk_indexes
            .len();
        assert!(chunks >= 3, "{chunks} chunks");
    }

    #[test]
    fn an_empty_file_has_its_schemas_and_channels_in_one_chunk() {
        check(&Plan {
            messages: Vec::new(),
            metadata_first: false,
            attachment: None,
        });
    }

    #[test]
    fn an_unknown_channel_or_schema_is_refused_by_id() {
        let mut f = McapFile::new(Vec::new(), "ros2", "lib", LEVEL).unwrap();
        let e = f.write_message(1, 7, 0, 0, b"").unwrap_err();
        assert!(matches!(e, McapError::UnknownChannel(7, 1)), "{e}");
        let e = f.add_channel(2, "/x", "cdr", &BTreeMap::new()).unwrap_err();
        assert!(
            matches!(e, McapError::UnknownSchema(ref t, 2) if t == "/x"),
            "{e}"
        );
        assert_eq!(f.add_channel(0, "/x", "cdr", &BTreeMap::new()).unwrap(), 1);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(16))]
        /// Any messages (sizes, channels, times out of order): the crate's records, the CRCs
        /// right, each message found through the index.
        #[test]
        fn any_messages_are_the_crates(
            messages in prop::collection::vec(
                (0usize..3, 0u64..1 << 40, prop::collection::vec(any::<u8>(), 0..3000)),
                0..400,
            ),
            metadata_first in any::<bool>(),
            attachment in prop::option::of(prop::collection::vec(any::<u8>(), 0..100)),
        ) {
            check(&Plan { messages, metadata_first, attachment });
        }
    }
}
