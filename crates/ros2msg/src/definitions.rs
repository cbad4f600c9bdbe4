//! The `.msg` definitions of the messages, each written once, and the rule that joins a
//! message's definition with those of the types it uses into its `ros2msg` schema.
//!
//! A schema is the message's own definition, then for every type it uses (depth first, in
//! the order of the fields, each type once) a line of 80 `=`, a line `MSG: pkg/Type` and that
//! type's definition. It is what rosbag2 (through `rosbags` too) stores as an MCAP schema of
//! encoding `ros2msg` and what Foxglove, PlotJuggler and `mcap-ros2-support` parse. The
//! definitions are the field lines without the comments of the `.msg` files (as `rosbags`
//! writes them): the comments carry no information a reader uses.

/// The separator line before each dependency of a schema, and its `MSG: ` prefix.
macro_rules! dependency {
    ($name:literal, $definition:expr) => {
        concat!(
            "================================================================================\nMSG: ",
            $name,
            "\n",
            $definition
        )
    };
}

macro_rules! def_time {
    () => {
        "int32 sec\nuint32 nanosec\n"
    };
}
macro_rules! def_header {
    () => {
        "builtin_interfaces/Time stamp\nstring frame_id\n"
    };
}
macro_rules! def_xyz {
    () => {
        "float64 x\nfloat64 y\nfloat64 z\n"
    };
}
macro_rules! def_quaternion {
    () => {
        "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n"
    };
}
macro_rules! def_pose {
    () => {
        "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n"
    };
}
macro_rules! def_pose_with_covariance {
    () => {
        "geometry_msgs/Pose pose\nfloat64[36] covariance\n"
    };
}
macro_rules! def_twist {
    () => {
        "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n"
    };
}
macro_rules! def_twist_with_covariance {
    () => {
        "geometry_msgs/Twist twist\nfloat64[36] covariance\n"
    };
}
macro_rules! def_twist_stamped {
    () => {
        "std_msgs/Header header\ngeometry_msgs/Twist twist\n"
    };
}
macro_rules! def_pose_stamped {
    () => {
        "std_msgs/Header header\ngeometry_msgs/Pose pose\n"
    };
}
macro_rules! def_transform {
    () => {
        "geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n"
    };
}
macro_rules! def_transform_stamped {
    () => {
        "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n"
    };
}
macro_rules! def_odometry {
    () => {
        "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\ngeometry_msgs/TwistWithCovariance twist\n"
    };
}
macro_rules! def_path {
    () => {
        "std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n"
    };
}
macro_rules! def_tf_message {
    () => {
        "geometry_msgs/TransformStamped[] transforms\n"
    };
}
macro_rules! def_joint_state {
    () => {
        "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort\n"
    };
}
macro_rules! def_multi_array_dimension {
    () => {
        "string label\nuint32 size\nuint32 stride\n"
    };
}
macro_rules! def_multi_array_layout {
    () => {
        "std_msgs/MultiArrayDimension[] dim\nuint32 data_offset\n"
    };
}
macro_rules! def_float64_multi_array {
    () => {
        "std_msgs/MultiArrayLayout layout\nfloat64[] data\n"
    };
}
macro_rules! def_clock {
    () => {
        "builtin_interfaces/Time clock\n"
    };
}

macro_rules! def_key_value {
    () => {
        "string key\nstring value\n"
    };
}
macro_rules! def_diagnostic_status {
    () => {
        "byte OK=0\nbyte WARN=1\nbyte ERROR=2\nbyte STALE=3\nbyte level\nstring name\nstring message\nstring hardware_id\ndiagnostic_msgs/KeyValue[] values\n"
    };
}
macro_rules! def_diagnostic_array {
    () => {
        "std_msgs/Header header\ndiagnostic_msgs/DiagnosticStatus[] status\n"
    };
}

// The dependency chains that several schemas share, written once.
macro_rules! deps_header {
    () => {
        concat!(
            dependency!("std_msgs/Header", def_header!()),
            dependency!("builtin_interfaces/Time", def_time!())
        )
    };
}
macro_rules! deps_pose {
    () => {
        concat!(
            dependency!("geometry_msgs/Pose", def_pose!()),
            dependency!("geometry_msgs/Point", def_xyz!()),
            dependency!("geometry_msgs/Quaternion", def_quaternion!())
        )
    };
}
macro_rules! deps_twist {
    () => {
        concat!(
            dependency!("geometry_msgs/Twist", def_twist!()),
            dependency!("geometry_msgs/Vector3", def_xyz!())
        )
    };
}
