"""The Python module against the bundled sample: formats, the tracker step by step, evaluation
(agreeing with `lineloc eval`), detection, registration, PnP and simulation."""
import json
import os
import subprocess

import numpy as np
import pytest

import lineloc

SOURCE = os.environ.get("LINELOC_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "../.."))
SAMPLE = os.path.join(SOURCE, "assets", "sample")
SEQUENCE = os.path.join(SAMPLE, "sequence")


def pose_matrix(row):
    """(7,) tx ty tz qx qy qz qw -> 4x4."""
    x, y, z, w = row[3:7]
    rotation = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    matrix = np.eye(4)
    matrix[:3, :3] = rotation
    matrix[:3, 3] = row[:3]
    return matrix


def track_sample(frames=None):
    dataset = lineloc.load_dataset(SEQUENCE)
    line_map = lineloc.read_line_map(os.path.join(SAMPLE, "room_lines.txt"))
    tracker = lineloc.Tracker(line_map, dataset["calibration"])
    gt_t, gt_poses = dataset["groundtruth"]
    prior_t, prior_poses = dataset["prior"]
    times = dataset["times"][:frames]
    tracker.initialize(times[0], pose_matrix(gt_poses[0]), pose_matrix(prior_poses[0]))
    results = []
    for k, t in enumerate(times):
        lines = lineloc.read_lines2d(dataset["lines_files"][k])
        assert prior_t[k] == pytest.approx(t)
        results.append(tracker.track(t, lines, pose_matrix(prior_poses[k])))
    return dataset, times, results


def test_trajectory_formats_round_trip(tmp_path):
    t, poses = lineloc.read_trajectory(os.path.join(SAMPLE, "trajectory.tum"))
    assert poses.shape == (len(t), 7)
    for fmt in ("tum", "euroc", "kitti"):
        path = str(tmp_path / ("out." + fmt))
        lineloc.write_trajectory(path, t, poses, format=fmt)
        t2, poses2 = lineloc.read_trajectory(path)
        np.testing.assert_allclose(poses2[:, :3], poses[:, :3], atol=1e-8)
        if fmt != "kitti":
            np.testing.assert_allclose(t2, t, atol=1e-6)
    with pytest.raises(ValueError):
        lineloc.write_trajectory(str(tmp_path / "x"), t, poses, format="g2o")


def test_bad_input_raises_with_the_file_named(tmp_path):
    with pytest.raises(RuntimeError, match="missing.tum"):
        lineloc.read_trajectory(str(tmp_path / "missing.tum"))
    with pytest.raises(ValueError, match=r"\(N, 6\)"):
        lineloc.Tracker(np.zeros((3, 4)), lineloc.Calibration.load(os.path.join(SAMPLE, "camera.yaml")))


def test_tracker_step_by_step_with_the_trace():
    dataset, times, results = track_sample(frames=20)
    gt_t, gt_poses = dataset["groundtruth"]
    errors = [np.linalg.norm(r["map_from_body"][:3, 3] - gt_poses[k, :3])
              for k, r in enumerate(results)]
    assert max(errors) < 0.05
    trace = results[-1]["trace"]
    assert trace["pairs_after_refinement"] >= 8
    assert trace["final_matches"].shape == (trace["pairs_after_refinement"], 2)
    assert trace["final_gates"].shape[1] == 3
    assert len(trace["rounds"]) >= 1
    assert not results[-1]["fallback"]


def test_python_and_cpp_ate_agree(tmp_path):
    dataset, times, results = track_sample()
    poses = []
    for r in results:
        m = r["map_from_body"]
        # rotation matrix -> quaternion (x y z w) through a TUM round trip of lineloc itself
        poses.append(m)
    est = str(tmp_path / "est.tum")
    rows = np.array([np.concatenate([m[:3, 3], quaternion(m[:3, :3])]) for m in poses])
    lineloc.write_trajectory(est, times, rows)
    gt = os.path.join(SEQUENCE, "groundtruth.tum")
    gt_t, gt_poses = lineloc.read_trajectory(gt)
    est_t, est_poses = lineloc.read_trajectory(est)
    python = lineloc.evaluate(est_t, est_poses, gt_t, gt_poses, align="none")
    binary = os.environ.get("LINELOC_BINARY")
    if not binary:
        pytest.skip("LINELOC_BINARY not set (run through ctest)")
    out = str(tmp_path / "eval.json")
    subprocess.run([binary, "eval", "--est", est, "--gt", gt, "--align", "none", "--json", out],
                   check=True, capture_output=True)
    with open(out) as f:
        cpp = json.load(f)
    assert python["matched_poses"] == cpp["matched_poses"] == len(times)
    assert python["ate_rmse_m"] == pytest.approx(cpp["ate_rmse_m"], abs=1e-12)
    assert python["ate_rmse_m"] < 0.05


def quaternion(rotation):
    """3x3 -> (x, y, z, w), for a rotation (trace > -1 on the sample)."""
    w = np.sqrt(max(0.0, 1.0 + np.trace(rotation))) / 2
    x = (rotation[2, 1] - rotation[1, 2]) / (4 * w)
    y = (rotation[0, 2] - rotation[2, 0]) / (4 * w)
    z = (rotation[1, 0] - rotation[0, 1]) / (4 * w)
    return np.array([x, y, z, w])


def test_detect_on_a_numpy_image():
    image = np.full((240, 320), 40, dtype=np.uint8)
    image[60:180, 80:240] = 200  # a bright rectangle: four edges
    lines = lineloc.detect(image)
    assert lines.shape[1] == 4
    assert len(lines) >= 4
    with pytest.raises(ValueError):
        lineloc.detect(np.zeros((4, 4, 3), dtype=np.uint8))


def test_register_and_solve_pnp_recover_the_pose():
    dataset = lineloc.load_dataset(SEQUENCE)
    calibration = dataset["calibration"]
    line_map = lineloc.read_line_map(os.path.join(SAMPLE, "room_lines.txt"))
    gt_t, gt_poses = dataset["groundtruth"]
    map_from_body = pose_matrix(gt_poses[0])
    cam_from_map = np.linalg.inv(map_from_body @ calibration.body_from_cam)
    # PnP on map line endpoints in front of the camera, projected with the pinhole (undistorted
    # pixels equal raw ones only without distortion, so distort nothing: use points near the
    # optical axis where the sample's mild distortion stays below the PnP gate).
    points = line_map[:, :3]
    in_cam = (cam_from_map[:3, :3] @ points.T).T + cam_from_map[:3, 3]
    front = in_cam[:, 2] > 0.5
    points, in_cam = points[front], in_cam[front]
    u = calibration.fx * in_cam[:, 0] / in_cam[:, 2] + calibration.cx
    v = calibration.fy * in_cam[:, 1] / in_cam[:, 2] + calibration.cy
    inside = (abs(u - calibration.cx) < 150) & (abs(v - calibration.cy) < 100)
    assert inside.sum() >= 6
    result = lineloc.solve_pnp(points[inside], np.stack([u, v], axis=1)[inside], calibration)
    assert np.linalg.norm(result["cam_from_map"][:3, 3] - cam_from_map[:3, 3]) < 0.2
    lines = lineloc.read_lines2d(dataset["lines_files"][0])
    rough = cam_from_map.copy()
    rough[:3, 3] += np.array([0.05, -0.03, 0.04])
    registered, report = lineloc.register(line_map, calibration, lines, rough)
    assert isinstance(report, str)
    assert np.linalg.norm(registered[:3, 3] - cam_from_map[:3, 3]) < 0.03


def test_simulate_gives_frames_and_a_prior():
    calibration = lineloc.Calibration.load(os.path.join(SAMPLE, "camera.yaml"))
    line_map = lineloc.read_line_map(os.path.join(SAMPLE, "room_lines.txt"))
    t, poses = lineloc.read_trajectory(os.path.join(SAMPLE, "trajectory.tum"))
    sim = lineloc.simulate(t, poses, line_map, calibration, seed=1)
    assert len(sim["frames"]) > 10
    assert sim["frames"][0]["lines"].shape[1] == 4
    prior_t, prior_poses = sim["prior"]
    assert len(prior_t) == len(sim["frames"])
