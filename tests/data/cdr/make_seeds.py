#!/usr/bin/env python3
# Writes the CDR payloads of this folder: one per message type vantage decodes, little- and
# big-endian, encoded here independently of vantage's own test writer (tests/support/). They seed
# the CDR fuzzer (scripts/fuzz.sh) and tests/io/rosbag_test.cc decodes them.
#   python3 tests/data/cdr/make_seeds.py   (writes into the folder it is in)
import os
import struct


class Cdr:
    def __init__(self, little):
        self.little = little
        self.b = bytearray([0, 1 if little else 0, 0, 0])  # CDR_LE / CDR_BE, options 0

    def put(self, fmt, value):
        size = struct.calcsize(fmt)
        while (len(self.b) - 4) % size:  # alignment counts from after the 4-byte header
            self.b.append(0)
        self.b += struct.pack(("<" if self.little else ">") + fmt, value)

    def string(self, text):
        data = text.encode() + b"\0"
        self.put("I", len(data))
        self.b += data

    def sequence(self, data):
        self.put("I", len(data))
        self.b += data

    def header(self, sec, nanosec, frame_id):
        self.put("i", sec)
        self.put("I", nanosec)
        self.string(frame_id)


def image(little, width, height, encoding, bpp):
    c = Cdr(little)
    c.header(1700000000, 5, "camera")
    c.put("I", height)
    c.put("I", width)
    c.string(encoding)
    c.b.append(0)  # is_bigendian
    c.put("I", width * bpp)
    c.sequence(bytes(range(width * height * bpp)))
    return c.b


def camera_info(little):
    c = Cdr(little)
    c.header(1700000000, 6, "camera")
    c.put("I", 480)
    c.put("I", 640)
    c.string("plumb_bob")
    c.put("I", 5)
    for v in [-0.25, 0.08, 0.001, -0.0005, 0.0]:
        c.put("d", v)
    k = [600, 0, 319.5, 0, 600, 239.5, 0, 0, 1]
    r = [1, 0, 0, 0, 1, 0, 0, 0, 1]
    p = [600, 0, 319.5, 0, 0, 600, 239.5, 0, 0, 0, 1, 0]
    for v in k + r + p:
        c.put("d", v)
    for v in [0, 0, 0, 0, 0, 0]:  # binning_x, binning_y, roi x_offset, y_offset, height, width
        c.put("I", v)
    c.b.append(0)  # roi.do_rectify
    return c.b


def compressed_image(little):
    c = Cdr(little)
    c.header(1700000000, 7, "camera")
    c.string("jpeg")
    c.sequence(b"\xff\xd8\xff\xe0")
    return c.b


def string(little):
    c = Cdr(little)
    c.string("Hello, world! 0")
    return c.b


def pose(c, xyz, quaternion):  # geometry_msgs Pose / Transform: 3 then 4 doubles (x y z w)
    for v in list(xyz) + list(quaternion):
        c.put("d", v)


def odometry(little):
    c = Cdr(little)
    c.header(1700000000, 8, "odom")
    c.string("base_link")
    pose(c, (1.5, -2.0, 0.1), (0.0, 0.0, 0.6, 0.8))  # pose.pose: yaw 2 atan2(0.6, 0.8)
    for i in range(36):  # pose.covariance
        c.put("d", 0.01 * i)
    for v in range(6):  # twist.twist: linear, angular
        c.put("d", float(v))
    for i in range(36):  # twist.covariance
        c.put("d", 0.0)
    return c.b


def tf_message(little):
    c = Cdr(little)
    c.put("I", 2)  # transforms: sequence<TransformStamped>
    c.header(1700000001, 9, "odom")
    c.string("base_link")
    pose(c, (0.5, 0.25, 0.0), (0.0, 0.0, 0.0, 1.0))
    c.header(1700000001, 9, "base_link")
    c.string("camera_optical_frame")
    pose(c, (0.2, 0.0, 0.3), (-0.5, 0.5, -0.5, 0.5))
    return c.b


here = os.path.dirname(os.path.abspath(__file__))
files = {
    "image_mono8_le.cdr": image(True, 4, 3, "mono8", 1),
    "image_rgb8_be.cdr": image(False, 2, 2, "rgb8", 3),
    "image_mono16_le.cdr": image(True, 3, 2, "mono16", 2),
    "camera_info_le.cdr": camera_info(True),
    "camera_info_be.cdr": camera_info(False),
    "compressed_image_le.cdr": compressed_image(True),
    "string_le.cdr": string(True),
    "odometry_le.cdr": odometry(True),
    "odometry_be.cdr": odometry(False),
    "tf_message_le.cdr": tf_message(True),
}
for name, data in files.items():
    with open(os.path.join(here, name), "wb") as f:
        f.write(data)
