#!/usr/bin/env python3
"""Golden CDR bytes and ros2msg schemas of the ROS 2 messages of `fractrack-ros2msg`.

The reference is `rosbags` (its typestore of ROS 2 Jazzy): `serialize_cdr` gives the CDR
bytes (little endian, with the 4-byte encapsulation header) and `generate_msgdef` the schema
text rosbags writes into an MCAP bag. For each message the fixture holds the value as JSON
(field names as in the .msg file, numbers dyadic so that JSON carries them exactly), the
bytes as hex and the schema.

    python3 -m venv /tmp/venv && /tmp/venv/bin/pip install rosbags==0.11.9
    /tmp/venv/bin/python tools/ros2msg_golden.py > crates/ros2msg/tests/fixtures/golden.json
"""

import json
import sys

from rosbags.typesys import Stores, get_typestore

TS = get_typestore(Stores.ROS2_JAZZY)


def m(typename, **fields):
    return TS.types[typename](**fields)


def time(sec, nanosec):
    return m('builtin_interfaces/msg/Time', sec=sec, nanosec=nanosec)


def header(sec, nanosec, frame):
    return m('std_msgs/msg/Header', stamp=time(sec, nanosec), frame_id=frame)


def point(x, y, z):
    return m('geometry_msgs/msg/Point', x=x, y=y, z=z)


def vector3(x, y, z):
    return m('geometry_msgs/msg/Vector3', x=x, y=y, z=z)


def quaternion(x, y, z, w):
    return m('geometry_msgs/msg/Quaternion', x=x, y=y, z=z, w=w)


def pose(k):
    return m('geometry_msgs/msg/Pose', position=point(k, -k / 2, 0.0),
             orientation=quaternion(0.0, 0.0, 0.375, -0.875))


def twist(k):
    return m('geometry_msgs/msg/Twist', linear=vector3(k, 0.125, 0.0),
             angular=vector3(0.0, 0.0, -k))


def covariance(k):
    import numpy as np
    return np.array([k * i / 64 for i in range(36)], dtype=np.float64)


def pose_stamped(k, frame):
    return m('geometry_msgs/msg/PoseStamped', header=header(k, 5, frame), pose=pose(k / 4))


def transform():
    return m('geometry_msgs/msg/Transform', translation=vector3(1.5, -2.25, 0.0),
             rotation=quaternion(0.0, 0.0, 0.5, 0.75))


def transform_stamped(frame, child):
    return m('geometry_msgs/msg/TransformStamped', header=header(3, 999_999_999, frame),
             child_frame_id=child, transform=transform())


def dim(label, size, stride):
    return m('std_msgs/msg/MultiArrayDimension', label=label, size=size, stride=stride)


def layout():
    return m('std_msgs/msg/MultiArrayLayout', dim=[dim('phi', 1, 1), dim('tau_r', 1, 1)],
             data_offset=0)


def f64s(*v):
    import numpy as np
    return np.array(v, dtype=np.float64)


def key_value(key, value):
    return m('diagnostic_msgs/msg/KeyValue', key=key, value=value)


def status(level):
    return m('diagnostic_msgs/msg/DiagnosticStatus', level=level, name='fractrack node: mpc',
             message='the tracker failed', hardware_id='',
             values=[key_value('t', '0.25'), key_value('status', 'MaxIterations')][:level])


MESSAGES = {
    'builtin_interfaces/msg/Time': time(12, 566_000_000),
    'std_msgs/msg/Header': header(1, 2, 'odom'),
    'std_msgs/msg/MultiArrayDimension': dim('x_d', 1, 1),
    'std_msgs/msg/MultiArrayLayout': layout(),
    'std_msgs/msg/Float64MultiArray': m('std_msgs/msg/Float64MultiArray', layout=layout(),
                                        data=f64s(0.75, -0.5, 1.0e300)),
    'geometry_msgs/msg/Point': point(1.0, -2.5, 0.0),
    'geometry_msgs/msg/Vector3': vector3(0.25, 0.0, -8.0),
    'geometry_msgs/msg/Quaternion': quaternion(0.0, 0.0, 0.5, 0.875),
    'geometry_msgs/msg/Pose': pose(1.25),
    'geometry_msgs/msg/PoseWithCovariance': m('geometry_msgs/msg/PoseWithCovariance',
                                              pose=pose(2.0), covariance=covariance(1.0)),
    'geometry_msgs/msg/Twist': twist(0.5),
    'geometry_msgs/msg/TwistWithCovariance': m('geometry_msgs/msg/TwistWithCovariance',
                                               twist=twist(0.25), covariance=covariance(-2.0)),
    'geometry_msgs/msg/TwistStamped': m('geometry_msgs/msg/TwistStamped',
                                        header=header(0, 1_000_000, 'base_link'),
                                        twist=twist(0.75)),
    'geometry_msgs/msg/PoseStamped': pose_stamped(7, 'odom'),
    'geometry_msgs/msg/Transform': transform(),
    'geometry_msgs/msg/TransformStamped': transform_stamped('odom', 'base_link'),
    'nav_msgs/msg/Odometry': m('nav_msgs/msg/Odometry', header=header(4, 1000, 'odom'),
                               child_frame_id='base_link',
                               pose=m('geometry_msgs/msg/PoseWithCovariance', pose=pose(3.0),
                                      covariance=covariance(0.5)),
                               twist=m('geometry_msgs/msg/TwistWithCovariance',
                                       twist=twist(1.5), covariance=covariance(0.0))),
    'nav_msgs/msg/Path': m('nav_msgs/msg/Path', header=header(0, 0, 'odom'),
                           poses=[pose_stamped(1, 'odom'), pose_stamped(2, 'map_x')]),
    'tf2_msgs/msg/TFMessage': m('tf2_msgs/msg/TFMessage',
                                transforms=[transform_stamped('odom', 'base_link'),
                                            transform_stamped('a', 'bc')]),
    'sensor_msgs/msg/JointState': m('sensor_msgs/msg/JointState', header=header(2, 3, ''),
                                    name=['left_wheel_joint', 'right_wheel_joint'],
                                    position=f64s(0.5, -0.25), velocity=f64s(4.0, 3.5),
                                    effort=f64s()),
    'rosgraph_msgs/msg/Clock': m('rosgraph_msgs/msg/Clock', clock=time(1, 500_000_000)),
    'diagnostic_msgs/msg/KeyValue': key_value('t', '0.25'),
    'diagnostic_msgs/msg/DiagnosticStatus': status(1),
    'diagnostic_msgs/msg/DiagnosticArray': m('diagnostic_msgs/msg/DiagnosticArray',
                                             header=header(3, 250_000_000, ''),
                                             status=[status(2), status(0)]),
}


def plain(value):
    """The message as JSON-ready data: dataclass fields in order, arrays as lists."""
    import numpy as np
    if isinstance(value, np.ndarray):
        return [float(x) for x in value]
    if isinstance(value, list):
        return [plain(v) for v in value]
    if hasattr(value, '__dataclass_fields__'):
        # the fields only, not the .msg file's constants (upper case: `byte ERROR=2`)
        return {k: plain(getattr(value, k)) for k in value.__dataclass_fields__
                if k != '__msgtype__' and not k.isupper()}
    if isinstance(value, float):
        return value
    return value


def main():
    out = {}
    for typename, msg in MESSAGES.items():
        schema, _ = TS.generate_msgdef(typename, ros_version=2)
        out[typename] = {
            'value': plain(msg),
            'cdr_hex': bytes(TS.serialize_cdr(msg, typename)).hex(),
            'schema': schema,
        }
    json.dump(out, sys.stdout, indent=1, sort_keys=True)
    sys.stdout.write('\n')


if __name__ == '__main__':
    main()
