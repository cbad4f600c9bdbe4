//! The DDS side of a node: one participant, ROS 2's topic and type names, its QoS profiles,
//! and readers and writers of whole serialised messages.
//!
//! ROS 2 maps a topic `/odom` to the DDS topic `rt/odom` and a message type
//! `nav_msgs/msg/Odometry` to the DDS type `nav_msgs::msg::dds_::Odometry_`
//! ([`dds_topic`], [`dds_type`]); a DDS implementation that has the message definitions
//! (Cyclone DDS, Fast DDS, RustDDS) talks to any ROS 2 node this way.
//!
//! Readers and writers carry [`RawMessage`]s: a message's CDR bytes with their 4-byte
//! encapsulation header, exactly as ROS 2 serialises them (and as rosbag2 stores them). The
//! node decodes them itself, so that a payload that does not decode is counted and dropped
//! ([`crate::health`]) instead of being lost inside the DDS library.
//!
//! Discovery: with [`Network::Loopback`] (the default of both nodes) the participant
//! advertises and joins multicast on 127.0.0.1 only and announces itself to the localhost
//! peers by unicast; nothing leaves the machine. [`Network::All`] uses every interface, as a
//! ROS 2 node on a robot's network does.

use std::net::{IpAddr, Ipv4Addr};
use std::time::Duration;

use rustdds::no_key::{
    DataReader, DataWriter, Decode, DefaultDecoder, DeserializerAdapter, SerializerAdapter,
};
use rustdds::policy::{Durability, History, Reliability};
use rustdds::{
    DomainParticipant, DomainParticipantBuilder, Publisher, QosPolicies, QosPolicyBuilder,
    RepresentationIdentifier, Subscriber, TopicKind,
};

use crate::error::Ros2Error;

/// The ROS 2 prefix of a topic's DDS name (`rt/`).
pub const TOPIC_PREFIX: &str = "rt";

/// The DDS topic of a ROS 2 topic: `/odom` → `rt/odom`.
pub fn dds_topic(ros_topic: &str) -> String {
    format!("{TOPIC_PREFIX}/{}", ros_topic.trim_start_matches('/'))
}

/// The DDS type of a ROS 2 message type: `nav_msgs/msg/Odometry` →
/// `nav_msgs::msg::dds_::Odometry_`.
pub fn dds_type(ros_type: &str) -> String {
    let mut parts: Vec<&str> = ros_type.split('/').collect();
    let name = parts.pop().unwrap_or_default();
    let mut out = String::new();
    for p in parts {
        out.push_str(p);
        out.push_str("::");
    }
    out.push_str("dds_::");
    out.push_str(name);
    out.push('_');
    out
}

/// Which interfaces the participant uses for discovery and data.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Network {
    /// 127.0.0.1 only (multicast joined and sent on the loopback only; the localhost peers
    /// announced by unicast): nothing leaves the machine
    #[default]
    Loopback,
    /// every interface, as a ROS 2 node on a robot's network
    All,
}

/// The domain id of `ROS_DOMAIN_ID` (default 0; 0 … 232, as ROS 2 allows). The error names
/// the variable and its value.
pub fn domain_from_env() -> Result<u16, Ros2Error> {
    match std::env::var("ROS_DOMAIN_ID") {
        Err(_) => Ok(0),
        Ok(v) if v.trim().is_empty() => Ok(0),
        Ok(v) => match v.trim().parse::<u16>() {
            Ok(d) if d <= 232 => Ok(d),
            _ => Err(Ros2Error::DomainId { value: v }),
        },
    }
}

/// A QoS profile of ROS 2's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Profile {
    /// ROS 2's default: reliable, volatile, keep last 10
    Default,
    /// `/plan` (a latched topic): reliable, transient local, keep last 1, so that a node that
    /// starts later still gets it
    Latched,
    /// `/clock` as ROS 2 publishes it: best effort would lose ticks in lockstep, so reliable,
    /// volatile, keep last 10 (a best-effort subscriber still matches it)
    Clock,
}

impl Profile {
    /// A reader's QoS: best effort except for the latched `/plan`. A best-effort reader
    /// matches a reliable writer; it takes what arrives, never waiting for an older sample to
    /// be repaired (RustDDS's reliable reader that joins a writer which already wrote can wait
    /// for the writer's first samples forever). The nodes' protocols do not need the repair:
    /// in lockstep the robot sends a period's messages again until it has its command, and
    /// the node answers a repeated `/odom` again; on the wall clock each period has fresh
    /// values.
    fn reader_qos(self) -> QosPolicies {
        match self {
            Profile::Latched => self.qos(),
            Profile::Default | Profile::Clock => QosPolicyBuilder::new()
                .reliability(Reliability::BestEffort)
                .durability(Durability::Volatile)
                .history(History::KeepLast { depth: 10 })
                .build(),
        }
    }

    fn qos(self) -> QosPolicies {
        let reliable = Reliability::Reliable {
            max_blocking_time: rustdds::Duration::from_millis(100),
        };
        let b = QosPolicyBuilder::new().reliability(reliable);
        match self {
            Profile::Default | Profile::Clock => b
                .durability(Durability::Volatile)
                .history(History::KeepLast { depth: 10 })
                .build(),
            Profile::Latched => b
                .durability(Durability::TransientLocal)
                .history(History::KeepLast { depth: 1 })
                .build(),
        }
    }
}

/// One serialised message: CDR with its 4-byte encapsulation header (`00 01 00 00` for
/// little-endian CDR), as ROS 2 puts it on the wire and rosbag2 stores it.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct RawMessage(pub Vec<u8>);

impl RawMessage {
    /// Whether the body is big-endian CDR (encapsulation `00 00`).
    pub fn is_big_endian(&self) -> bool {
        self.0.get(..2) == Some(&[0, 0][..])
    }
}

/// The raw adapters: a received payload becomes a [`RawMessage`] (never an error); a written
/// one must be little-endian CDR with its header.
pub struct RawAdapter;

const ENCODINGS: [RepresentationIdentifier; 2] = [
    RepresentationIdentifier::CDR_LE,
    RepresentationIdentifier::CDR_BE,
];

/// A raw payload cannot fail to be taken as bytes.
#[derive(Debug, thiserror::Error)]
#[error("raw payload")]
pub struct Infallible;

/// The decoder of [`RawAdapter`].
#[derive(Clone, Copy)]
pub struct RawDecoder;

impl<'de> Decode<'de, RawMessage> for RawDecoder {
    type Error = Infallible;
    fn decode_bytes(
        self,
        input: &'de [u8],
        encoding: RepresentationIdentifier,
    ) -> Result<RawMessage, Infallible> {
        let kind = if encoding == RepresentationIdentifier::CDR_BE {
            0
        } else {
            1
        };
        let mut v = Vec::with_capacity(input.len() + 4);
        v.extend_from_slice(&[0, kind, 0, 0]);
        v.extend_from_slice(input);
        Ok(RawMessage(v))
    }
}

impl DeserializerAdapter<RawMessage> for RawAdapter {
    type Error = Infallible;
    type Decoded = RawMessage;
    fn supported_encodings() -> &'static [RepresentationIdentifier] {
        &ENCODINGS
    }
    fn transform_decoded(decoded: RawMessage) -> RawMessage {
        decoded
    }
}

impl DefaultDecoder<RawMessage> for RawAdapter {
    type Decoder = RawDecoder;
    const DECODER: RawDecoder = RawDecoder;
}

/// A message to write was not little-endian CDR with its header.
#[derive(Debug, thiserror::Error)]
#[error("a message to write must start with the little-endian CDR header 00 01 00 00")]
pub struct NotCdrLe;

impl SerializerAdapter<RawMessage> for RawAdapter {
    type Error = NotCdrLe;
    fn output_encoding() -> RepresentationIdentifier {
        RepresentationIdentifier::CDR_LE
    }
    fn to_bytes(value: &RawMessage) -> Result<rustdds::bytes::Bytes, NotCdrLe> {
        match value.0.split_at_checked(4) {
            Some((&[0, 1, _, _], body)) => Ok(rustdds::bytes::Bytes::copy_from_slice(body)),
            _ => Err(NotCdrLe),
        }
    }
}

/// A reader of one topic.
pub type Reader = DataReader<RawMessage, RawAdapter>;
/// A writer of one topic.
pub type Writer = DataWriter<RawMessage, RawAdapter>;

/// An event poll with `readers` registered for readability, the `i`-th under `Token(i)`.
pub fn poll_readers<'r>(
    readers: impl IntoIterator<Item = &'r mut Reader>,
) -> Result<rustdds::mio1::Poll, Ros2Error> {
    let poll = rustdds::mio1::Poll::new().map_err(|e| Ros2Error::Dds {
        what: "the event poll".to_owned(),
        message: e.to_string(),
    })?;
    for (i, r) in readers.into_iter().enumerate() {
        poll.registry()
            .register(
                r,
                rustdds::mio1::Token(i),
                rustdds::mio1::Interest::READABLE,
            )
            .map_err(|e| Ros2Error::Dds {
                what: "registering a reader".to_owned(),
                message: e.to_string(),
            })?;
    }
    Ok(poll)
}

/// A node's DDS participant with one publisher and one subscriber.
pub struct Transport {
    participant: DomainParticipant,
    publisher: Publisher,
    subscriber: Subscriber,
}

impl Transport {
    /// A participant in `domain` on `network`.
    pub fn new(domain: u16, network: Network) -> Result<Self, Ros2Error> {
        let mut b = DomainParticipantBuilder::new(domain);
        if network == Network::Loopback {
            b = b.with_only_networks([IpAddr::V4(Ipv4Addr::LOCALHOST)]);
        }
        let participant = b.build().map_err(|e| Ros2Error::Dds {
            what: "the DDS participant".to_owned(),
            message: e.to_string(),
        })?;
        let qos = Profile::Default.qos();
        let publisher = participant
            .create_publisher(&qos)
            .map_err(|e| dds("the publisher", e))?;
        let subscriber = participant
            .create_subscriber(&qos)
            .map_err(|e| dds("the subscriber", e))?;
        Ok(Self {
            participant,
            publisher,
            subscriber,
        })
    }

    fn topic(
        &self,
        ros_topic: &str,
        ros_type: &str,
        profile: Profile,
    ) -> Result<rustdds::Topic, Ros2Error> {
        self.participant
            .create_topic(
                dds_topic(ros_topic),
                dds_type(ros_type),
                &profile.qos(),
                TopicKind::NoKey,
            )
            .map_err(|e| dds(&format!("the topic {ros_topic}"), e))
    }

    /// A writer of `ros_topic` (`/cmd_vel`) with messages of `ros_type`
    /// (`geometry_msgs/msg/TwistStamped`).
    pub fn writer(
        &self,
        ros_topic: &str,
        ros_type: &str,
        profile: Profile,
    ) -> Result<Writer, Ros2Error> {
        let topic = self.topic(ros_topic, ros_type, profile)?;
        self.publisher
            .create_datawriter_no_key::<RawMessage, RawAdapter>(&topic, Some(profile.qos()))
            .map_err(|e| dds(&format!("a writer of {ros_topic}"), e))
    }

    /// Whether discovery knows a reader of `ros_topic` in another participant (any process
    /// on the domain). Discovery records a remote reader before the writers are matched with
    /// it, so a writer that sends only while this holds loses nothing a reader could have
    /// received. It reads a snapshot of the discovery database (it allocates): call it now
    /// and then, not for every message.
    pub fn has_remote_reader(&self, ros_topic: &str) -> bool {
        let name = dds_topic(ros_topic);
        self.participant
            .discovered_readers()
            .iter()
            .any(|r| r.subscription_topic_data.topic_name() == &name)
    }

    /// A reader of `ros_topic` with messages of `ros_type`.
    pub fn reader(
        &self,
        ros_topic: &str,
        ros_type: &str,
        profile: Profile,
    ) -> Result<Reader, Ros2Error> {
        let topic = self.topic(ros_topic, ros_type, profile)?;
        self.subscriber
            .create_datareader_no_key::<RawMessage, RawAdapter>(&topic, Some(profile.reader_qos()))
            .map_err(|e| dds(&format!("a reader of {ros_topic}"), e))
    }
}

fn dds(what: &str, e: impl std::fmt::Display) -> Ros2Error {
    Ros2Error::Dds {
        what: what.to_owned(),
        message: e.to_string(),
    }
}

/// Writes `message` on `writer`; the error names the topic.
pub fn write(writer: &Writer, topic: &str, message: RawMessage) -> Result<(), Ros2Error> {
    writer.write(message, None).map_err(|e| Ros2Error::Dds {
        what: format!("writing {topic}"),
        message: format!("{e:?}"),
    })
}

/// The participant a sample came from: its writer's GUID prefix, one per DDS participant (a
/// process of fractrack's, or of any DDS peer), the same for all the topics it writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Sender(pub [u8; 12]);

impl Sender {
    fn of(guid: rustdds::GUID) -> Self {
        let mut bytes = [0; 12];
        for (b, p) in bytes.iter_mut().zip(guid.prefix.as_ref()) {
            *b = *p;
        }
        Self(bytes)
    }
}

/// Takes every message waiting on `reader` (oldest first) into `out`; the error names the
/// topic.
pub fn take_all(
    reader: &mut Reader,
    topic: &str,
    out: &mut Vec<RawMessage>,
) -> Result<(), Ros2Error> {
    take_each(reader, topic, |s| out.push(s.into_value()))
}

/// [`take_all`] with each message's [`Sender`].
pub fn take_all_from(
    reader: &mut Reader,
    topic: &str,
    out: &mut Vec<(Sender, RawMessage)>,
) -> Result<(), Ros2Error> {
    take_each(reader, topic, |s| {
        let sender = Sender::of(s.sample_info().writer_guid());
        out.push((sender, s.into_value()));
    })
}

/// Hands every sample waiting on `reader` (oldest first) to `f`; the error names the topic.
fn take_each(
    reader: &mut Reader,
    topic: &str,
    mut f: impl FnMut(rustdds::no_key::DataSample<RawMessage>),
) -> Result<(), Ros2Error> {
    loop {
        match reader.take_next_sample() {
            Ok(Some(s)) => f(s),
            Ok(None) => return Ok(()),
            Err(e) => {
                return Err(Ros2Error::Dds {
                    what: format!("reading {topic}"),
                    message: format!("{e:?}"),
                });
            }
        }
    }
}

/// How long a node waits at most between two looks at its readers when nothing arrives.
pub const IDLE_POLL: Duration = Duration::from_millis(20);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ros2_names() {
        assert_eq!(dds_topic("/odom"), "rt/odom");
        assert_eq!(dds_topic("/fractrack/signals"), "rt/fractrack/signals");
        assert_eq!(
            dds_type("nav_msgs/msg/Odometry"),
            "nav_msgs::msg::dds_::Odometry_"
        );
        assert_eq!(
            dds_type("geometry_msgs/msg/TwistStamped"),
            "geometry_msgs::msg::dds_::TwistStamped_"
        );
    }

    #[test]
    fn raw_payloads_keep_their_header() {
        let m = RawDecoder
            .decode_bytes(&[1, 2, 3], RepresentationIdentifier::CDR_LE)
            .unwrap();
        assert_eq!(m.0, vec![0, 1, 0, 0, 1, 2, 3]);
        assert!(!m.is_big_endian());
        assert_eq!(RawAdapter::to_bytes(&m).unwrap().as_ref(), &[1, 2, 3]);
        assert!(RawAdapter::to_bytes(&RawMessage(vec![0, 0, 0, 0, 9])).is_err());
        assert!(RawAdapter::to_bytes(&RawMessage(vec![0, 1])).is_err());
    }
}
