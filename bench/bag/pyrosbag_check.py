#!/usr/bin/python3
# Usage: /usr/bin/python3 bench/bag/pyrosbag_check.py FLIGHT.bag  (Debian: python3-rosbag python3-sensor-msgs
# python3-geometry-msgs; not needed by the build or the tests).
# Cross-check of georeg's bag writer with the ROS project's own Python reader (python3-rosbag).
import rosbag, struct, sys
b = rosbag.Bag(sys.argv[1])
info = b.get_type_and_topic_info()
for t, v in sorted(info.topics.items()): print(t, v.msg_type, v.message_count, round(v.frequency or 0, 1))
for topic, msg, t in b.read_messages(topics=['/os_cloud_node/points']):
    x, y, z = struct.unpack_from('<fff', msg.data, 0); tt, = struct.unpack_from('<I', msg.data, 20); ring, = struct.unpack_from('<H', msg.data, 26)
    print(topic, 'stamp', msg.header.stamp.to_sec(), 'bag time', t.to_sec(), 'width', msg.width, 'step', msg.point_step, [f.name for f in msg.fields])
    print('  first point', x, y, z, 't', tt, 'ns ring', ring)
    break
for topic, msg, t in b.read_messages(topics=['/dji_sdk/gps_position']):
    print(topic, repr(msg.latitude), repr(msg.longitude), repr(msg.altitude), 'status', msg.status.status, 'cov type', msg.position_covariance_type, repr(msg.position_covariance[0])); break
for topic, msg, t in b.read_messages(topics=['/dji_sdk/imu']):
    print(topic, msg.header.stamp.to_sec(), repr(msg.angular_velocity.x), repr(msg.linear_acceleration.z), 'orientation_covariance[0]', msg.orientation_covariance[0]); break
for topic, msg, t in b.read_messages(topics=['/dji_sdk/attitude']):
    print(topic, msg.header.stamp.to_sec(), repr(msg.quaternion.w)); break
