#!/usr/bin/env python3
"""Writes a ROS1 bag with Debian's python3-rosbag from a sequence folder, for the import test.

The images come as PNM files (<pnm>/<camN>/<ns>.ppm|pgm, written by the test from the
sequence's PNGs) because the system interpreter has no image library. Each camera goes out in
another form than `vti export-bag` writes, and on topics of its own:
  cam0 sensor_msgs/Image rgb8           /rig/left/image_rect
  cam1 sensor_msgs/CompressedImage png  /rig/right/image_rect/compressed (PNG encoded here, zlib)
  cam2 sensor_msgs/Image mono16 LE      /thermal/left/image_raw
  cam3 sensor_msgs/Image mono16 BE      /thermal/right/image_raw
  imu0 sensor_msgs/Imu                  /imu/data
  mav0/lidar_gt/data.tum as nav_msgs/Odometry on /gt/odom
"""
import argparse
import array
import os
import struct
import sys
import zlib

import genpy
import rosbag
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CompressedImage, Image, Imu

TOPICS = {
    "cam0": "/rig/left/image_rect",
    "cam1": "/rig/right/image_rect/compressed",
    "cam2": "/thermal/left/image_raw",
    "cam3": "/thermal/right/image_raw",
    "imu0": "/imu/data",
    "groundtruth": "/gt/odom",
}


def ros_time(ns):
    return genpy.Time(ns // 1000000000, ns % 1000000000)


def read_pnm(path):
    """(width, height, maxval, pixel bytes) of a binary P5/P6 file."""
    with open(path, "rb") as f:
        data = f.read()
    tokens, i = [], 0
    while len(tokens) < 4:
        while data[i:i + 1].isspace():
            i += 1
        if data[i:i + 1] == b"#":
            i = data.index(b"\n", i) + 1
            continue
        j = i
        while not data[j:j + 1].isspace():
            j += 1
        tokens.append(data[i:j])
        i = j
    if tokens[0] not in (b"P5", b"P6"):
        sys.exit("%s: not a binary PNM file" % path)
    return int(tokens[1]), int(tokens[2]), int(tokens[3]), data[i + 1:]


def png_rgb8(width, height, rgb):
    """A minimal PNG (colour type 2, filter 0 on every row)."""
    rows = b"".join(b"\x00" + rgb[y * width * 3:(y + 1) * width * 3] for y in range(height))

    def chunk(kind, payload):
        return (struct.pack(">I", len(payload)) + kind + payload +
                struct.pack(">I", zlib.crc32(kind + payload) & 0xFFFFFFFF))

    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(rows, 6)) + chunk(b"IEND", b"")


def stamps(csv_path):
    out = []
    with open(csv_path) as f:
        for line in f:
            if line.strip() and not line.startswith("#"):
                out.append(int(line.split(",")[0]))
    return out


def camera_message(label, ns, pnm_path):
    width, height, maxval, pixels = read_pnm(pnm_path)
    header_stamp = ros_time(ns)
    if label == "cam1":
        msg = CompressedImage(format="png", data=png_rgb8(width, height, pixels))
    else:
        msg = Image(height=height, width=width)
        if label == "cam0":
            msg.encoding, msg.step, msg.data = "rgb8", 3 * width, pixels
        elif label == "cam2":
            counts = array.array("H")
            counts.frombytes(pixels)  # PNM holds big-endian samples
            if sys.byteorder == "little":
                counts.byteswap()
            msg.encoding, msg.step, msg.is_bigendian, msg.data = "mono16", 2 * width, 0, counts.tobytes()
        else:
            msg.encoding, msg.step, msg.is_bigendian, msg.data = "mono16", 2 * width, 1, pixels
        assert maxval in (255, 65535)
    msg.header.stamp = header_stamp
    msg.header.frame_id = label
    return msg


def tum_ns(text):
    whole, _, frac = text.partition(".")
    return int(whole) * 1000000000 + int((frac + "000000000")[:9])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sequence", required=True)
    ap.add_argument("--pnm", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    mav0 = os.path.join(a.sequence, "mav0")
    with rosbag.Bag(a.out, "w") as bag:
        for label in ("cam0", "cam1", "cam2", "cam3"):
            ext = "ppm" if label in ("cam0", "cam1") else "pgm"
            for ns in stamps(os.path.join(mav0, label, "data.csv")):
                msg = camera_message(label, ns, os.path.join(a.pnm, label, "%d.%s" % (ns, ext)))
                bag.write(TOPICS[label], msg, t=ros_time(ns))
        with open(os.path.join(mav0, "imu0", "data.csv")) as f:
            for line in f:
                if not line.strip() or line.startswith("#"):
                    continue
                v = line.strip().split(",")
                msg = Imu()
                msg.header.stamp = ros_time(int(v[0]))
                msg.header.frame_id = "imu0"
                msg.orientation_covariance[0] = -1.0
                msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z = map(float, v[1:4])
                msg.linear_acceleration.x, msg.linear_acceleration.y, msg.linear_acceleration.z = map(float, v[4:7])
                bag.write(TOPICS["imu0"], msg, t=msg.header.stamp)
        with open(os.path.join(mav0, "lidar_gt", "data.tum")) as f:
            for line in f:
                if not line.strip() or line.startswith("#"):
                    continue
                v = line.split()
                msg = Odometry()
                msg.header.stamp = ros_time(tum_ns(v[0]))
                msg.header.frame_id = "world"
                msg.child_frame_id = "imu0"
                p, q = msg.pose.pose.position, msg.pose.pose.orientation
                p.x, p.y, p.z = map(float, v[1:4])
                q.x, q.y, q.z, q.w = map(float, v[4:8])
                bag.write(TOPICS["groundtruth"], msg, t=msg.header.stamp)


if __name__ == "__main__":
    main()
