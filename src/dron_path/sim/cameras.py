"""Pinhole cameras mounted on the drone: calibration files, mounting, rays and pybullet matrices.

Image axes follow ROS's optical frame: z along the optical axis, x to the right, y down.  Pixel
(u, v) is centred at integer coordinates, the convention of camera_info and ViSP.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml
from scipy.spatial.transform import Rotation


class CalibrationError(ValueError):
    """A calibration file that cannot be used, with the file and the fault in the message."""


@dataclass
class Calibration:
    """A camera_calibration_parsers YAML: size [px], K (3x3), D, R (3x3), P (3x4), its name."""

    width: int
    height: int
    K: np.ndarray
    D: np.ndarray
    R: np.ndarray
    P: np.ndarray
    name: str = ""
    distortion_model: str = "plumb_bob"

    @classmethod
    def from_file(cls, path):
        path = Path(path)
        try:
            spec = yaml.safe_load(path.read_text())
            width, height = int(spec["image_width"]), int(spec["image_height"])
            matrices = {key: np.array(spec[key]["data"], dtype=float).reshape(spec[key]["rows"], spec[key]["cols"])
                        for key in ("camera_matrix", "distortion_coefficients", "rectification_matrix",
                                    "projection_matrix")}
        except (OSError, yaml.YAMLError, KeyError, TypeError, ValueError) as error:
            raise CalibrationError(f"{path}: not a usable camera calibration ({error})") from None
        K = matrices["camera_matrix"]
        if K.shape != (3, 3) or not (K[0, 0] > 0 and K[1, 1] > 0) or width <= 0 or height <= 0:
            raise CalibrationError(f"{path}: camera_matrix must be 3x3 with positive fx, fy and a positive size")
        return cls(width, height, K, matrices["distortion_coefficients"].ravel(),
                   matrices["rectification_matrix"], matrices["projection_matrix"],
                   str(spec.get("camera_name", path.stem)), str(spec.get("distortion_model", "plumb_bob")))

    def rays(self, step=1):
        """Viewing directions in the optical frame (z = 1), row-major like the image: one per pixel,
        or with ``step`` > 1 one through the centre of each step x step block ((H/step)*(W/step), 3)."""
        v, u = np.mgrid[0:self.height:step, 0:self.width:step] + (step - 1) / 2.0
        x = (u.ravel() - self.K[0, 2]) / self.K[0, 0]
        y = (v.ravel() - self.K[1, 2]) / self.K[1, 1]
        return np.column_stack([x, y, np.ones_like(x)])

    @property
    def vertical_fov(self):
        """The vertical field of view [rad] of a centred pinhole (what pybullet's frustum takes)."""
        return 2.0 * np.arctan2(self.height / 2.0, self.K[1, 1])


@dataclass
class MountedCamera:
    """A camera fixed to ``ardrone_base_link`` at ``xyz`` [m], ``rpy`` [rad] (its optical frame),
    imaging at ``rate`` [Hz]; ``pixel_step`` > 1 renders one sample per step x step block."""

    name: str
    frame_id: str
    calibration: Calibration
    xyz: np.ndarray
    rpy: np.ndarray
    rate: float
    pixel_step: int = 1

    def __post_init__(self):
        self.xyz = np.asarray(self.xyz, dtype=float)
        self.rpy = np.asarray(self.rpy, dtype=float)
        if not self.rate > 0:
            raise ValueError(f"camera {self.name}: rate must be positive, got {self.rate}")
        calibration = self.calibration
        if self.pixel_step < 1 or calibration.width % self.pixel_step or calibration.height % self.pixel_step:
            raise ValueError(f"camera {self.name}: pixel_step {self.pixel_step} must divide the image size "
                             f"{calibration.width} x {calibration.height}")
        mount = Rotation.from_euler("xyz", self.rpy)
        self.mount_rotation = mount.as_matrix()
        self.mount_quaternion = mount.as_quat()
        self.rays_optical = calibration.rays(self.pixel_step).astype(np.float32)
        self.inverse_intrinsics = np.linalg.inv(calibration.K)  # pixel (u, v, 1) -> optical ray

    def upsample(self, samples):
        """The full-size (H, W, 3) image from one sample per pixel_step block (H/step, W/step, 3)."""
        if self.pixel_step == 1:
            return samples
        return np.repeat(np.repeat(samples, self.pixel_step, axis=0), self.pixel_step, axis=1)

    def pose_in_world(self, base_position, base_rotation):
        """The optical frame's origin [m] and rotation matrix in world, from the body's pose."""
        return base_position + base_rotation @ self.xyz, base_rotation @ self.mount_rotation

    def pybullet_matrices(self, pybullet, base_position, base_rotation, near=0.02, far=30.0):
        """pybullet's view and projection matrices for this camera on a body at this pose."""
        eye, rotation = self.pose_in_world(base_position, base_rotation)
        view = pybullet.computeViewMatrix(eye.tolist(), (eye + rotation[:, 2]).tolist(), (-rotation[:, 1]).tolist())
        aspect = self.calibration.width / self.calibration.height
        projection = pybullet.computeProjectionMatrixFOV(np.degrees(self.calibration.vertical_fov), aspect, near, far)
        return view, projection
