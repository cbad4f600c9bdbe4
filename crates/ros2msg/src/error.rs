//! The crate's one error type.

/// What can go wrong decoding or encoding a ROS 2 message: the bytes are too short for the
/// 4-byte encapsulation header, the header names a representation other than plain CDR, the
/// CDR body does not decode as the message type, or bytes are left over.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Ros2MsgError {
    /// Fewer than 4 bytes: no encapsulation header.
    #[error("{type_name}: {len} bytes is too short for the 4-byte CDR encapsulation header")]
    TooShort {
        /// the ROS 2 type being decoded (`nav_msgs/msg/Odometry`)
        type_name: &'static str,
        /// the number of bytes given
        len: usize,
    },
    /// The encapsulation identifier is not `00 00` (CDR big endian) or `00 01` (CDR little
    /// endian): e.g. XCDR2 (`00 07`, `00 09`, …), which this crate does not read.
    #[error(
        "{type_name}: encapsulation identifier {:02x} {:02x} is not plain CDR (00 00 big endian or 00 01 little endian)",
        id[0],
        id[1]
    )]
    Encapsulation {
        /// the ROS 2 type being decoded
        type_name: &'static str,
        /// the first two bytes
        id: [u8; 2],
    },
    /// The CDR body does not decode as the type (truncated, a string that is not UTF-8, …).
    #[error("{type_name}: CDR body does not decode: {message}")]
    Decode {
        /// the ROS 2 type being decoded
        type_name: &'static str,
        /// the decoder's message
        message: String,
    },
    /// The body decoded but more bytes follow than CDR's final alignment padding (at most 7).
    #[error("{type_name}: {extra} bytes left over after the message's {used} bytes")]
    TrailingBytes {
        /// the ROS 2 type being decoded
        type_name: &'static str,
        /// bytes of the body the message used
        used: usize,
        /// bytes left over
        extra: usize,
    },
    /// The message does not encode (a sequence or string longer than CDR's 2³² − 1 length).
    #[error("{type_name}: does not encode as CDR: {message}")]
    Encode {
        /// the ROS 2 type being encoded
        type_name: &'static str,
        /// the encoder's message
        message: String,
    },
    /// A [`CdrTemplate`](crate::template::CdrTemplate)'s value or stamp is not in exactly
    /// one place of the message's encoding.
    #[error(
        "{type_name} template: the sentinel of {field} is found {found} times in the CDR (it must be exactly once)"
    )]
    TemplateField {
        /// the ROS 2 type of the template
        type_name: &'static str,
        /// `value i` (the i-th value slot, from 0) or `stamp`
        field: String,
        /// how often its sentinel occurs
        found: usize,
    },
    /// A [`CdrTemplate`](crate::template::CdrTemplate) does not give back the encoder's bytes
    /// for other values: the message's layout depends on a value.
    #[error(
        "{type_name} template: filled with other values it differs from the CDR encoder's bytes (the layout depends on a value)"
    )]
    TemplateLayout {
        /// the ROS 2 type of the template
        type_name: &'static str,
    },
    /// A [`CdrTemplate`](crate::template::CdrTemplate) was given a wrong number of values.
    #[error("{type_name} template: takes {expected} values, given {given}")]
    SlotCount {
        /// the ROS 2 type of the template
        type_name: &'static str,
        /// the template's number of value slots
        expected: usize,
        /// the number of values given
        given: usize,
    },
}
