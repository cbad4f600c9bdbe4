//! Reading a run's `run.mcap` back into its time-series columns (docs/interop.md §1.5): what
//! the study report draws of a representative run written with `--format mcap`.
//!
//! The reader follows the file's own indexes: the summary at the end of the file (found from
//! the footer) gives the channels, their schemas, the message counts and the offset of every
//! chunk; each chunk is decompressed once, in file order, and only the messages of the
//! channels that carry a wanted column are decoded (CDR, [`fractrack_ros2msg::decode_cdr`]).
//! Where each column is comes from the one table the writer uses too
//! ([`crate::mcap_layout`]): `/fractrack/signals` by label, the rest from
//! `/ground_truth/odom`, `/reference`, `/cmd_vel` and `/joint_states` (a tracker run's from
//! `/odom` and `/cmd_vel`). The values are the messages' `f64`s, so they equal
//! `timeseries.csv`'s bit for bit.
//!
//! The chunks are read by this module rather than by the `mcap` crate's chunk reader, which
//! sizes its buffer by whatever a record inside a chunk claims (a damaged length aborted the
//! process on an allocation of exabytes): a chunk is decompressed into at most the size its
//! header declares, its CRC checked, and its records split with every length checked against
//! what is left.
//!
//! Nothing in the file is trusted: a file that is not MCAP, is truncated (no footer or
//! summary), has a chunk index pointing outside the file, a chunk larger than
//! [`MAX_CHUNK_BYTES`] or whose CRC does not match (checked before any record of the chunk is
//! read, so a damaged length cannot make it allocate), a message that does not decode as its channel's type, channels of different lengths,
//! sequence numbers that skip, or a `t` that is not its log time is an error naming the file
//! and what is wrong — never a panic.

use std::collections::BTreeMap;
use std::path::Path;

use fractrack_ros2msg::geometry_msgs::{PoseStamped, TwistStamped};
use fractrack_ros2msg::nav_msgs::Odometry;
use fractrack_ros2msg::sensor_msgs::JointState;
use fractrack_ros2msg::std_msgs::Float64MultiArray;
use fractrack_ros2msg::{Message, decode_cdr};

use crate::error::ResultsError;
use crate::mcap_layout::{Carrier, Field, RunKind, stamp_nanoseconds, topic};
use crate::signal::{Series, Signal, T};

/// The message encoding of every channel of a run's file.
const CDR: &str = "cdr";

/// The columns `wanted` that the run of `path` has (all of them when `wanted` holds every
/// signal), in the run's column order, read from its `run.mcap` — a run of the full robot
/// (closed or open loop) or a tracker run on the lagged unicycle
/// ([`RunKind`](crate::mcap_layout::RunKind), told by the file's channels).
///
/// # Errors
/// [`ResultsError::Read`] if the file cannot be read, [`ResultsError::Mcap`] naming the file
/// and what is wrong if it is not a complete run file of fractrack's.
pub fn read_mcap(path: &Path, wanted: &[Signal]) -> Result<Series, ResultsError> {
    let bytes = std::fs::read(path).map_err(|e| ResultsError::read(path, e))?;
    read_mcap_bytes(&bytes, wanted).map_err(|problem| ResultsError::Mcap {
        path: path.to_owned(),
        problem,
    })
}

/// The columns being read off one channel.
struct Slot {
    topic: &'static str,
    /// the fields read off each message, and their values so far
    fields: Vec<(Field, Vec<f64>)>,
    /// messages read
    count: u64,
}

/// What is read off `/fractrack/signals`.
struct Signals {
    /// the labels of the first message (every message must have the same)
    labels: Option<Vec<String>>,
    /// the values of each label, in label order
    values: Vec<Vec<f64>>,
    count: u64,
}

/// [`read_mcap`] of the file's bytes; the error is what is wrong.
pub fn read_mcap_bytes(bytes: &[u8], wanted: &[Signal]) -> Result<Series, String> {
    let summary = match mcap::Summary::read(bytes) {
        Ok(Some(s)) => s,
        Ok(None) => {
            return Err(
                "the file has no summary section (a run's file always ends with one: \
                        was it written to the end?)"
                    .to_owned(),
            );
        }
        Err(e) => {
            return Err(format!(
                "not a complete MCAP file ({e}): truncated, or not an MCAP file"
            ));
        }
    };
    let channel = |name: &str| summary.channels.values().find(|c| c.topic == name);
    let Some(signals_channel) = channel(topic::SIGNALS) else {
        return Err(format!(
            "no channel {}: not a run file of fractrack's",
            topic::SIGNALS
        ));
    };
    check_channel(signals_channel, Float64MultiArray::TYPE_NAME)?;
    let Some(kind) = RunKind::of_channels(
        channel(topic::GROUND_TRUTH).is_some(),
        channel(topic::CMD_VEL).is_some(),
    ) else {
        return Err(format!(
            "neither {} nor {}: not a run file of fractrack's",
            topic::GROUND_TRUTH,
            topic::CMD_VEL
        ));
    };
    let columns: Vec<Signal> = kind
        .columns()
        .iter()
        .filter(|s| wanted.contains(s))
        .copied()
        .collect();
    // the channels to decode: every field that may carry a wanted column (x, y both ways:
    // the labels of /fractrack/signals say which, once read)
    let mut slots: BTreeMap<u16, Slot> = BTreeMap::new();
    for c in &columns {
        let Some(field) = kind.carrier_of(c, true) else {
            continue;
        };
        let Some(ch) = channel(field.topic()) else {
            return Err(format!(
                "no channel {} (column `{}` is its {})",
                field.topic(),
                c.name,
                field.path()
            ));
        };
        check_channel(ch, type_name(field.topic()))?;
        let slot = slots.entry(ch.id).or_insert_with(|| Slot {
            topic: field.topic(),
            fields: Vec::new(),
            count: 0,
        });
        slot.fields.push((field, Vec::new()));
    }
    let mut signals = Signals {
        labels: None,
        values: Vec::new(),
        count: 0,
    };
    let mut chunks: Vec<&mcap::records::ChunkIndex> = summary.chunk_indexes.iter().collect();
    chunks.sort_by_key(|c| c.chunk_start_offset);
    for index in chunks {
        let at = |e: &dyn std::fmt::Display| {
            format!("the chunk at offset {}: {e}", index.chunk_start_offset)
        };
        let content = chunk_content(bytes, index).map_err(|e| at(&e))?;
        let mut rest: &[u8] = &content;
        while let Some((opcode, body, after)) = next_record(rest).map_err(|e| at(&e))? {
            rest = after;
            if opcode != mcap::records::op::MESSAGE {
                continue;
            }
            let Some(header) = message_header(body) else {
                return Err(at(&format_args!(
                    "a message record of {} bytes, shorter than its header",
                    body.len()
                )));
            };
            let Some(channel) = summary.channels.get(&header.channel_id) else {
                return Err(at(&format_args!(
                    "a message on channel {}, which the summary does not list",
                    header.channel_id
                )));
            };
            let m = mcap::Message {
                channel: std::sync::Arc::clone(channel),
                sequence: header.sequence,
                log_time: header.log_time,
                publish_time: header.publish_time,
                data: std::borrow::Cow::Borrowed(body.get(MESSAGE_HEADER_LEN..).unwrap_or(&[])),
            };
            if m.channel.id == signals_channel.id {
                take_signals(&mut signals, &m)?;
            } else if let Some(slot) = slots.get_mut(&m.channel.id) {
                take_fields(slot, &m)?;
            }
        }
    }
    // the summary's own counts: no chunk left out of its index
    if let Some(stats) = &summary.stats {
        let listed = stats
            .channel_message_counts
            .get(&signals_channel.id)
            .copied()
            .unwrap_or(0);
        if listed != signals.count {
            return Err(format!(
                "the summary counts {listed} messages on {} but its chunks hold {}",
                topic::SIGNALS,
                signals.count
            ));
        }
    }
    let Some(labels) = signals.labels else {
        return Err(format!(
            "no message on {}: the run has no samples",
            topic::SIGNALS
        ));
    };
    for slot in slots.values() {
        if slot.count != signals.count {
            return Err(format!(
                "{} has {} messages but {} has {}: a sample is incomplete",
                slot.topic,
                slot.count,
                topic::SIGNALS,
                signals.count
            ));
        }
    }
    let tracks_p0 = !labels.iter().any(|l| l == crate::signal::X.name);
    let mut series = Series::new(&[]);
    for c in &columns {
        let values = match kind.carrier_of(c, tracks_p0) {
            Some(field) => slots
                .values_mut()
                .flat_map(|s| s.fields.iter_mut())
                .find(|(f, _)| *f == field)
                .map(|(_, v)| std::mem::take(v)),
            None => labels
                .iter()
                .position(|l| l == c.name)
                .and_then(|i| signals.values.get_mut(i))
                .map(std::mem::take),
        };
        let Some(values) = values else {
            return Err(format!(
                "no column `{}`: {} has no entry labelled so",
                c.name,
                topic::SIGNALS
            ));
        };
        series = series.with(*c, values);
    }
    Ok(series)
}

/// The largest chunk read, uncompressed, bytes (64 MiB; the writer's chunks hold about
/// 1 MiB): a chunk header claiming more is refused before anything is allocated for it.
pub const MAX_CHUNK_BYTES: u64 = 64 << 20;

/// The bytes of a message record before its data: channel id (u16), sequence (u32), log
/// and publish times (u64 each), little-endian.
const MESSAGE_HEADER_LEN: usize = 22;

/// The header of a message record's `body`, or `None` if it is too short.
fn message_header(body: &[u8]) -> Option<mcap::records::MessageHeader> {
    let u16_at = |i: usize| body.get(i..i + 2)?.try_into().ok().map(u16::from_le_bytes);
    let u32_at = |i: usize| body.get(i..i + 4)?.try_into().ok().map(u32::from_le_bytes);
    let u64_at = |i: usize| body.get(i..i + 8)?.try_into().ok().map(u64::from_le_bytes);
    Some(mcap::records::MessageHeader {
        channel_id: u16_at(0)?,
        sequence: u32_at(2)?,
        log_time: u64_at(6)?,
        publish_time: u64_at(14)?,
    })
}

/// A record of a chunk: its opcode, its body, and the bytes after it.
type Record<'a> = (u8, &'a [u8], &'a [u8]);

/// The first record of `bytes` (an opcode, a u64 length, the body) and what follows it;
/// `None` at the end.
fn next_record(bytes: &[u8]) -> Result<Option<Record<'_>>, String> {
    let Some((&opcode, rest)) = bytes.split_first() else {
        return Ok(None);
    };
    let Some((len, rest)) = rest.split_first_chunk::<8>() else {
        return Err(format!("a record of opcode {opcode:#04x} is cut short"));
    };
    let len = u64::from_le_bytes(*len);
    match usize::try_from(len).ok().filter(|&n| n <= rest.len()) {
        Some(n) => {
            let (body, after) = rest.split_at(n);
            Ok(Some((opcode, body, after)))
        }
        None => Err(format!(
            "a record of opcode {opcode:#04x} claims {len} bytes, of {} left",
            rest.len()
        )),
    }
}

/// The uncompressed records of the chunk `index` points at: its bounds checked against the
/// file, its header's against the index and [`MAX_CHUNK_BYTES`], decompressed into at most
/// the size it declares, and its CRC checked before a record of it is read.
fn chunk_content(bytes: &[u8], index: &mcap::records::ChunkIndex) -> Result<Vec<u8>, String> {
    // an opcode byte and a u64 record length before the chunk's body
    const RECORD_PREFIX: u64 = 9;
    let start = index.chunk_start_offset.checked_add(RECORD_PREFIX);
    let end = index.chunk_start_offset.checked_add(index.chunk_length);
    let body = match (start, end) {
        (Some(start), Some(end)) if start <= end => usize::try_from(start)
            .ok()
            .zip(usize::try_from(end).ok())
            .and_then(|(a, b)| bytes.get(a..b)),
        _ => None,
    };
    let Some(body) = body else {
        return Err(format!(
            "its index points outside the file (length {}, file {} bytes)",
            index.chunk_length,
            bytes.len()
        ));
    };
    let (header, data) = match mcap::parse_record(mcap::records::op::CHUNK, body) {
        Ok(mcap::records::Record::Chunk { header, data }) => (header, data),
        Ok(_) => return Err("its index points at a record that is not a chunk".to_owned()),
        Err(e) => return Err(e.to_string()),
    };
    if header.uncompressed_size > MAX_CHUNK_BYTES {
        return Err(format!(
            "it claims {} bytes uncompressed, more than the {MAX_CHUNK_BYTES} read",
            header.uncompressed_size
        ));
    }
    if header.uncompressed_size != index.uncompressed_size
        || header.compression != index.compression
    {
        return Err(format!(
            "its header ({} bytes uncompressed, compression `{}`) is not what the summary's \
             index says ({} bytes, `{}`)",
            header.uncompressed_size,
            header.compression,
            index.uncompressed_size,
            index.compression
        ));
    }
    // at most MAX_CHUNK_BYTES, checked above
    let size = usize::try_from(header.uncompressed_size).unwrap_or(0);
    let content = match header.compression.as_str() {
        "" => data.into_owned(),
        "zstd" => zstd::bulk::decompress(&data, size).map_err(|e| format!("zstd: {e}"))?,
        other => return Err(format!("compression `{other}`: only zstd is read")),
    };
    if content.len() != size {
        return Err(format!(
            "it holds {} bytes uncompressed, not the {size} its header says",
            content.len()
        ));
    }
    if header.uncompressed_crc != 0 && crc32fast::hash(&content) != header.uncompressed_crc {
        return Err("its CRC does not match its content (the file is damaged)".to_owned());
    }
    Ok(content)
}

/// The ROS 2 type of the messages on `name`, one of the channels carrying columns.
fn type_name(name: &str) -> &'static str {
    match name {
        topic::GROUND_TRUTH | topic::ODOM => Odometry::TYPE_NAME,
        topic::REFERENCE => PoseStamped::TYPE_NAME,
        topic::CMD_VEL => TwistStamped::TYPE_NAME,
        topic::JOINT_STATES => JointState::TYPE_NAME,
        _ => Float64MultiArray::TYPE_NAME,
    }
}

/// A channel's encoding and schema are the ones fractrack writes.
fn check_channel(ch: &mcap::Channel<'_>, type_name: &str) -> Result<(), String> {
    if ch.message_encoding != CDR {
        return Err(format!(
            "channel {} has message encoding `{}`, not `{CDR}`",
            ch.topic, ch.message_encoding
        ));
    }
    let schema = ch.schema.as_ref().map(|s| s.name.as_str());
    if schema != Some(type_name) {
        return Err(format!(
            "channel {} has schema {}, not {type_name}",
            ch.topic,
            schema.map_or("none".to_owned(), |s| format!("`{s}`"))
        ));
    }
    Ok(())
}

/// A message's sequence number is its sample's index.
fn check_sequence(m: &mcap::Message<'_>, count: u64) -> Result<(), String> {
    if u64::from(m.sequence) != count {
        return Err(format!(
            "message {count} of {} has sequence number {} (a message is missing or out of \
             order)",
            m.channel.topic, m.sequence
        ));
    }
    Ok(())
}

fn decode<T: Message>(m: &mcap::Message<'_>, count: u64) -> Result<T, String> {
    decode_cdr::<T>(&m.data).map_err(|e| {
        format!(
            "message {count} of {} (log time {} ns) does not decode: {e}",
            m.channel.topic, m.log_time
        )
    })
}

fn take_signals(s: &mut Signals, m: &mcap::Message<'_>) -> Result<(), String> {
    check_sequence(m, s.count)?;
    let a: Float64MultiArray = decode(m, s.count)?;
    if a.layout.dim.len() != a.data.len() {
        return Err(format!(
            "message {} of {} has {} labels for {} values",
            s.count,
            topic::SIGNALS,
            a.layout.dim.len(),
            a.data.len()
        ));
    }
    match &s.labels {
        None => {
            let labels: Vec<String> = a.layout.dim.iter().map(|d| d.label.clone()).collect();
            if labels.first().map(String::as_str) != Some(T.name) {
                return Err(format!(
                    "the first entry of {} is {:?}, not `t`",
                    topic::SIGNALS,
                    labels.first().map_or("nothing", String::as_str)
                ));
            }
            s.values = vec![Vec::new(); labels.len()];
            s.labels = Some(labels);
        }
        Some(labels) => {
            if labels.len() != a.layout.dim.len()
                || labels.iter().zip(&a.layout.dim).any(|(l, d)| *l != d.label)
            {
                return Err(format!(
                    "message {} of {} has other labels than the first",
                    s.count,
                    topic::SIGNALS
                ));
            }
        }
    }
    // `t` is the log time, rounded to whole nanoseconds
    let t = a.data.first().copied().unwrap_or(f64::NAN);
    if stamp_nanoseconds(t) != m.log_time || !t.is_finite() {
        return Err(format!(
            "message {} of {} has t = {t} s at log time {} ns",
            s.count,
            topic::SIGNALS,
            m.log_time
        ));
    }
    for (column, x) in s.values.iter_mut().zip(&a.data) {
        column.push(*x);
    }
    s.count += 1;
    Ok(())
}

fn take_fields(slot: &mut Slot, m: &mcap::Message<'_>) -> Result<(), String> {
    check_sequence(m, slot.count)?;
    let message = match slot.topic {
        topic::GROUND_TRUTH | topic::ODOM => Carrier::Odometry(Box::new(decode(m, slot.count)?)),
        topic::REFERENCE => Carrier::Pose(decode(m, slot.count)?),
        topic::CMD_VEL => Carrier::Twist(decode(m, slot.count)?),
        _ => Carrier::Joints(decode(m, slot.count)?),
    };
    for (field, values) in &mut slot.fields {
        let Some(x) = field.of(&message) else {
            return Err(format!(
                "message {} of {} has no {}",
                slot.count,
                slot.topic,
                field.path()
            ));
        };
        values.push(x);
    }
    slot.count += 1;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::signal::CLOSED_LOOP_SIGNALS;

    #[test]
    fn what_is_not_mcap_is_refused_in_words() {
        for bytes in [&b""[..], b"t,x\n0,1\n", b"\x89MCAP0\r\n"] {
            let e = read_mcap_bytes(bytes, &CLOSED_LOOP_SIGNALS).unwrap_err();
            assert!(e.contains("not a complete MCAP file"), "{e}");
        }
    }

    #[test]
    fn a_missing_file_is_a_read_error_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("run.mcap");
        let e = read_mcap(&p, &CLOSED_LOOP_SIGNALS).unwrap_err();
        assert!(matches!(e, ResultsError::Read { .. }));
        assert!(e.to_string().contains("run.mcap"), "{e}");
    }

    /// A file with the summary but no `/fractrack/signals` is not a run.
    #[test]
    fn a_file_without_the_signals_channel_is_not_a_run() {
        let mut w = mcap::WriteOptions::new()
            .create(std::io::Cursor::new(Vec::new()))
            .unwrap();
        let schema = w
            .add_schema(Odometry::TYPE_NAME, "ros2msg", Odometry::SCHEMA.as_bytes())
            .unwrap();
        w.add_channel(schema, topic::ODOM, CDR, &BTreeMap::new())
            .unwrap();
        w.finish().unwrap();
        let bytes = w.into_inner().into_inner();
        let e = read_mcap_bytes(&bytes, &CLOSED_LOOP_SIGNALS).unwrap_err();
        assert!(e.contains("no channel /fractrack/signals"), "{e}");
    }
}
