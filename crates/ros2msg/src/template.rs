//! A message's CDR as a constant template with a few fields patched in: what a writer that
//! sends the same message shape over and over (a run's MCAP channels, one message per sample)
//! uses instead of the serde encoder, with no allocation and no serialiser per message.
//!
//! # Why a template is exact
//!
//! CDR is positional ([`crate::cdr`]): each field's offset depends on the lengths of the
//! strings and sequences before it and on alignment, never on the value of a `float64` or of
//! a `Time`. So for a message whose strings and sequence lengths are fixed (`odom`,
//! `base_link`, two joints, sixteen labels) the bytes are a constant except at the offsets of
//! the fields that change, and writing the new values' little-endian bytes at those offsets
//! gives exactly what the serde encoder ([`crate::encode_cdr`]) would write.
//!
//! # How it is built
//!
//! From the serde encoder itself, which stays the oracle: [`CdrTemplate::new`] takes a
//! function `make(stamp, values)` building the message with the `N` values that change in
//! `N` `float64` fields (and `stamp` in its header, if it has one), encodes it once with a
//! distinct sentinel in each of them (NaN payloads `0x7ff4_c0de_0000_000i`, a stamp of
//! `0x5ec0_5ec1` s and `0x3ade_0a5e` ns) and finds each sentinel's 8 bytes in the encoding,
//! where it must occur exactly once. It then checks the template against the encoder for a
//! second set of values (its fill must equal a fresh encoding byte for byte), which fails
//! if the layout depended on a value. The crate's tests check the same equality for random
//! values and stamps on every message shape fractrack writes (`tests/template.rs`).

use crate::Message;
use crate::builtin_interfaces::Time;
use crate::cdr::encode_cdr_into;
use crate::error::Ros2MsgError;

/// The sentinel of value slot `i`: a NaN whose payload names the slot (the encoder writes a
/// NaN's bits unchanged, and no message of this crate holds such a payload otherwise).
fn sentinel(i: usize, base: u64) -> f64 {
    f64::from_bits(base | (i as u64 & 0xffff_ffff))
}

/// Sentinel payloads: the first to locate the slots, the second to check the template.
const LOCATE: u64 = 0x7ff4_c0de_0000_0000;
const CHECK: u64 = 0x7ff4_beef_0000_0000;

/// The stamp that locates the header's `Time` (seconds, then nanoseconds).
const STAMP_SENTINEL: Time = Time {
    sec: 0x5ec0_5ec1,
    nanosec: 0x3ade_0a5e,
};
/// The stamp of the check.
const STAMP_CHECK: Time = Time {
    sec: 0x1234_5678,
    nanosec: 0x0bad_cafe,
};

/// Where `pattern` occurs in `bytes`: its first offset and the number of occurrences.
fn find(bytes: &[u8], pattern: [u8; 8]) -> (Option<usize>, usize) {
    let mut first = None;
    let mut count = 0;
    for (i, w) in bytes.windows(8).enumerate() {
        if w == pattern {
            first.get_or_insert(i);
            count += 1;
        }
    }
    (first, count)
}

/// The little-endian bytes of a stamp as CDR writes it (`int32` seconds, `uint32`
/// nanoseconds, contiguous: both 4-aligned).
fn stamp_bytes(t: Time) -> [u8; 8] {
    let mut b = [0; 8];
    let (sec, nanosec) = b.split_at_mut(4);
    sec.copy_from_slice(&t.sec.to_le_bytes());
    nanosec.copy_from_slice(&t.nanosec.to_le_bytes());
    b
}

/// The CDR of one message shape with its header stamp and `slots()` `float64` fields left to
/// fill ([module docs](self)). [`CdrTemplate::fill`] writes new values and returns the
/// message's bytes, 4-byte encapsulation header included, equal to
/// [`encode_cdr`](crate::encode_cdr) of the message with those values.
#[derive(Debug, Clone)]
pub struct CdrTemplate {
    type_name: &'static str,
    /// the message's CDR, header included, with the last values filled in
    bytes: Vec<u8>,
    /// the offset of the header's stamp in `bytes`, if the message has one
    stamp: Option<usize>,
    /// the offset of each value slot in `bytes`, in the order of `make`'s values
    slots: Vec<usize>,
}

impl CdrTemplate {
    /// The template of the messages `make(stamp, values)` builds, `values` being `slots`
    /// doubles each of which `make` puts in one `float64` field (and `stamp` in the header;
    /// a `make` that ignores `stamp` gives a template without one).
    ///
    /// # Errors
    /// [`Ros2MsgError::Encode`] if the message does not encode,
    /// [`Ros2MsgError::TemplateField`] if a value's or the stamp's sentinel is not found
    /// exactly once (a value written in no field, or in two), [`Ros2MsgError::TemplateLayout`]
    /// if the template does not give back the encoder's bytes for other values (the layout
    /// depends on them: `make` puts a value in a length or a string).
    pub fn new<T: Message>(
        slots: usize,
        make: impl Fn(Time, &[f64]) -> T,
    ) -> Result<Self, Ros2MsgError> {
        let type_name = T::TYPE_NAME;
        let values = |base: u64| (0..slots).map(|i| sentinel(i, base)).collect::<Vec<_>>();
        let mut bytes = Vec::new();
        encode_cdr_into(&make(STAMP_SENTINEL, &values(LOCATE)), &mut bytes)?;
        let stamp = match find(&bytes, stamp_bytes(STAMP_SENTINEL)) {
            (_, 0) => None,
            (Some(at), 1) => Some(at),
            (_, found) => {
                return Err(Ros2MsgError::TemplateField {
                    type_name,
                    field: "stamp".to_owned(),
                    found,
                });
            }
        };
        let mut offsets = Vec::with_capacity(slots);
        for i in 0..slots {
            match find(&bytes, sentinel(i, LOCATE).to_le_bytes()) {
                (Some(at), 1) => offsets.push(at),
                (_, found) => {
                    return Err(Ros2MsgError::TemplateField {
                        type_name,
                        field: format!("value {i}"),
                        found,
                    });
                }
            }
        }
        let mut template = Self {
            type_name,
            bytes,
            stamp,
            slots: offsets,
        };
        let check = values(CHECK);
        let mut expected = Vec::new();
        encode_cdr_into(&make(STAMP_CHECK, &check), &mut expected)?;
        if template.fill(STAMP_CHECK, &check)? != expected.as_slice() {
            return Err(Ros2MsgError::TemplateLayout { type_name });
        }
        Ok(template)
    }

    /// The number of values [`CdrTemplate::fill`] takes.
    pub fn slots(&self) -> usize {
        self.slots.len()
    }

    /// Whether the message has a header stamp that [`CdrTemplate::fill`] sets.
    pub fn has_stamp(&self) -> bool {
        self.stamp.is_some()
    }

    /// Writes `stamp` (if the message has one) and `values` (one per slot, in `make`'s order)
    /// into the template and returns the message's CDR, header included. No allocation.
    ///
    /// # Errors
    /// [`Ros2MsgError::SlotCount`] if `values` does not hold [`CdrTemplate::slots`] values
    /// (nothing is written then).
    pub fn fill(&mut self, stamp: Time, values: &[f64]) -> Result<&[u8], Ros2MsgError> {
        if values.len() != self.slots.len() {
            return Err(Ros2MsgError::SlotCount {
                type_name: self.type_name,
                expected: self.slots.len(),
                given: values.len(),
            });
        }
        if let Some(at) = self.stamp {
            put(&mut self.bytes, at, stamp_bytes(stamp));
        }
        for (&at, v) in self.slots.iter().zip(values) {
            put(&mut self.bytes, at, v.to_le_bytes());
        }
        Ok(&self.bytes)
    }

    /// The message's CDR with the values last filled in (the sentinels of the check before
    /// the first [`CdrTemplate::fill`]).
    pub fn bytes(&self) -> &[u8] {
        &self.bytes
    }
}

/// Writes `value` at `at` in `bytes`: every offset was found inside `bytes`, which never
/// changes length, so the range is always there (and a write out of range is skipped rather
/// than a panic).
fn put(bytes: &mut [u8], at: usize, value: [u8; 8]) {
    if let Some(dst) = bytes.get_mut(at..at.saturating_add(8)) {
        dst.copy_from_slice(&value);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::encode_cdr;
    use crate::geometry_msgs::{Twist, TwistStamped, Vector3};
    use crate::std_msgs::Header;

    fn twist_stamped(stamp: Time, v: &[f64]) -> TwistStamped {
        let g = |i: usize| v.get(i).copied().unwrap_or_default();
        TwistStamped {
            header: Header {
                stamp,
                frame_id: "base_link".to_owned(),
            },
            twist: Twist {
                linear: Vector3 {
                    x: g(0),
                    y: 0.0,
                    z: 0.0,
                },
                angular: Vector3 {
                    x: 0.0,
                    y: 0.0,
                    z: g(1),
                },
            },
        }
    }

    #[test]
    fn fill_equals_the_encoder() {
        let mut t = CdrTemplate::new(2, twist_stamped).unwrap();
        assert!(t.has_stamp());
        assert_eq!(t.slots(), 2);
        let stamp = Time {
            sec: 7,
            nanosec: 25,
        };
        let got = t.fill(stamp, &[0.5, -1.25]).unwrap().to_vec();
        assert_eq!(
            got,
            encode_cdr(&twist_stamped(stamp, &[0.5, -1.25])).unwrap()
        );
    }

    #[test]
    fn a_value_in_no_field_or_two_is_refused() {
        let e = CdrTemplate::new(3, twist_stamped).unwrap_err();
        assert!(
            e.to_string().contains("value 2") && e.to_string().contains("0 times"),
            "{e}"
        );
        let twice = |stamp, v: &[f64]| {
            let mut m = twist_stamped(stamp, v);
            m.twist.angular.x = m.twist.linear.x;
            m
        };
        let e = CdrTemplate::new(2, twice).unwrap_err();
        assert!(
            e.to_string().contains("value 0") && e.to_string().contains("2 times"),
            "{e}"
        );
    }

    #[test]
    fn a_value_in_the_layout_is_refused() {
        let frame = |stamp, v: &[f64]| {
            let mut m = twist_stamped(stamp, v);
            // the length of the frame id depends on the value
            m.header.frame_id = if v[0].to_bits() & 0x0000_ffff_0000_0000 == 0xc0de_0000_0000 {
                "a".to_owned()
            } else {
                "bb".to_owned()
            };
            m
        };
        let e = CdrTemplate::new(2, frame).unwrap_err();
        assert!(matches!(e, Ros2MsgError::TemplateLayout { .. }), "{e}");
    }

    #[test]
    fn a_wrong_number_of_values_is_refused_and_nothing_written() {
        let mut t = CdrTemplate::new(2, twist_stamped).unwrap();
        let before = t.bytes().to_vec();
        let e = t.fill(Time::default(), &[1.0]).unwrap_err();
        assert!(
            e.to_string().contains("2 values") && e.to_string().contains("1"),
            "{e}"
        );
        assert_eq!(t.bytes(), before.as_slice());
    }
}
