#!/usr/bin/env python3
"""Seed corpora of the fuzz harnesses (tests/fuzz): small valid files of every reader's format.

    make_seeds.py OUT_DIR   writes OUT_DIR/<reader>/<seed> for each reader of readers.cpp

Seeds come from assets/sample (cut to a few rows: a seed should be small) and from files written
here (PCD and PLY in each encoding, EuRoC csv, KITTI, the paper's yaml, a config, text pairs).
Dataset folders are one input of several files joined by the harness's separator "\\n@@\\n".
Nothing is read from the real data folder.
"""

import json
import pathlib
import struct
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
SAMPLE = ROOT / "assets" / "sample"
SEPARATOR = "\n@@\n"


def head(path, rows):
    """The first `rows` lines of a text file (comments kept)."""
    return "".join(path.read_text().splitlines(keepends=True)[:rows])


def lzf_literal(data):
    """LZF stream of literal runs only (control byte n < 32: n + 1 literal bytes follow)."""
    out = bytearray()
    for start in range(0, len(data), 32):
        chunk = data[start:start + 32]
        out.append(len(chunk) - 1)
        out += chunk
    return bytes(out)


POINTS = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.5), (1.5, 2.0, 3.0)]


def pcd_header(data, fields="x y z", size="4 4 4", type_="F F F", count="1 1 1"):
    return (f"# .PCD v0.7\nVERSION 0.7\nFIELDS {fields}\nSIZE {size}\nTYPE {type_}\n"
            f"COUNT {count}\nWIDTH {len(POINTS)}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
            f"POINTS {len(POINTS)}\nDATA {data}\n").encode()


def pcd_seeds():
    ascii_rows = "".join(f"{x} {y} {z}\n" for x, y, z in POINTS).encode()
    binary = b"".join(struct.pack("<fff", *p) for p in POINTS)
    # binary_compressed stores the fields one after another (all x, then all y, then all z).
    planar = b"".join(struct.pack("<f", p[i]) for i in range(3) for p in POINTS)
    compressed = lzf_literal(planar)
    intensity = "".join(f"{x} {y} {z} 7\n" for x, y, z in POINTS).encode()
    return {
        "ascii.pcd": pcd_header("ascii") + ascii_rows,
        "binary.pcd": pcd_header("binary") + binary,
        "compressed.pcd": pcd_header("binary_compressed") +
        struct.pack("<II", len(compressed), len(planar)) + compressed,
        "intensity.pcd": pcd_header("ascii", "x y z intensity", "4 4 4 4", "F F F F",
                                    "1 1 1 1") + intensity,
    }


def ply_header(fmt, prop="float"):
    return (f"ply\nformat {fmt} 1.0\ncomment lineloc seed\nelement vertex {len(POINTS)}\n"
            f"property {prop} x\nproperty {prop} y\nproperty {prop} z\n"
            "element face 1\nproperty list uchar int vertex_indices\nend_header\n").encode()


def ply_seeds():
    face_ascii = b"3 0 1 2\n"
    return {
        "ascii.ply": ply_header("ascii") +
        "".join(f"{x} {y} {z}\n" for x, y, z in POINTS).encode() + face_ascii,
        "le.ply": ply_header("binary_little_endian") +
        b"".join(struct.pack("<fff", *p) for p in POINTS) + struct.pack("<Biii", 3, 0, 1, 2),
        "be_double.ply": ply_header("binary_big_endian", "double") +
        b"".join(struct.pack(">ddd", *p) for p in POINTS) + struct.pack(">Biii", 3, 0, 1, 2),
    }


EUROC_CSV = ("#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], "
             "q_RS_y [], q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1]\n"
             "1403636579758555392,4.688319,-1.786938,0.783338,0.534108,-0.153029,-0.827383,"
             "-0.082152,-0.027876,0.033207,0.800006\n"
             "1403636579763555584,4.688177,-1.786770,0.787350,0.534640,-0.152990,-0.826976,"
             "-0.082197,-0.029272,0.030784,0.804603\n")

KITTI = ("1 0 0 0 0 1 0 0 0 0 1 0\n"
         "0.999 0.0447 0 0.5 -0.0447 0.999 0 0.01 0 0 1 0.02\n")

PAPER_YAML = """%YAML:1.0
image_topic: "/cam0/image_raw"
model_type: PINHOLE
camera_name: camera
image_width: 752
image_height: 480
distortion_parameters:
   k1: -2.917e-01
   k2: 8.228e-02
   p1: 5.333e-05
   p2: -1.578e-04
projection_parameters:
   fx: 4.616e+02
   fy: 4.603e+02
   cx: 3.630e+02
   cy: 2.481e+02
extrinsicRotation: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [0.0148655429818, -0.999880929698, 0.00414029679422,
          0.999557249008, 0.0149672133247, 0.025715529948,
          -0.0257744366974, 0.00375618835797, 0.999660727178]
extrinsicTranslation: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [-0.0216401454975, -0.064676986768, 0.00981073058949]
initialRotation: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
initialTranslation: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [0.5, 0, 0]
iterations: 2
per_inliers: 8
threshold: 30
lamda: 0.1745
"""

CONFIG = """# lineloc config (sections the config harness binds)
dataset:
  check_images_exist: false
detector:
  detector: lsd
  undistortion: endpoints
  min_length_px: 20.5
extraction:
  voxel_size_m: 0.05
"""

PAIRS_TEXT = "# X Y Z u v\n-3 -2.5 0 162.4 218.6\n-0.9 2.5 0 671.9 291.6\n-2.5 0.5 1.8 400 100\n"


def pairs_json(path):
    """The sample's pairs file cut to three point pairs (and line pairs, when it has them)."""
    pairs = json.loads(path.read_text())
    for key in ("pairs", "line_pairs"):
        if key in pairs:
            pairs[key] = pairs[key][:3]
    return json.dumps(pairs, indent=1) + "\n"


def dataset_seeds():
    kalibr = (SAMPLE / "camera.yaml").read_text()
    cam_csv = "#timestamp [ns],filename\n0,0.png\n50000000,0.png\n"
    gt = EUROC_CSV
    prior = "0.0 0 0 0 0 0 0 1\n0.05 0.1 0 0 0 0 0 1\n"
    frames = "# timestamp_ns,lines_file\n0,0.txt\n50000000,0.txt\n"
    lines = head(SAMPLE / "sequence" / "lines" / "0.txt", 3)
    sim_camera = (SAMPLE / "sequence" / "camera.yaml").read_text()
    tum = head(SAMPLE / "trajectory.tum", 4)
    return {
        "dataset_euroc": {
            "euroc": SEPARATOR.join([kalibr, cam_csv, gt, prior]),
            "euroc_no_prior": SEPARATOR.join([kalibr, cam_csv, gt]),
        },
        "dataset_simulated": {
            "simulated": SEPARATOR.join([frames, sim_camera, tum, tum, lines]),
        },
    }


def seeds():
    sequence = SAMPLE / "sequence"
    out = {
        "line_map": {"room.txt": head(SAMPLE / "room_lines.txt", 6)},
        "lines2d": {"lines.txt": head(sequence / "lines" / "0.txt", 6)},
        "tum": {"trajectory.tum": head(SAMPLE / "trajectory.tum", 5),
                "prior.tum": head(sequence / "prior.tum", 4)},
        "euroc_csv": {"data.csv": EUROC_CSV},
        "kitti": {"poses.txt": KITTI},
        "kalibr_yaml": {"camera.yaml": (SAMPLE / "camera.yaml").read_text(),
                        "written.yaml": (sequence / "camera.yaml").read_text()},
        "paper_yaml": {"sensor.yaml": PAPER_YAML},
        "config": {"lineloc.yaml": CONFIG},
        "pairs_text": {"pairs.txt": PAIRS_TEXT},
        "pairs_json": {"pairs.json": pairs_json(sequence / "pnp_pairs.json")},
        "pcd": pcd_seeds(),
        "ply": ply_seeds(),
    }
    out.update(dataset_seeds())
    return out


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: make_seeds.py OUT_DIR")
    out_dir = pathlib.Path(sys.argv[1])
    for reader, files in seeds().items():
        folder = out_dir / reader
        folder.mkdir(parents=True, exist_ok=True)
        for name, content in files.items():
            data = content.encode() if isinstance(content, str) else content
            (folder / name).write_bytes(data)


if __name__ == "__main__":
    main()
