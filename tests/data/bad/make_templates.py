#!/usr/bin/env python3
"""Writes the two valid dataset skeletons under template/ that the bad-input
corpus breaks one file at a time (tests/robustness/test_bad_inputs.cpp).
Run once; the output is committed. Standard library only.

template/kitti/2011_09_30/...             a synced KITTI raw drive, 30 frames at 10 Hz,
                                          car driving east at 10 m/s, 1226x370 images
template/euroc/seq/mav0/...               a EuRoC sequence, 40 frames at 20 Hz, 200 Hz IMU
                                          and ground truth, body moving along x at 1 m/s
"""
import math
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def write(path, text, mode="w"):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, mode) as f:
        f.write(text)


def png(width, height, grey=128):
    """A constant 8-bit grey PNG (valid, tiny once compressed)."""
    def chunk(kind, data):
        c = kind + data
        return struct.pack(">I", len(data)) + c + struct.pack(">I", zlib.crc32(c) & 0xFFFFFFFF)
    raw = b"".join(b"\x00" + bytes([grey]) * width for _ in range(height))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


# ---- KITTI raw (2011_09_30 calibration, reduced to the keys the reader needs)
CALIB_IMU_TO_VELO = """calib_time: 25-May-2012 16:47:16
R: 9.999976e-01 7.553071e-04 -2.035826e-03 -7.854027e-04 9.998898e-01 -1.482298e-02 2.024406e-03 1.482454e-02 9.998881e-01
T: -8.086759e-01 3.195559e-01 -7.997231e-01
"""
CALIB_VELO_TO_CAM = """calib_time: 15-Mar-2012 11:37:16
R: 7.027555e-03 -9.999753e-01 2.599616e-05 -2.254837e-03 -4.184312e-05 -9.999975e-01 9.999728e-01 7.027479e-03 -2.255075e-03
T: -7.137748e-03 -7.482656e-02 -3.336324e-01
"""
CALIB_CAM_TO_CAM = """calib_time: 09-Jan-2012 14:00:15
S_rect_00: 1.226000e+03 3.700000e+02
R_rect_00: 9.999280e-01 8.085985e-03 -8.866797e-03 -8.123205e-03 9.999583e-01 -4.169750e-03 8.832711e-03 4.241477e-03 9.999520e-01
P_rect_00: 7.070912e+02 0.000000e+00 6.018873e+02 0.000000e+00 0.000000e+00 7.070912e+02 1.831104e+02 0.000000e+00 0.000000e+00 0.000000e+00 1.000000e+00 0.000000e+00
S_rect_02: 1.226000e+03 3.700000e+02
P_rect_02: 7.070912e+02 0.000000e+00 6.018873e+02 4.688783e+01 0.000000e+00 7.070912e+02 1.831104e+02 1.178601e-01 0.000000e+00 0.000000e+00 1.000000e+00 6.203223e-03
"""
KITTI_FRAMES = 30


def oxts_line(k):
    lat, speed, dt = 49.0, 10.0, 0.1
    lon = 8.4 + speed * dt * k / (6378137.0 * math.cos(math.radians(lat)) * math.pi / 180.0)
    fields = [lat, lon, 112.5, 0.0, 0.0, 0.0, 0.0, speed, 0.0, 0.0, 0.0,  # lat lon alt rpy vn ve vf vl vu
              0.0, 0.0, 9.81, 0.0, 0.0, 9.81, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,  # ax ay az af al au wx wy wz wf wl wu
              0.05, 0.02, 4, 10, 4, 4, 0]  # pos_accuracy vel_accuracy navstat numsats posmode velmode orimode
    return " ".join("%.14f" % v if i < 2 else ("%d" % v if i >= 25 else "%.6f" % v) for i, v in enumerate(fields))


def kitti_stamp(k, offset_ns=0):
    ns = 100000000 * k + 123456789 + offset_ns
    s, frac = divmod(ns, 1000000000)
    return "2011-09-30 12:%02d:%02d.%09d" % (s // 60, s % 60, frac)


def kitti():
    date = os.path.join(HERE, "template", "kitti", "2011_09_30")
    write(os.path.join(date, "calib_imu_to_velo.txt"), CALIB_IMU_TO_VELO)
    write(os.path.join(date, "calib_velo_to_cam.txt"), CALIB_VELO_TO_CAM)
    write(os.path.join(date, "calib_cam_to_cam.txt"), CALIB_CAM_TO_CAM)
    drive = os.path.join(date, "2011_09_30_drive_0001_sync")
    write(os.path.join(drive, "oxts", "timestamps.txt"), "".join(kitti_stamp(k) + "\n" for k in range(KITTI_FRAMES)))
    write(os.path.join(drive, "image_00", "timestamps.txt"),
          "".join(kitti_stamp(k, 2000000) + "\n" for k in range(KITTI_FRAMES)))
    image = png(1226, 370)
    for k in range(KITTI_FRAMES):
        write(os.path.join(drive, "oxts", "data", "%010d.txt" % k), oxts_line(k) + "\n")
        write(os.path.join(drive, "image_00", "data", "%010d.png" % k), image, "wb")


# ---- EuRoC
T0 = 1403636580000000000
EUROC_FRAMES = 40


def matrix_yaml(rows):
    data = ", ".join("%.16g" % v for row in rows for v in row)
    return "T_BS:\n  cols: 4\n  rows: 4\n  data: [%s]\n" % data


def euroc():
    mav0 = os.path.join(HERE, "template", "euroc", "seq", "mav0")
    # Camera looking along body x: camera z = body x, camera x = -body y, camera y = -body z.
    cam_T = [[0, 0, 1, 0.05], [-1, 0, 0, 0.0], [0, -1, 0, 0.0], [0, 0, 0, 1]]
    imu_T = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
    write(os.path.join(mav0, "cam0", "sensor.yaml"),
          "%YAML:1.0\nsensor_type: camera\ncomment: fcvio bad-input template\n" + matrix_yaml(cam_T) +
          "rate_hz: 20\nresolution: [752, 480]\ncamera_model: pinhole\n"
          "intrinsics: [458.654, 457.296, 367.215, 248.375] #fu, fv, cu, cv\n"
          "distortion_model: radial-tangential\n"
          "distortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n")
    write(os.path.join(mav0, "imu0", "sensor.yaml"),
          "%YAML:1.0\nsensor_type: imu\ncomment: fcvio bad-input template\n" + matrix_yaml(imu_T) + "rate_hz: 200\n")
    image = png(752, 480)
    cam = "#timestamp [ns],filename\n"
    for k in range(EUROC_FRAMES):
        t = T0 + k * 50000000
        cam += "%d,%d.png\n" % (t, t)
        write(os.path.join(mav0, "cam0", "data", "%d.png" % t), image, "wb")
    write(os.path.join(mav0, "cam0", "data.csv"), cam)
    imu = ("#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
           "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n")
    gt = ("#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_R_w [], q_RS_R_x [], q_RS_R_y [], "
          "q_RS_R_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], "
          "b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], "
          "b_a_RS_S_z [m s^-2]\n")
    for k in range(-20, EUROC_FRAMES * 10 + 20):  # IMU and ground truth cover every frame
        t = T0 + k * 5000000
        imu += "%d,0,0,0,0,0,9.81\n" % t
        gt += "%d,%.6f,0,1.5,1,0,0,0,1,0,0,0,0,0,0,0,0\n" % (t, 1.0 * k * 0.005)
    write(os.path.join(mav0, "imu0", "data.csv"), imu)
    write(os.path.join(mav0, "state_groundtruth_estimate0", "data.csv"), gt)


if __name__ == "__main__":
    kitti()
    euroc()
