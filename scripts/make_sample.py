#!/usr/bin/env python3
"""Writes assets/sample/: a small synthetic room (line map), a camera and a camera path.

The sample is ours (not EuRoC data): a 6 x 5 x 3 m room with a door, a window, a table and a
shelf, a Kalibr-style camera and a 10 s walk around the table, body in map. Deterministic.
"""
import math
import os

out = os.path.join(os.path.dirname(__file__), "..", "assets", "sample")
os.makedirs(out, exist_ok=True)

segs = []
def box(x0, y0, z0, x1, y1, z1):
    c = [(x, y, z) for x in (x0, x1) for y in (y0, y1) for z in (z0, z1)]
    for i in range(8):
        for j in range(i + 1, 8):
            d = sum(a != b for a, b in zip(c[i], c[j]))
            if d == 1:
                segs.append(c[i] + c[j])

def rect_on_wall_y(y, x0, x1, z0, z1):
    segs.extend([(x0, y, z0, x1, y, z0), (x1, y, z0, x1, y, z1), (x1, y, z1, x0, y, z1), (x0, y, z1, x0, y, z0)])

def rect_on_wall_x(x, y0, y1, z0, z1):
    segs.extend([(x, y0, z0, x, y1, z0), (x, y1, z0, x, y1, z1), (x, y1, z1, x, y0, z1), (x, y0, z1, x, y0, z0)])

box(-3.0, -2.5, 0.0, 3.0, 2.5, 3.0)            # the room
rect_on_wall_y(2.5, -1.8, -0.9, 0.0, 2.1)       # door
rect_on_wall_y(-2.5, -1.0, 1.2, 1.0, 2.2)       # window
rect_on_wall_x(3.0, -1.5, 1.5, 0.9, 2.0)        # whiteboard
box(-0.8, -0.5, 0.0, 0.8, 0.5, 0.75)            # table
box(-2.9, 0.5, 0.0, -2.5, 2.0, 1.8)             # shelf
for z in (0.6, 1.2):                            # shelf boards
    segs.append((-2.5, 0.5, z, -2.5, 2.0, z))

with open(os.path.join(out, "room_lines.txt"), "w") as f:
    for s in segs:
        f.write(" ".join("%.4f" % v for v in s) + "\n")

# Camera looking at the table from a circle of radius 2 m, 1.5 m high, 20 Hz for 10 s.
# Body = camera rotated into a body frame x forward, y left, z up (body_from_cam below).
def quat_from_matrix(m):
    tr = m[0][0] + m[1][1] + m[2][2]
    if tr > 0:
        s = math.sqrt(tr + 1.0) * 2
        return ((m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s, 0.25 * s)
    i = max(range(3), key=lambda k: m[k][k])
    j, k = (i + 1) % 3, (i + 2) % 3
    s = math.sqrt(1.0 + m[i][i] - m[j][j] - m[k][k]) * 2
    q = [0, 0, 0, 0]
    q[i] = 0.25 * s
    q[j] = (m[j][i] + m[i][j]) / s
    q[k] = (m[k][i] + m[i][k]) / s
    q[3] = (m[k][j] - m[j][k]) / s
    return tuple(q)

with open(os.path.join(out, "trajectory.tum"), "w") as f:
    f.write("# body in map: timestamp(s) tx ty tz qx qy qz qw\n")
    for i in range(200):
        t = i * 0.05
        a = 2 * math.pi * t / 10.0
        p = (2.0 * math.cos(a), 2.0 * math.sin(a), 1.5)
        fwd = [-p[0], -p[1], 0.75 - p[2]]
        n = math.sqrt(sum(v * v for v in fwd)); fwd = [v / n for v in fwd]
        left = [-fwd[1], fwd[0], 0.0]
        n = math.sqrt(sum(v * v for v in left)); left = [v / n for v in left]
        up = [fwd[1] * left[2] - fwd[2] * left[1], fwd[2] * left[0] - fwd[0] * left[2], fwd[0] * left[1] - fwd[1] * left[0]]
        m = [[fwd[r], left[r], up[r]] for r in range(3)]  # map_from_body columns
        q = quat_from_matrix(m)
        f.write("%.3f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n" % ((t,) + p + q))

with open(os.path.join(out, "camera.yaml"), "w") as f:
    f.write("""%YAML:1.0
# Sample camera: EuRoC-like pinhole with mild radial-tangential distortion.
sensor_type: camera
comment: lineloc sample camera, body x forward y left z up, camera z forward
T_BS:
  cols: 4
  rows: 4
  data: [0.0, 0.0, 1.0, 0.0,
         -1.0, 0.0, 0.0, 0.0,
         0.0, -1.0, 0.0, 0.0,
         0.0, 0.0, 0.0, 1.0]
rate_hz: 20
resolution: [752, 480]
camera_model: pinhole
intrinsics: [458.654, 457.296, 367.215, 248.375]
distortion_model: radial-tangential
distortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]
""")
print("wrote", len(segs), "segments to", out)
