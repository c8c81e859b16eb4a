"""Lens models from Python: the projection of each model against its formula written out here in
NumPy (docs/conventions.md, OpenCV's documentation of each model), camera files of each model in both
flavours, a file without an image size, and calibration of a fisheye and a rational lens from exact
corners of a known camera."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import armcal
from conftest import assert_close, run_cli

# A wide lens on a 1280×960 sensor; coefficients of the size real calibrations give.
K = dict(width=1280, height=960, fx=620.0, fy=618.0, cx=641.5, cy=478.25)
LENSES = {
    "brown": [-0.21, 0.05, 4e-4, -3e-4, -0.006],
    "rational": [0.3, -0.02, 4e-4, -3e-4, 0.001, 0.62, 0.04, 0.002],
    "rational+prism": [0.3, -0.02, 4e-4, -3e-4, 0.001, 0.62, 0.04, 0.002, 1e-3, -2e-4, -5e-4, 1e-4],
    "fisheye": [0.021, -0.012, 0.0031, -0.0006],
}


def formula(lens: str, d: list[float], pts: np.ndarray) -> np.ndarray:
    """Pixels of camera-frame points by the model's formula (OpenCV's documentation), independent of armcal."""
    x, y = pts[:, 0] / pts[:, 2], pts[:, 1] / pts[:, 2]
    r2 = x * x + y * y
    if lens == "fisheye":
        r = np.sqrt(r2)
        th = np.arctan(r)
        thd = th * (1 + d[0] * th**2 + d[1] * th**4 + d[2] * th**6 + d[3] * th**8)
        s = np.where(r > 0, thd / np.where(r > 0, r, 1), 1.0)
        xd, yd = s * x, s * y
    else:
        k = list(d) + [0.0] * (12 - len(d))
        k1, k2, p1, p2, k3, k4, k5, k6, s1, s2, s3, s4 = k
        radial = (1 + k1 * r2 + k2 * r2**2 + k3 * r2**3) / (1 + k4 * r2 + k5 * r2**2 + k6 * r2**3)
        xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x) + s1 * r2 + s2 * r2**2
        yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y + s3 * r2 + s4 * r2**2
    return np.c_[K["fx"] * xd + K["cx"], K["fy"] * yd + K["cy"]]


def camera(lens: str) -> armcal.CameraModel:
    return armcal.CameraModel(K["width"], K["height"], K["fx"], K["fy"], K["cx"], K["cy"], LENSES[lens], lens=lens)


def points(n: int = 60, half_angle_deg: float = 50.0) -> np.ndarray:
    rng = np.random.default_rng(4)
    t = np.tan(np.radians(half_angle_deg))
    xy = rng.uniform(-t, t, size=(n, 2)) * 0.7
    z = rng.uniform(0.5, 2.0, size=n)
    return np.c_[xy * z[:, None], z]


@pytest.mark.parametrize("lens", sorted(LENSES))
def test_projection_follows_the_model_formula_and_inverts(lens: str):
    cam = camera(lens)
    assert cam.lens == lens and cam.dist == LENSES[lens] and len(cam.dist_names) == len(LENSES[lens])
    pts = points()
    q = cam.project(pts)
    assert_close(q, formula(lens, LENSES[lens], pts), 1e-9, f"{lens} projection")
    assert_close(cam.unproject(q), pts[:, :2] / pts[:, 2:3], 1e-10, f"{lens} unproject")


def test_fisheye_projects_beyond_ninety_degrees_of_field():
    # A ray 60° off axis (120° field): a pinhole with Brown distortion cannot follow it; equidistant can.
    cam = camera("fisheye")
    a = math.radians(60.0)
    q = cam.project(np.array([[math.sin(a), 0.0, math.cos(a)]]))
    assert_close(q, formula("fisheye", LENSES["fisheye"], np.array([[math.tan(a), 0.0, 1.0]])), 1e-9, "60°")


def test_dist_length_and_lens_name_are_checked():
    cam = camera("brown")
    with pytest.raises(ValueError, match="fisheye lens has 4 coefficients"):
        armcal.CameraModel(640, 480, 500, 500, 320, 240, [0.1] * 5, lens="fisheye")
    with pytest.raises(ValueError, match="unknown lens model 'kannala'"):
        cam.lens = "kannala"
    cam.lens = "equidistant"  # the ROS name
    assert cam.lens == "fisheye" and cam.dist == [0.0] * 4
    cam.dist = LENSES["fisheye"]
    assert cam.dist == LENSES["fisheye"]
    assert "lens='fisheye'" in repr(cam)


@pytest.mark.parametrize("lens", sorted(LENSES))
def test_camera_files_of_every_model_round_trip_in_both_flavours(lens: str, tmp_path: Path):
    cam = camera(lens)
    armcal.save_camera(str(tmp_path / "cv.yaml"), cam)
    files = ["cv.yaml"]
    if lens == "rational+prism":  # ROS camera_info has no thin prism model: refused, nothing written
        with pytest.raises(armcal.InputError, match="prism"):
            armcal.save_ros_camera_info(str(tmp_path / "ros.yaml"), cam)
        assert not (tmp_path / "ros.yaml").exists()
    else:
        armcal.save_ros_camera_info(str(tmp_path / "ros.yaml"), cam)
        files.append("ros.yaml")
    for f in files:
        back = armcal.load_camera(str(tmp_path / f))
        assert back.lens == lens, f
        assert_close([back.fx, back.fy, back.cx, back.cy, *back.dist], [cam.fx, cam.fy, cam.cx, cam.cy, *cam.dist],
                     0, f"{lens} {f}")
    # The CLI reads the Python-written file as the same camera and writes it back unchanged.
    run_cli("camera", tmp_path / "cv.yaml", "-o", tmp_path / "cli.yaml")
    cli = armcal.load_camera(str(tmp_path / "cli.yaml"))
    assert cli.lens == lens and cli.dist == cam.dist and cli.fx == cam.fx


def test_ros_fisheye_file_is_read_as_fisheye(tmp_path: Path):
    ros = tmp_path / "fish.yaml"
    ros.write_text(
        "image_width: 1280\nimage_height: 960\ncamera_name: wide\n"
        "camera_matrix: {rows: 3, cols: 3, data: [620, 0, 641.5, 0, 618, 478.25, 0, 0, 1]}\n"
        "distortion_model: equidistant\n"
        "distortion_coefficients: {rows: 1, cols: 4, data: [0.021, -0.012, 0.0031, -0.0006]}\n")
    cam = armcal.load_camera(str(ros))
    assert cam.lens == "fisheye" and cam.dist == LENSES["fisheye"]
    bad = tmp_path / "bad.yaml"
    bad.write_text(ros.read_text().replace("equidistant", "kannala_brandt"))
    with pytest.raises(armcal.InputError, match="kannala_brandt"):
        armcal.load_camera(str(bad))


def test_camera_file_without_image_size_needs_it_given(tmp_path: Path):
    f = tmp_path / "tutorial.yml"
    f.write_text("%YAML:1.0\n---\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                 "   data: [ 620., 0., 641.5, 0., 618., 478.25, 0., 0., 1. ]\n"
                 "distortion_coefficients: !!opencv-matrix\n   rows: 5\n   cols: 1\n   dt: d\n"
                 "   data: [ -0.21, 0.05, 4e-4, -3e-4, -0.006 ]\n")
    with pytest.raises(armcal.InputError, match="no image size"):
        armcal.load_camera(str(f))
    cam = armcal.load_camera(str(f), image_size=(1280, 960))
    assert (cam.width, cam.height, cam.lens, cam.dist) == (1280, 960, "brown", LENSES["brown"])
    cam2, info = armcal.load_camera_with_info(str(f), image_size=(1280, 960))
    assert cam2.dist == cam.dist and info.views_used is None


def board_views(cam: armcal.CameraModel, n: int = 12):
    """Exact corners of a 9×6 board (3 cm squares) seen by `cam` from n poses that fill the image."""
    pattern = armcal.CalibrationPattern.chessboard(9, 6, 0.03)
    obj = pattern.chessboard_points()
    centre = obj.mean(axis=0)
    rng = np.random.default_rng(11)
    corners, objects = [], []
    while len(corners) < n:
        rx, ry, rz = rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6), rng.uniform(-0.4, 0.4)
        cx, cy, cz = math.cos(rx), math.cos(ry), math.cos(rz)
        sx, sy, sz = math.sin(rx), math.sin(ry), math.sin(rz)
        R = (np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]]) @ np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
             @ np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]]))
        t = np.array([rng.uniform(-0.25, 0.25), rng.uniform(-0.18, 0.18), rng.uniform(0.25, 0.5)])
        p = (obj - centre) @ R.T + t
        if np.any(p[:, 2] <= 0.05):
            continue
        q = cam.project(p)
        if np.all((q[:, 0] > 5) & (q[:, 0] < cam.width - 5) & (q[:, 1] > 5) & (q[:, 1] < cam.height - 5)):
            corners.append(q)
            objects.append(obj)
    return pattern, corners, objects


@pytest.mark.parametrize("lens", ["fisheye", "rational"])
def test_calibrating_exact_corners_recovers_the_lens(lens: str):
    truth = camera(lens)
    pattern, corners, objects = board_views(truth)
    r = armcal.calibrate(corners, pattern, object_points=objects, image_size=(truth.width, truth.height), model=lens)
    c = r.camera
    assert c.lens == lens and len(r.lens_std_dev) == len(LENSES[lens])
    assert r.rms_px < 1e-3, f"exact corners fit to {r.rms_px} px"
    assert_close([c.fx, c.fy, c.cx, c.cy], [truth.fx, truth.fy, truth.cx, truth.cy], 1e-3, f"{lens} intrinsics")
    # The lens is recovered as a mapping: the fitted model projects test points where the true one does.
    pts = points(40, 45.0)
    assert_close(c.project(pts), truth.project(pts), 1e-3, f"{lens} projection")
    # The same corners through the brown model fit far worse: the model choice is real.
    brown = armcal.calibrate(corners, pattern, object_points=objects, image_size=(truth.width, truth.height))
    assert brown.camera.lens == "brown" and brown.rms_px > 100 * max(r.rms_px, 1e-6)


def test_calibrate_model_does_not_change_the_callers_options():
    opts = armcal.CalibrationOptions()
    truth = camera("fisheye")
    pattern, corners, objects = board_views(truth, 6)
    armcal.calibrate(corners, pattern, opts, object_points=objects, image_size=(truth.width, truth.height),
                     model="fisheye")
    assert opts.model == "brown"
    with pytest.raises(ValueError, match="unknown lens model"):
        opts.model = "pinhole"
