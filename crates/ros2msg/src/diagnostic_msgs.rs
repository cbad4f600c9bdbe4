//! `diagnostic_msgs`: the status reports ROS 2 nodes publish on `/diagnostics` (what
//! `rqt_robot_monitor` and the diagnostic aggregator read).

use crate::std_msgs::Header;
use serde::{Deserialize, Serialize};

/// `diagnostic_msgs/msg/KeyValue`: one named value of a status, as text.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct KeyValue {
    /// the value's name
    pub key: String,
    /// the value, as text
    pub value: String,
}

/// `diagnostic_msgs/msg/DiagnosticStatus`: the state of one part of a system.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct DiagnosticStatus {
    /// [`DiagnosticStatus::OK`], [`WARN`](DiagnosticStatus::WARN),
    /// [`ERROR`](DiagnosticStatus::ERROR) or [`STALE`](DiagnosticStatus::STALE)
    pub level: u8,
    /// what the status is of (`fractrack node: mpc tracker`)
    pub name: String,
    /// what happened, in words
    pub message: String,
    /// the hardware it is about (empty: none)
    pub hardware_id: String,
    /// the values that go with it
    pub values: Vec<KeyValue>,
}

impl DiagnosticStatus {
    /// The `.msg` file's constant `OK`.
    pub const OK: u8 = 0;
    /// The `.msg` file's constant `WARN`.
    pub const WARN: u8 = 1;
    /// The `.msg` file's constant `ERROR`.
    pub const ERROR: u8 = 2;
    /// The `.msg` file's constant `STALE`.
    pub const STALE: u8 = 3;

    /// The value of `key`, if the status has it (the first one).
    pub fn value(&self, key: &str) -> Option<&str> {
        self.values
            .iter()
            .find(|kv| kv.key == key)
            .map(|kv| kv.value.as_str())
    }
}

/// `diagnostic_msgs/msg/DiagnosticArray`: the statuses a node reports at one time.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct DiagnosticArray {
    /// the time of the report (the frame is unused)
    pub header: Header,
    /// the statuses
    pub status: Vec<DiagnosticStatus>,
}

crate::message!(KeyValue, "diagnostic_msgs", "KeyValue", def_key_value!());
crate::message!(
    DiagnosticStatus,
    "diagnostic_msgs",
    "DiagnosticStatus",
    concat!(
        def_diagnostic_status!(),
        dependency!("diagnostic_msgs/KeyValue", def_key_value!())
    )
);
crate::message!(
    DiagnosticArray,
    "diagnostic_msgs",
    "DiagnosticArray",
    concat!(
        def_diagnostic_array!(),
        deps_header!(),
        dependency!("diagnostic_msgs/DiagnosticStatus", def_diagnostic_status!()),
        dependency!("diagnostic_msgs/KeyValue", def_key_value!())
    )
);
