"""The dataset-level flows of the armcal CLI, built from the bound library calls.

``calibrate`` takes images, files, detected views or corner arrays; ``simulate`` writes a simulated
camera-on-arm study like ``armcal simulate``; ``identify`` runs ``armcal identify``'s steps on a
dataset — detect the map in every image, initialise ee_T_cam / base_T_map by hand-eye calibration
with the nominal model, identify, apply the plausibility gate, validate on the held-out samples —
and returns every intermediate result. Each step is one C++ call (the GIL is released inside).
"""
from __future__ import annotations

import copy
import math
import os
from dataclasses import dataclass, field
from typing import List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _core

PathLike = Union[str, "os.PathLike[str]"]


def calibrate(
    inputs: Sequence[object],
    pattern: _core.CalibrationPattern,
    options: Optional[_core.CalibrationOptions] = None,
    *,
    object_points: Optional[Sequence[np.ndarray]] = None,
    image_size: Optional[Tuple[int, int]] = None,
    model: Optional[str] = None,
) -> _core.CalibrationResult:
    """Calibrates a camera from views of ``pattern`` and returns the camera, the RMS, per-view errors and σ.

    ``inputs`` is a list of one kind: image files (str or path; read and detected in parallel, as
    ``armcal calibrate``), images (uint8 arrays), ``ViewObservation``s, or corner arrays (N×2 pixels
    each) — then ``object_points`` (N×3 metres each, the same corners in the target frame) and
    ``image_size`` (width, height) are required. ``model`` chooses the lens model to calibrate
    ("brown", the default, "rational", "rational+prism" or "fisheye", as ``armcal calibrate --model``);
    it overrides ``options.model`` without changing the caller's options.
    """
    opts = options if options is not None else _core.CalibrationOptions()
    if model is not None:
        opts = copy.copy(opts)
        opts.model = model
    items = list(inputs)
    if not items:
        raise _core.InputError("calibrate: no views given")
    first = items[0]
    if isinstance(first, (str, os.PathLike)):
        views = _core.detect_pattern_in_files([os.fspath(p) for p in items], pattern, opts)
    elif isinstance(first, _core.ViewObservation):
        views = items
    elif object_points is not None:
        if image_size is None:
            raise _core.InputError("calibrate: corner arrays need image_size=(width, height)")
        if len(object_points) != len(items):
            raise _core.InputError(
                f"calibrate: {len(items)} corner arrays but {len(object_points)} object point arrays")
        views = [
            _core.ViewObservation.from_corners(np.asarray(q, dtype=np.float64), np.asarray(p, dtype=np.float64),
                                               image_size, f"view {i}")
            for i, (q, p) in enumerate(zip(items, object_points))
        ]
    elif isinstance(first, np.ndarray):
        views = [_core.detect_pattern(img, pattern, f"image {i}", opts) for i, img in enumerate(items)]
    else:
        raise _core.InputError(
            f"calibrate: expected image files, uint8 images, ViewObservations or corner arrays, got {type(first).__name__}")
    return _core.calibrate_from_views(views, pattern, opts)


def simulate(
    out_dir: PathLike,
    robot: _core.RobotModel,
    camera: _core.CameraModel,
    map: _core.MarkerMap,
    *,
    poses: int = 40,
    held_out: int = 0,
    seed: int = 1,
    overwrite: bool = False,
    options: Optional[_core.SimulationOptions] = None,
) -> _core.SimulationPlan:
    """Simulates a camera-on-arm study and writes it as a dataset folder, as ``armcal simulate``.

    A true arm (nominal ± 2 mm / 1° by default), ``poses`` calibration + ``held_out`` samples whose
    images are rendered with blur and noise, readings quantised like AX-12 servos. Returns the plan
    (true model, readings, the quantisation floor). ``options`` sets everything else.
    """
    o = options if options is not None else _core.SimulationOptions()
    o.nominal, o.camera, o.map = robot, camera, map
    o.poses, o.held_out, o.seed = poses, held_out, seed
    plan = _core.plan_simulation(o)
    _core.write_simulated_dataset(os.fspath(out_dir), o, plan, overwrite)
    return plan


@dataclass
class Validation:
    """Camera pose predicted by the nominal and the calibrated model against a reference."""

    held_out: bool  #: On held-out samples (else on the calibration samples).
    reference: str  #: "truth" or "vision (PnP map_T_cam)".
    nominal: _core.PoseErrors  #: Nominal model + hand-eye start.
    calibrated: _core.PoseErrors  #: The identified model.
    true_model: Optional[_core.PoseErrors] = None  #: The true model (simulated datasets: the floor).


@dataclass
class DatasetIdentification:
    """Everything ``identify`` computed, as ``armcal identify`` reports it."""

    dataset: _core.Dataset  #: The dataset as loaded.
    problem: _core.IdentificationProblem  #: Nominal model, camera, fitted samples, hand-eye start.
    options: _core.IdentificationOptions  #: The options it ran with.
    hand_eye: _core.HandEyeResult  #: The hand-eye starts (nominal model).
    result: _core.IdentificationResult  #: The fit: model, ee_T_cam, base_T_map, parameters, σ, covariance.
    check: _core.IdentificationCheck  #: The plausibility gate (passed).
    validation: Validation  #: Camera pose errors, nominal vs calibrated.
    held_out: List[_core.IdentificationSample] = field(default_factory=list)  #: Held-out samples seen.
    skipped: List[Tuple[str, str]] = field(default_factory=list)  #: (sample, reason) not used.

    @property
    def parameters(self) -> List[_core.IdentifiedParameter]:
        """Every unknown with start, estimate, σ and status."""
        return list(self.result.parameters)

    def hand_eye_file(self) -> _core.HandEye:
        """ee_T_cam, base_T_map and the covariance, as identification.yaml carries them."""
        he = _core.HandEye()
        he.ee_T_cam, he.base_T_map = self.result.ee_T_cam, self.result.base_T_map
        he.model_covariance = self.result.model_covariance()
        return he


def identify(dataset: Union[PathLike, _core.Dataset],
             options: Optional[_core.IdentificationOptions] = None) -> DatasetIdentification:
    """Identifies the arm's DH parameters, ee_T_cam and base_T_map from a camera-on-arm dataset.

    The steps of ``armcal identify`` (docs/identification.md), with its defaults: the joint σ is the
    dataset's joint_resolution/√12 unless ``options.joint_sigma`` is set (> 0). Raises
    ``NotConvergedError`` when the solver does not converge and ``ImplausibleError`` when the result
    fails the plausibility gate, with the CLI's messages.
    """
    ds = dataset if isinstance(dataset, _core.Dataset) else _core.load_dataset(os.fspath(dataset))
    nominal = _core.load_robot(os.fspath(ds.resolve(ds.robot_file)))
    camera = _core.load_camera(os.fspath(ds.resolve(ds.camera_file)))
    map_ = _core.load_marker_map(os.fspath(ds.resolve(ds.map_file)))
    for s in ds.samples:
        if len(s.q) != nominal.dof:
            raise _core.InputError(f"{ds.folder}: sample {s.name}: expected {nominal.dof} joint values, got {len(s.q)}")
    opt = options if options is not None else _core.IdentificationOptions()
    if options is None or options.joint_sigma == 0:
        opt.joint_sigma = ds.joint_resolution / math.sqrt(12.0)

    cal: List[Tuple[int, _core.IdentificationSample, np.ndarray]] = []
    held: List[Tuple[int, _core.IdentificationSample, np.ndarray]] = []
    skipped: List[Tuple[str, str]] = []
    for i, s in enumerate(ds.samples):
        gray = _core.read_gray_image(os.fspath(ds.resolve(s.image)))
        # The corners of the markers the robust map pose rests on, as `armcal identify` takes them.
        det = _core.detect(gray, camera, map_)
        pose = det.map_pose
        skip = _core.identification_skip_reason(len(det.markers), det.map_pose_error if pose is None else "",
                                                len(pose.used_ids) if pose is not None else 0)
        if skip:
            skipped.append((s.name, skip))
            continue
        obs = _core.observation_of_used_markers(det.markers, map_, pose.used_ids)
        seen = (i, _core.IdentificationSample(s.name, np.asarray(s.q, dtype=np.float64), obs), pose.cam_T_map)
        (held if s.held_out else cal).append(seen)
    if len(cal) < 3:
        raise _core.InputError(f"{ds.folder}: only {len(cal)} calibration samples show the map; at least 3 are needed")

    hand_eye = _core.solve_hand_eye([nominal.fk(s.q) for _, s, _ in cal], [c for _, _, c in cal])
    problem = _core.IdentificationProblem()
    problem.nominal, problem.camera = nominal, camera
    problem.samples = [s for _, s, _ in cal]
    problem.ee_T_cam, problem.base_T_map = hand_eye.best().ee_T_cam, hand_eye.best().base_T_map
    result = _core.identify_kinematics(problem, opt)
    if not result.converged:
        raise _core.NotConvergedError(
            f"the identification did not converge after {result.iterations} iterations ({result.message}); nothing was written")
    check = _core.check_identification(problem, result)
    if not check.plausible:
        raise _core.ImplausibleError(check.message)
    validation = _validate(ds, nominal, problem, result, cal, held)
    return DatasetIdentification(ds, problem, opt, hand_eye, result, check, validation,
                                 [s for _, s, _ in held], skipped)


def _validate(ds: _core.Dataset, nominal: _core.RobotModel, problem: _core.IdentificationProblem,
              result: _core.IdentificationResult, cal: list, held: list) -> Validation:
    """`armcal identify`'s validation: held-out samples (else the calibration ones) vs truth or vision."""
    truth = None
    truth_robot = None
    if str(ds.truth_file) not in ("", "."):
        truth = _core.load_simulation_truth(os.fspath(ds.resolve(ds.truth_file)))
        truth_robot = _core.load_robot(os.fspath(ds.resolve(truth.robot_file)))
    use_truth = truth is not None and bool(held) and all(
        ds.samples[i].base_T_cam_true is not None for i, _, _ in held)
    val = held if held else cal
    qs = [s.q for _, s, _ in val]
    if use_truth:
        map_T_base = _core.pose_inverse(truth.base_T_map)
        ref = [_core.pose_compose(map_T_base, ds.samples[i].base_T_cam_true) for i, _, _ in val]
    else:
        ref = [_core.pose_inverse(c) for _, _, c in val]
    v = Validation(
        held_out=bool(held),
        reference="truth" if use_truth else "vision (PnP map_T_cam)",
        nominal=_core.prediction_errors(nominal, problem.ee_T_cam, problem.base_T_map, qs, ref),
        calibrated=_core.prediction_errors(result.model, result.ee_T_cam, result.base_T_map, qs, ref),
    )
    if use_truth:
        v.true_model = _core.prediction_errors(truth_robot, truth.ee_T_cam, truth.base_T_map, qs, ref)
    return v
