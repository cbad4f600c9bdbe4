//! `run.mcap` read back with Foxglove's `mcap` reader: the profile, schemas, channels,
//! message counts, summary and chunk indexes, metadata and attachment; every value equal, bit
//! for bit, to `timeseries.csv` of the same run; every message's bytes the serde encoder's
//! of it; two runs byte-identical; an interrupted run
//! leaves no file.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::atomic::AtomicBool;

use fractrack_results::signal::TimeseriesFormat;
use fractrack_ros2msg::Message;
use fractrack_ros2msg::geometry_msgs::{PoseStamped, TwistStamped};
use fractrack_ros2msg::nav_msgs::{Odometry, Path as RosPath};
use fractrack_ros2msg::sensor_msgs::JointState;
use fractrack_ros2msg::std_msgs::Float64MultiArray;
use fractrack_ros2msg::tf2_msgs::TfMessage;
use fractrack_ros2msg::{decode_cdr, encode_cdr};
use fractrack_sim::mcap_writer::{self, PLAN_SPACING, topic};
use fractrack_sim::scenario::Scenario;
use fractrack_sim::study::Run;

const CIRCLE: &str = "[trajectory]\nkind = \"circle\"\n[controller]\nkind = \"fuzzy-fopidf\"\n\
                      [simulation]\nduration = 1.5\noutput_every = 7\n";
const COM: &str = "[trajectory]\nkind = \"sinusoid\"\n[controller]\nkind = \"pid\"\n\
                   tracking_point = \"com\"\n[simulation]\nduration = 0.5\n";
const ODOMETRY: &str = "[trajectory]\nkind = \"lemniscate\"\n[controller]\nkind = \"fopid\"\n\
                        [sensing]\nmeasurement = \"odometry\"\ncounts_per_rev = 4096\n\
                        [simulation]\nduration = 0.4\n";
const OPEN: &str = "[controller]\nkind = \"open-loop\"\ntorques = [0.1, 0.08]\n\
                    [simulation]\nduration = 0.3\n";

/// Runs `text` in `format` into `dir`.
fn run(text: &str, format: TimeseriesFormat, dir: &Path) {
    let mut s = Scenario::from_toml_str(text, "test").unwrap();
    s.simulation.timeseries_format = format;
    let built = s.build().unwrap();
    let out = Run::of(&built).into_dir(dir).execute().unwrap();
    assert!(out.termination.is_finished());
}

/// The CSV's columns by name, and its rows.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

/// Every value of one sample that the file carries, by its time-series column name, read the
/// way docs/interop.md §1 says.
#[derive(Default)]
struct Row {
    values: BTreeMap<String, f64>,
    log_time: u64,
}

/// The decoded file: the rows, per topic message counts, the plan, and the /odom, /tf
/// messages (for their own checks).
#[derive(Default)]
struct Decoded {
    rows: Vec<Row>,
    counts: BTreeMap<String, usize>,
    plan: Option<RosPath>,
    odom: Vec<Odometry>,
    truth: Vec<Odometry>,
    tf: Vec<TfMessage>,
    joints: Vec<JointState>,
    /// the labels of the first `/fractrack/signals` message
    labels: Vec<String>,
}

/// The message in `data`, whose bytes are exactly the serde encoder's of it (the writer's
/// CDR templates give back what encoding the message would).
fn exact<T: Message>(data: &[u8]) -> T {
    let message: T = decode_cdr(data).unwrap();
    assert_eq!(
        encode_cdr(&message).unwrap(),
        data,
        "{} differs from its encoding",
        T::TYPE_NAME
    );
    message
}

fn decode(bytes: &[u8]) -> Decoded {
    let mut d = Decoded::default();
    let mut sequence: BTreeMap<String, u32> = BTreeMap::new();
    for m in mcap::MessageStream::new(bytes).unwrap() {
        let m = m.unwrap();
        let topic = m.channel.topic.clone();
        assert_eq!(m.channel.message_encoding, "cdr");
        assert_eq!(m.log_time, m.publish_time);
        *d.counts.entry(topic.clone()).or_default() += 1;
        if topic == topic::PLAN {
            assert_eq!(m.log_time, 0);
            d.plan = Some(exact(&m.data));
            continue;
        }
        // each channel's sequence numbers count its messages; the messages of a sample
        // come together, /odom first
        let seq = sequence.entry(topic.clone()).or_default();
        assert_eq!(m.sequence, *seq, "{topic}");
        *seq += 1;
        if topic == topic::ODOM {
            d.rows.push(Row {
                log_time: m.log_time,
                ..Row::default()
            });
        }
        let row = d.rows.last_mut().unwrap();
        assert_eq!(row.log_time, m.log_time, "{topic}");
        let v = &mut row.values;
        let stamp_ns = |h: &fractrack_ros2msg::std_msgs::Header| h.stamp.nanoseconds() as u64;
        match topic.as_str() {
            topic::ODOM => {
                let o: Odometry = exact(&m.data);
                assert_eq!(stamp_ns(&o.header), m.log_time);
                assert_eq!(
                    (&*o.header.frame_id, &*o.child_frame_id),
                    ("odom", "base_link")
                );
                d.odom.push(o);
            }
            topic::GROUND_TRUTH => {
                let o: Odometry = exact(&m.data);
                assert_eq!(stamp_ns(&o.header), m.log_time);
                v.insert("gt_x".into(), o.pose.pose.position.x);
                v.insert("gt_y".into(), o.pose.pose.position.y);
                v.insert("v".into(), o.twist.twist.linear.x);
                v.insert("eta_dot".into(), o.twist.twist.linear.y);
                v.insert("omega".into(), o.twist.twist.angular.z);
                d.truth.push(o);
            }
            topic::TF => d.tf.push(exact(&m.data)),
            topic::CMD_VEL => {
                let c: TwistStamped = exact(&m.data);
                assert_eq!(stamp_ns(&c.header), m.log_time);
                v.insert("v_ref".into(), c.twist.linear.x);
                v.insert("omega_ref".into(), c.twist.angular.z);
            }
            topic::JOINT_STATES => {
                let j: JointState = exact(&m.data);
                assert_eq!(stamp_ns(&j.header), m.log_time);
                assert_eq!(j.name, ["left_wheel_joint", "right_wheel_joint"]);
                v.insert("tau_l".into(), j.effort[0]);
                v.insert("tau_r".into(), j.effort[1]);
                v.insert("theta_dot_l".into(), j.velocity[0]);
                v.insert("theta_dot_r".into(), j.velocity[1]);
                d.joints.push(j);
            }
            topic::REFERENCE => {
                let r: PoseStamped = exact(&m.data);
                assert_eq!(stamp_ns(&r.header), m.log_time);
                assert_eq!(r.header.frame_id, "odom");
                v.insert("x_d".into(), r.pose.position.x);
                v.insert("y_d".into(), r.pose.position.y);
            }
            topic::SIGNALS => {
                let a: Float64MultiArray = exact(&m.data);
                assert_eq!(a.layout.dim.len(), a.data.len());
                if d.labels.is_empty() {
                    d.labels = a.layout.dim.iter().map(|l| l.label.clone()).collect();
                }
                for (dim, x) in a.layout.dim.iter().zip(&a.data) {
                    assert_eq!((dim.size, dim.stride), (1, 1));
                    assert!(v.insert(dim.label.clone(), *x).is_none(), "{}", dim.label);
                }
            }
            other => panic!("unexpected topic {other}"),
        }
    }
    d
}

/// Reads `dir/run.mcap` against `csv_dir/timeseries.csv`: every CSV value, bit for bit.
fn check_against_csv(
    mcap_dir: &Path,
    csv_dir: &Path,
    topics: &[&str],
    tracks_p0: bool,
    odom_is_truth: bool,
) {
    let bytes = std::fs::read(mcap_dir.join("run.mcap")).unwrap();
    let (header, rows) = read_csv(&csv_dir.join("timeseries.csv"));
    let d = decode(&bytes);
    assert_eq!(d.rows.len(), rows.len());
    let mut expected_topics: Vec<&str> = topics.to_vec();
    expected_topics.sort_unstable();
    assert_eq!(
        d.counts.keys().map(String::as_str).collect::<Vec<_>>(),
        expected_topics
    );
    for (t, n) in &d.counts {
        let want = if t == topic::PLAN { 1 } else { rows.len() };
        assert_eq!(*n, want, "{t}");
    }
    for (k, (row, csv)) in d.rows.iter().zip(&rows).enumerate() {
        for (name, x) in header.iter().zip(csv) {
            let key = match name.as_str() {
                "x" | "y" if tracks_p0 => format!("gt_{name}"),
                _ => name.clone(),
            };
            let got = *row
                .values
                .get(&key)
                .unwrap_or_else(|| panic!("row {k}: no {name} in the file"));
            assert!(same(got, *x), "row {k} {name}: mcap {got:e}, csv {x:e}");
        }
        let t = row.values["t"];
        assert_eq!(row.log_time, mcap_writer::stamp_nanoseconds(t));
        assert_eq!(row.log_time, (t * 1e9).round() as u64);
    }
    // /fractrack/signals holds no column another channel carries exactly
    for elsewhere in [
        "x_d",
        "y_d",
        "v",
        "omega",
        "eta_dot",
        "v_ref",
        "omega_ref",
        "tau_r",
        "tau_l",
        "theta_dot_r",
        "theta_dot_l",
    ] {
        assert!(!d.labels.iter().any(|l| l == elsewhere), "{elsewhere}");
    }
    assert_eq!(d.labels.iter().any(|l| l == "x"), !tracks_p0);
    assert!(d.labels.iter().any(|l| l == "phi") && d.labels[0] == "t");
    // /tf is /odom's pose; the wheel angles start at 0
    for (o, tf) in d.odom.iter().zip(&d.tf) {
        let tr = &tf.transforms[0];
        assert_eq!(
            (&*tr.header.frame_id, &*tr.child_frame_id),
            ("odom", "base_link")
        );
        assert_eq!(tr.header.stamp, o.header.stamp);
        assert_eq!(tr.transform.translation.x, o.pose.pose.position.x);
        assert_eq!(tr.transform.translation.y, o.pose.pose.position.y);
        assert_eq!(tr.transform.rotation, o.pose.pose.orientation);
    }
    assert_eq!(d.joints[0].position, [0.0, 0.0]);
    // with the true measurement (no noise in these scenarios), /odom is the ground truth
    if odom_is_truth {
        assert_eq!(d.odom, d.truth);
    }
    // the ground truth's quaternion is the heading's
    for (truth, row) in d.truth.iter().zip(&d.rows) {
        let q = truth.pose.pose.orientation;
        let phi = row.values["phi"];
        assert!((q.z - (0.5 * phi).sin()).abs() < 1e-15 && (q.w - (0.5 * phi).cos()).abs() < 1e-15);
    }
}

fn check_file_structure(bytes: &[u8], topics: &[&str], samples: usize, has_metrics: Option<&str>) {
    // header: the ros2 profile
    let first = mcap::read::LinearReader::new(bytes)
        .unwrap()
        .next()
        .unwrap()
        .unwrap();
    match first {
        mcap::records::Record::Header(h) => assert_eq!(h.profile, "ros2"),
        other => panic!("first record {other:?}"),
    }
    let summary = mcap::Summary::read(bytes).unwrap().expect("a summary");
    let stats = summary.stats.as_ref().unwrap();
    assert_eq!(stats.channel_count as usize, topics.len());
    let per_sample = topics.len() - usize::from(topics.contains(&topic::PLAN));
    assert_eq!(
        stats.message_count as usize,
        per_sample * samples + usize::from(topics.contains(&topic::PLAN))
    );
    assert!(!summary.chunk_indexes.is_empty());
    assert_eq!(stats.chunk_count as usize, summary.chunk_indexes.len());
    for c in &summary.chunk_indexes {
        assert_eq!(c.compression, "zstd");
        assert!(c.compressed_size > 0 && !c.message_index_offsets.is_empty());
    }
    // every chunk's messages read back through its index (what a seeking reader does)
    let mut indexed = 0;
    for c in &summary.chunk_indexes {
        for (_, entries) in summary.read_message_indexes(bytes, c).unwrap() {
            for e in entries {
                summary.seek_message(bytes, c, &e).unwrap();
                indexed += 1;
            }
        }
    }
    assert_eq!(indexed, stats.message_count as usize);
    // schemas: ros2msg, the full definitions
    let schemas: BTreeMap<String, (String, Vec<u8>)> = summary
        .schemas
        .values()
        .map(|s| (s.name.clone(), (s.encoding.clone(), s.data.to_vec())))
        .collect();
    for (name, schema) in [
        (Odometry::TYPE_NAME, Odometry::SCHEMA),
        (TfMessage::TYPE_NAME, TfMessage::SCHEMA),
        (JointState::TYPE_NAME, JointState::SCHEMA),
        (Float64MultiArray::TYPE_NAME, Float64MultiArray::SCHEMA),
    ] {
        let (encoding, data) = &schemas[name];
        assert_eq!(encoding, "ros2msg");
        assert_eq!(data, schema.as_bytes());
    }
    for c in summary.channels.values() {
        assert!(
            c.metadata.contains_key("offered_qos_profiles"),
            "{}",
            c.topic
        );
    }
    // the metadata record and the attachment
    assert_eq!(summary.metadata_indexes.len(), 1);
    let meta = mcap::read::metadata(bytes, &summary.metadata_indexes[0]).unwrap();
    assert_eq!(meta.name, "fractrack");
    assert!(
        meta.metadata["scenario"].contains("[trajectory]")
            || meta.metadata["scenario"].contains("[controller]")
    );
    assert_eq!(meta.metadata["version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(meta.metadata["seed"], "0");
    match has_metrics {
        Some(metrics) => {
            assert_eq!(summary.attachment_indexes.len(), 1);
            let a = mcap::read::attachment(bytes, &summary.attachment_indexes[0]).unwrap();
            assert_eq!(a.name, "metrics.json");
            assert_eq!(a.media_type, "application/json");
            assert_eq!(&*a.data, metrics.as_bytes());
        }
        None => assert!(summary.attachment_indexes.is_empty()),
    }
}

const CLOSED_TOPICS: [&str; 8] = [
    topic::ODOM,
    topic::GROUND_TRUTH,
    topic::TF,
    topic::CMD_VEL,
    topic::JOINT_STATES,
    topic::REFERENCE,
    topic::PLAN,
    topic::SIGNALS,
];

fn both(text: &str) -> (tempfile::TempDir, tempfile::TempDir) {
    let m = tempfile::tempdir().unwrap();
    let c = tempfile::tempdir().unwrap();
    run(text, TimeseriesFormat::Mcap, m.path());
    run(text, TimeseriesFormat::Csv, c.path());
    (m, c)
}

#[test]
fn a_closed_loop_run_reads_back_as_its_csv() {
    let (m, c) = both(CIRCLE);
    let bytes = std::fs::read(m.path().join("run.mcap")).unwrap();
    let metrics = std::fs::read_to_string(m.path().join("metrics.json")).unwrap();
    assert_eq!(
        metrics,
        std::fs::read_to_string(c.path().join("metrics.json")).unwrap()
    );
    // 1500 steps, every 7th and the last: 215 + 1
    check_file_structure(&bytes, &CLOSED_TOPICS, 216, Some(&metrics));
    check_against_csv(m.path(), c.path(), &CLOSED_TOPICS, true, true);
    assert!(!m.path().join("timeseries.csv").exists());
    let scenario = std::fs::read_to_string(m.path().join("scenario.toml")).unwrap();
    assert!(
        scenario.contains("timeseries_format = \"mcap\""),
        "{scenario}"
    );
    // the metadata's scenario is the filled-in file
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let meta = mcap::read::metadata(&bytes, &summary.metadata_indexes[0]).unwrap();
    assert_eq!(meta.metadata["scenario"], scenario);
}

#[test]
fn the_plan_is_the_reference_every_five_centimetres() {
    let (m, _c) = both(CIRCLE);
    let bytes = std::fs::read(m.path().join("run.mcap")).unwrap();
    let plan = decode(&bytes).plan.unwrap();
    assert_eq!(plan.header.frame_id, "odom");
    let p = &plan.poses;
    // the circle of radius 1 m at 0.5 m/s for 1.5 s: 0.75 m of arc (the chords' sum just
    // short of it): the start, the 14 multiples 0.05 … 0.70 m, the end
    assert_eq!(p.len(), 1 + 14 + 1);
    assert!(p[0].pose.position.x.abs() < 1e-15 && p[0].pose.position.y == -1.0);
    let last = p.last().unwrap();
    assert_eq!(last.header.stamp.nanoseconds(), 1_500_000_000);
    for w in p[..p.len() - 1].windows(2) {
        let (a, b) = (&w[0].pose.position, &w[1].pose.position);
        let chord = (b.x - a.x).hypot(b.y - a.y);
        // a pose at the first 1 ms sample past each multiple: at most v·dt = 0.5 mm beyond
        assert!(
            chord > PLAN_SPACING - 1e-3 && chord < PLAN_SPACING + 1e-3,
            "{chord}"
        );
    }
}

#[test]
fn centre_of_mass_tracking_puts_x_and_y_in_the_signals() {
    let (m, c) = both(COM);
    check_against_csv(m.path(), c.path(), &CLOSED_TOPICS, false, true);
    let d = decode(&std::fs::read(m.path().join("run.mcap")).unwrap());
    assert!(d.rows[0].values.contains_key("x") && d.rows[0].values.contains_key("gt_x"));
}

#[test]
fn odom_is_the_odometry_estimate_and_ground_truth_the_plant() {
    let (m, c) = both(ODOMETRY);
    check_against_csv(m.path(), c.path(), &CLOSED_TOPICS, true, false);
    let d = decode(&std::fs::read(m.path().join("run.mcap")).unwrap());
    let last = d.rows.len() - 1;
    let (o, t) = (
        &d.odom[last].pose.pose.position,
        &d.truth[last].pose.pose.position,
    );
    // dead reckoning drifts from the truth (quantised angles, slip), but stays near it
    assert!(o.x != t.x && (o.x - t.x).abs() < 0.05, "{} {}", o.x, t.x);
    // encoders do not see the lateral slip
    assert!(d.odom.iter().all(|o| o.twist.twist.linear.y == 0.0));
    assert!(d.truth.iter().any(|o| o.twist.twist.linear.y != 0.0));
}

#[test]
fn an_open_loop_run_has_no_command_reference_or_plan() {
    let (m, c) = both(OPEN);
    let topics = [
        topic::ODOM,
        topic::GROUND_TRUTH,
        topic::TF,
        topic::JOINT_STATES,
        topic::SIGNALS,
    ];
    let bytes = std::fs::read(m.path().join("run.mcap")).unwrap();
    check_file_structure(&bytes, &topics, 301, None);
    check_against_csv(m.path(), c.path(), &topics, true, true);
    assert!(!m.path().join("metrics.json").exists());
}

#[test]
fn identical_runs_write_identical_bytes() {
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    run(CIRCLE, TimeseriesFormat::Mcap, a.path());
    run(CIRCLE, TimeseriesFormat::Mcap, b.path());
    let x = std::fs::read(a.path().join("run.mcap")).unwrap();
    let y = std::fs::read(b.path().join("run.mcap")).unwrap();
    assert!(x == y, "two runs differ");
}

#[test]
fn a_run_in_another_format_removes_the_mcap_file_and_back() {
    let d = tempfile::tempdir().unwrap();
    run(OPEN, TimeseriesFormat::Mcap, d.path());
    assert!(d.path().join("run.mcap").is_file());
    run(OPEN, TimeseriesFormat::Parquet, d.path());
    assert!(!d.path().join("run.mcap").exists());
    run(OPEN, TimeseriesFormat::Mcap, d.path());
    assert!(!d.path().join("timeseries.parquet").exists());
}

#[test]
fn an_interrupted_run_leaves_no_file() {
    let d = tempfile::tempdir().unwrap();
    let mut s = Scenario::from_toml_str(CIRCLE, "test").unwrap();
    s.simulation.timeseries_format = TimeseriesFormat::Mcap;
    let built = s.build().unwrap();
    let flag = AtomicBool::new(true);
    let out = Run::of(&built)
        .into_dir(d.path())
        .cancel_on(&flag)
        .execute()
        .unwrap();
    assert!(!out.termination.is_finished());
    let left: Vec<_> = std::fs::read_dir(d.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert!(left.is_empty(), "{left:?}");
}
