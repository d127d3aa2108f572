"""The simulated AR.Drone 2.0 in pybullet: world from a map file, firmware loop, sensors, cameras.

This is the core of the ``pybullet_bridge`` node (no ROS here): the node turns ``Simulator``'s
readings into ardrone_autonomy's messages.  The world is the map's walls and floor, with the map's
QR codes printed on the floor; the body is the AR.Drone's hull with its mass, moved by the force the
firmware model (``dron_path.sim.quadrotor``) commands, stopped by walls and the floor.  The body frame
``ardrone_base_link`` sits at the underside of the hull, so a landed drone is at z = 0.
"""

import tempfile
from dataclasses import dataclass
from math import cos, sin
from pathlib import Path

import numpy as np
import pybullet
from PIL import Image

from dron_path import settings
from dron_path.angles import wrap_angle
from dron_path.ardrone import GRAVITY, CommandLimits, DroneState
from dron_path.poses import quaternion_from_rpy, rotation_matrix, rpy_from_quaternion
from dron_path.resources import config_path
from dron_path.sim.cameras import Calibration, MountedCamera
from dron_path.sim.planar_render import FLOOR_GREY, OBSTACLE_GREY, WALL_GREY, PlanarScene
from dron_path.sim.quadrotor import ArDroneFirmware, FirmwareResponse
from dron_path.sim.sensor_noise import SensorNoise
from dron_path.world.qr_images import qr_modules

CALIBRATION_DIR = config_path("cameras")
RENDERERS = ("planar", "pybullet")
WALL_THICKNESS = 0.1  # [m], outside the room
# Earth's field in world (ENU, x east, y north), in milligauss: what magX..magZ report, rotated
EARTH_FIELD = np.array([0.0, 220.0, -420.0])


@dataclass
class DroneTruth:
    """The body's true state: position [m], rpy [rad], quaternion (x, y, z, w), rotation matrix,
    world velocity [m/s], body angular velocity [rad/s], world acceleration [m/s^2]."""

    position: np.ndarray
    rpy: np.ndarray
    quaternion: np.ndarray
    rotation: np.ndarray
    velocity: np.ndarray
    angular_velocity: np.ndarray
    acceleration: np.ndarray

    @property
    def heading_velocity(self):
        """Velocity in the heading frame (yaw only): forward, left, up [m/s], as navdata reports it."""
        yaw = self.rpy[2]
        vx, vy, vz = self.velocity
        return np.array([cos(yaw) * vx + sin(yaw) * vy, -sin(yaw) * vx + cos(yaw) * vy, vz])

    @property
    def specific_force(self):
        """What an accelerometer on the body measures [m/s^2]: (0, 0, g) at rest."""
        return self.rotation.T @ (self.acceleration + np.array([0.0, 0.0, GRAVITY]))


def _camera(name, spec, calibration_dir, defaults=None):
    """The MountedCamera ``name`` of a ``cameras:`` entry, its missing keys from ``camera_defaults``."""
    defaults = settings.defaults("simulator.yaml")["camera_defaults"] if defaults is None else defaults
    spec = settings.merged(defaults, spec, f"cameras/{name}")
    renderer = settings.choice(spec["renderer"], RENDERERS, f"cameras/{name}/renderer")
    calibration_path = Path(calibration_dir) / (spec["calibration"] or f"{name}.yaml")
    camera = MountedCamera(name, spec["frame_id"] or f"ardrone_base_{name}cam",
                           Calibration.from_file(calibration_path), spec["xyz"], spec["rpy"], spec["rate"],
                           spec["pixel_step"])
    camera.renderer = renderer
    return camera


# sections given whole: a camera set of one's own ({} = no cameras), noise channels ({} = none)
_REPLACED_WHOLE = ("cameras", "noise")


# config/simulator.yaml's keys and ~ardrone (config/ardrone.yaml: the drone's limits and drag)
PARAMETERS = settings.Parameters(files=[("simulator.yaml", None)], nested=[("ardrone", "ardrone.yaml")],
                                 whole=_REPLACED_WHOLE)


def simulator_config(given):
    """``given`` (config/simulator.yaml's layout, any subset) over config/simulator.yaml, read strictly
    (settings.ConfigError names an unknown or mistyped key); ``cameras`` and ``noise``, when given,
    replace the defaults' whole.  ``ardrone`` (config/ardrone.yaml's keys, any subset) overrides the
    drone's limits and drag."""
    return PARAMETERS.read(given, "simulator")


class Simulator:
    """One drone in the world of ``coverage_map`` (dron_path.world.maps.CoverageMap), config as in
    config/simulator.yaml.  Advance it with ``step``; read it with ``truth``, ``sensors``, ``render``."""

    def __init__(self, coverage_map, config, calibration_dir=CALIBRATION_DIR):
        self.map = coverage_map
        config = simulator_config(config)
        self.config = config
        rate = float(config["physics_rate"])
        if not rate > 0:
            raise ValueError(f"physics_rate must be positive, got {rate}")
        self.dt = 1.0 / rate
        self.time = 0.0
        drone = config["drone"]
        self.mass = float(drone["mass"])
        self.hull = np.asarray(drone["size"], dtype=float)
        self.limits = CommandLimits.from_driver_params(config["ardrone"])
        response = FirmwareResponse.from_dict({**config["firmware"], "drag": config["ardrone"]["drag"]})
        self.firmware = ArDroneFirmware(self.mass, self.limits, response,
                                        yaw=float(coverage_map.start_pose[3]))
        self.noise = SensorNoise(config["noise"], seed=int(config["seed"]), defaults=config["noise_channel_defaults"])
        battery = config["battery"]
        self.battery = float(battery["start_percent"])
        self.battery_drain = 100.0 / (60.0 * float(battery["flight_minutes"])) if battery["drain"] else 0.0
        # The AR.Drone's heading is relative to where it was switched on (its gyro-integrated yaw), so
        # navdata's rotZ and the IMU read 0 at the start pose: the odom frame (world -> odom = the
        # start pose) then agrees with them.  "world" reports the world-frame heading instead.
        heading = config["heading_reference"]
        settings.choice(heading, ("start", "world"), "heading_reference")
        self.heading_offset = float(coverage_map.start_pose[3]) if heading == "start" else 0.0
        sonar = config["sonar"]
        self.sonar_range = (float(sonar["min_range"]), float(sonar["max_range"]))
        self._front_sonar_mount = np.asarray(config["front_sonar"]["xyz"], dtype=float)
        self._front_sonar_min = float(config["front_sonar"]["min_range"])
        self._bundle, self._bundle_angle = None, None
        self.cameras = {name: _camera(name, spec, calibration_dir, config["camera_defaults"])
                        for name, spec in config["cameras"].items()}
        self.scene = PlanarScene(coverage_map.walls, coverage_map.height, coverage_map.qr_markers,
                                 coverage_map.obstacles)
        self._bare_scene = None  # the same room without its codes (hide_codes)
        # The link to the driver (docs/design.md, "Faults"): ardrone_autonomy resends the last
        # /cmd_vel to the firmware at its loop rate, so the firmware's watchdog (command_timeout)
        # fires only when the link is down; a fault bench or a test drops it, hides the codes.
        self.link_up = True
        self.link_back_at = None  # [s] the simulated second a timed drop ends (drop_link), or None
        self.codes_hidden = False
        self.driver_command = None  # the driver's last /cmd_vel (None: no driver, the firmware alone)
        self._textures = None
        self._client = pybullet.connect(pybullet.DIRECT)
        self._build_world(any(camera.renderer == "pybullet" for camera in self.cameras.values()))
        self._velocity = np.zeros(3)
        self._acceleration = np.zeros(3)
        self._below = 0.0  # [m] the height of what is under the body (a table's top, else the floor)
        self._look_below()
        self._last_sensor_time = 0.0
        self._truth = None

    # --- the world -------------------------------------------------------------------------
    def _call(self, function, *args, **kwargs):
        return function(*args, physicsClientId=self._client, **kwargs)

    def _build_world(self, textured):
        p = pybullet
        self._call(p.setGravity, 0, 0, -GRAVITY)
        self._call(p.setTimeStep, self.dt)
        bounds = self.map.bounds
        centre = [bounds[0].mean(), bounds[1].mean(), -0.005]
        half = [bounds[0].ptp() / 2 + 1.0, bounds[1].ptp() / 2 + 1.0, 0.005]
        floor_grey = FLOOR_GREY / 255.0
        self.floor = self._call(p.createMultiBody, 0, self._call(p.createCollisionShape, p.GEOM_PLANE),
                                self._call(p.createVisualShape, p.GEOM_BOX, halfExtents=half,
                                           rgbaColor=[floor_grey] * 3 + [1], visualFramePosition=centre),
                                basePosition=[0, 0, 0])
        wall_grey = WALL_GREY / 255.0
        for wall in self.map.walls:
            direction = wall.end - wall.start
            length = float(np.linalg.norm(direction))
            outward = -wall.normal[:2] * WALL_THICKNESS / 2
            middle = (wall.start + wall.end) / 2 + outward
            extents = [length / 2 + WALL_THICKNESS / 2, WALL_THICKNESS / 2, self.map.height / 2]
            yaw = float(np.arctan2(direction[1], direction[0]))
            self._call(p.createMultiBody, 0, self._call(p.createCollisionShape, p.GEOM_BOX, halfExtents=extents),
                       self._call(p.createVisualShape, p.GEOM_BOX, halfExtents=extents,
                                  rgbaColor=[wall_grey] * 3 + [1]),
                       basePosition=[middle[0], middle[1], self.map.height / 2],
                       baseOrientation=p.getQuaternionFromEuler([0, 0, yaw]))
        for obstacle in self.map.obstacles:
            self._build_obstacle(obstacle)
        if textured:
            self._print_markers()
        hull = self._call(p.createCollisionShape, p.GEOM_BOX, halfExtents=(self.hull / 2).tolist(),
                          collisionFramePosition=[0, 0, self.hull[2] / 2])
        x, y, z, yaw = self.map.start_pose
        self.body = self._call(p.createMultiBody, self.mass, hull, -1, basePosition=[x, y, z],
                               baseOrientation=p.getQuaternionFromEuler([0, 0, yaw]))

    def _build_obstacle(self, obstacle):
        """An obstacle as static bodies: a box behind each face (inside the obstacle) and, for a
        low one, its top as a slab (the footprint's convex hull) the drone can land on."""
        p = pybullet
        grey = [OBSTACLE_GREY / 255.0] * 3 + [1]
        thickness = min(WALL_THICKNESS, 0.05)
        for wall in obstacle.walls:
            direction = wall.end - wall.start
            length = float(np.linalg.norm(direction))
            middle = (wall.start + wall.end) / 2 - wall.normal[:2] * thickness / 2
            extents = [length / 2, thickness / 2, obstacle.height / 2]
            self._call(p.createMultiBody, 0, self._call(p.createCollisionShape, p.GEOM_BOX, halfExtents=extents),
                       self._call(p.createVisualShape, p.GEOM_BOX, halfExtents=extents, rgbaColor=grey),
                       basePosition=[middle[0], middle[1], obstacle.height / 2],
                       baseOrientation=p.getQuaternionFromEuler([0, 0, float(np.arctan2(direction[1], direction[0]))]))
        if obstacle.height < self.map.height:
            footprint = obstacle.footprint
            slab = np.vstack([np.column_stack([footprint, np.full(len(footprint), z)]) for z in (-0.02, 0.0)])
            shape = self._call(p.createCollisionShape, p.GEOM_MESH, vertices=slab.tolist())
            self._call(p.createMultiBody, 0, shape, -1, basePosition=[0, 0, obstacle.height])

    def _print_markers(self):
        """The codes as textured quads on the floor (a textured box shows only part of its image)."""
        p = pybullet
        self._textures = tempfile.TemporaryDirectory(prefix="dron_path_qr_")
        for index, marker in enumerate(self.map.qr_markers):
            dark = qr_modules(marker.payload)
            image = Image.fromarray(np.where(dark, 0, 255).astype(np.uint8)).convert("RGB")
            image = image.resize((8 * dark.shape[1], 8 * dark.shape[0]), Image.NEAREST)
            path = Path(self._textures.name) / f"code_{index}.png"
            image.save(path)
            s = marker.size / 2
            shape = self._call(p.createVisualShape, p.GEOM_MESH,
                               vertices=[[-s, -s, 0], [s, -s, 0], [s, s, 0], [-s, s, 0]],
                               indices=[0, 1, 2, 0, 2, 3], uvs=[[0, 1], [1, 1], [1, 0], [0, 0]],
                               normals=[[0, 0, 1]] * 4)
            quad = self._call(p.createMultiBody, 0, -1, shape,
                              basePosition=[marker.position[0], marker.position[1], marker.position[2] + 0.001])
            self._call(p.changeVisualShape, quad, -1, textureUniqueId=self._call(p.loadTexture, str(path)))

    def close(self):
        if self._client is not None:
            pybullet.disconnect(physicsClientId=self._client)
            self._client = None
        if self._textures is not None:
            self._textures.cleanup()
            self._textures = None

    # --- time ------------------------------------------------------------------------------
    def drop_link(self, seconds):
        """The link down for ``seconds`` [s] of simulated time, restored by ``step`` at that second
        (a fault timed by another process would last as long as that process is late)."""
        if not seconds > 0:
            raise ValueError(f"a link drop lasts a positive time, got {seconds} s")
        self.link_up, self.link_back_at = False, self.time + float(seconds)

    def step(self):
        """Advance one physics step of ``dt`` seconds."""
        if self.link_back_at is not None and self.time >= self.link_back_at - 1e-9:
            self.link_up, self.link_back_at = True, None
        p = pybullet
        position, _ = self._call(p.getBasePositionAndOrientation, self.body)
        velocity, _ = self._call(p.getBaseVelocity, self.body)
        touching = len(self._call(p.getContactPoints, self.body)) > 0
        if self.link_up and self.driver_command is not None:
            self.firmware.command(self.driver_command)
        # the firmware holds altitude on its sonar, which reads a table's top under it, not the floor
        actuation = self.firmware.step(self.dt, position[2] - self._below, velocity, touching)
        if actuation.motors_on:
            quaternion = p.getQuaternionFromEuler(actuation.rpy.tolist())
            rotation = np.reshape(p.getMatrixFromQuaternion(quaternion), (3, 3))
            self._call(p.resetBasePositionAndOrientation, self.body, position, quaternion)
            self._call(p.resetBaseVelocity, self.body, velocity, (rotation @ actuation.body_rates).tolist())
            self._call(p.applyExternalForce, self.body, -1, actuation.force.tolist(), position, p.WORLD_FRAME)
            self.battery = max(self.battery - self.battery_drain * self.dt, 0.0)
            if self.battery == 0.0:
                self.firmware.battery_empty()
        self._call(p.stepSimulation)
        self.time += self.dt
        self._look_below()
        new_velocity = np.array(self._call(p.getBaseVelocity, self.body)[0])
        self._acceleration = (new_velocity - np.asarray(velocity)) / self.dt
        self._truth = None

    def front_sonar_reading(self, half_angle, max_range):
        """What the forward sonar reads [m]: the distance from its mount (config front_sonar/xyz, in the
        body) to the nearest surface any of a bundle of rays inside its cone (``half_angle`` [rad])
        meets, the axis, two rings at half and the full half-angle; inf when none within
        ``max_range`` [m], min_range when nearer than it (REP 117's readings)."""
        truth = self.truth()
        origin = truth.position + truth.rotation @ self._front_sonar_mount
        rays = truth.rotation @ self._ray_bundle(half_angle).T  # (3, R) in the world
        ends = origin[None, :] + max_range * rays.T
        hits = self._call(pybullet.rayTestBatch, [origin.tolist()] * len(ends), ends.tolist())
        fractions = [hit[2] for hit in hits if hit[0] >= 0 and hit[0] != self.body]
        if not fractions:
            return float(np.inf)
        return max(float(min(fractions)) * max_range, self._front_sonar_min)

    def _ray_bundle(self, half_angle):
        """(R, 3) unit directions in the body: the axis (+x) and 8 rays at half and at the full angle."""
        if self._bundle_angle != half_angle:
            around = np.linspace(0.0, 2 * np.pi, 8, endpoint=False)
            rays = [[1.0, 0.0, 0.0]]
            for angle in (0.5 * half_angle, half_angle):
                rays += [[cos(angle), sin(angle) * cos(a), sin(angle) * sin(a)] for a in around]
            self._bundle, self._bundle_angle = np.array(rays), half_angle
        return self._bundle

    def _look_below(self):
        """What the downward sonar sees under the body, once a step (and once a placement)."""
        if self.map.obstacles:
            position, _ = self._call(pybullet.getBasePositionAndOrientation, self.body)
            self._below = float(self.map.surfaces.height_below([position[:2]])[0])

    def place(self, position, yaw):
        """Put the body at ``position`` [m] with heading ``yaw`` [rad], level and at rest (benchmarks,
        tests); the firmware keeps its flight state and holds the new altitude."""
        self.firmware.rpy[:] = (0.0, 0.0, float(yaw))
        self.firmware.yaw_rate = 0.0
        self.firmware.hold_altitude = float(position[2])
        self._call(pybullet.resetBasePositionAndOrientation, self.body, list(map(float, position)),
                   pybullet.getQuaternionFromEuler([0.0, 0.0, float(yaw)]))
        self._call(pybullet.resetBaseVelocity, self.body, [0, 0, 0], [0, 0, 0])
        self._acceleration = np.zeros(3)
        self._truth = None
        self._look_below()

    @property
    def state(self):
        return self.firmware.state

    # --- readings --------------------------------------------------------------------------
    def truth(self):
        """The body's true state now (DroneTruth)."""
        if self._truth is None:
            p = pybullet
            position, quaternion = self._call(p.getBasePositionAndOrientation, self.body)
            velocity, angular = self._call(p.getBaseVelocity, self.body)
            matrix = rotation_matrix(quaternion)
            self._truth = DroneTruth(np.array(position), rpy_from_quaternion(quaternion), np.array(quaternion), matrix,
                                     np.array(velocity), matrix.T @ np.array(angular), self._acceleration.copy())
        return self._truth

    def sensors(self):
        """Noisy readings for navdata, the IMU and the sonar, in SI units (see ``navdata_fields``):
        rpy [rad] and its quaternion, heading_velocity [m/s], altitude [m], angular_velocity [rad/s],
        specific_force [m/s^2], magnetic_field [mG], all in the body or heading frame; the yaw is
        relative to the start heading unless heading_reference is "world"."""
        truth = self.truth()
        dt = self.time - self._last_sensor_time
        self._last_sensor_time = self.time
        apply = self.noise.apply
        attitude = apply("attitude", truth.rpy[:2], dt)
        yaw = float(apply("yaw", truth.rpy[2:], dt)[0]) - self.heading_offset
        # the downward sonar measures to what is below: an obstacle's top, else the floor
        altitude = float(apply("altitude", [truth.position[2] - self._below], dt)[0])
        rpy = np.array([attitude[0], attitude[1], wrap_angle(yaw)])
        return {
            "rpy": rpy,
            "quaternion": quaternion_from_rpy(*rpy),
            "heading_velocity": apply("velocity", truth.heading_velocity, dt),
            "altitude": max(altitude, 0.0),
            "angular_velocity": apply("gyro", truth.angular_velocity, dt),
            "specific_force": apply("accel", truth.specific_force, dt),
            "magnetic_field": truth.rotation.T @ EARTH_FIELD,
        }

    def navdata_fields(self, sensors):
        """ardrone_autonomy's Navdata fields and units (degrees, mm/s, mm, g, µs) from ``sensors``."""
        rpy_deg = np.degrees(sensors["rpy"])
        velocity_mm = sensors["heading_velocity"] * 1000.0
        accel_g = sensors["specific_force"] / GRAVITY
        mag = sensors["magnetic_field"]
        airborne = self.firmware.state not in (DroneState.LANDED, DroneState.EMERGENCY)
        motor = 180 if airborne else 0
        return {
            "batteryPercent": self.battery, "state": int(self.firmware.state),
            "magX": int(round(mag[0])), "magY": int(round(mag[1])), "magZ": int(round(mag[2])),
            "pressure": int(round(101325.0 - 12.0 * sensors["altitude"])), "temp": 250,
            "wind_speed": 0.0, "wind_angle": 0.0, "wind_comp_angle": 0.0,
            "rotX": rpy_deg[0], "rotY": rpy_deg[1], "rotZ": rpy_deg[2],
            "altd": int(round(sensors["altitude"] * 1000.0)),
            "vx": velocity_mm[0], "vy": velocity_mm[1], "vz": velocity_mm[2],
            "ax": accel_g[0], "ay": accel_g[1], "az": accel_g[2],
            "motor1": motor, "motor2": motor, "motor3": motor, "motor4": motor,
            "tags_count": 0, "tm": self.time * 1e6,
        }

    def sonar_reading(self, sensors):
        """What the downward sonar reads [m]: the altitude, clamped to its range (inf beyond it)."""
        low, high = self.sonar_range
        return float(np.inf) if sensors["altitude"] > high else max(sensors["altitude"], low)

    def _scene(self):
        if not self.codes_hidden:
            return self.scene
        if self._bare_scene is None:
            self._bare_scene = PlanarScene(self.map.walls, self.map.height, [], self.map.obstacles)
        return self._bare_scene

    def render(self, name):
        """The (H, W, 3) uint8 image of camera ``name`` now, by its configured renderer."""
        camera = self.cameras[name]
        truth = self.truth()
        if camera.renderer == "planar":
            return self._scene().render(camera, truth.position, truth.rotation)
        view, projection = camera.pybullet_matrices(pybullet, truth.position, truth.rotation)
        width, height = camera.calibration.width // camera.pixel_step, camera.calibration.height // camera.pixel_step
        _, _, rgba, _, _ = self._call(pybullet.getCameraImage, width, height, view, projection, shadow=0,
                                      renderer=pybullet.ER_TINY_RENDERER, flags=pybullet.ER_NO_SEGMENTATION_MASK)
        return camera.upsample(np.reshape(np.asarray(rgba, dtype=np.uint8), (height, width, 4))[:, :, :3].copy())


class Periodic:
    """Fires every 1/rate seconds of simulated time (sensors publish at their own rates)."""

    def __init__(self, rate):
        if not rate > 0:
            raise ValueError(f"rate must be positive, got {rate}")
        self.period = 1.0 / float(rate)
        self.next_time = 0.0

    def due(self, time):
        """True once per period; a late call fires once and schedules the next period from now."""
        if time + 1e-9 < self.next_time:
            return False
        self.next_time = max(self.next_time + self.period, time)
        return True


CAMERA_CHANNELS = ("front", "bottom")  # ardrone_autonomy's /ardrone/setcamchannel numbering


class CameraSelection:
    """Which camera /ardrone/image_raw carries: ``toggle`` (togglecam) and ``select`` (setcamchannel)."""

    def __init__(self, selected="front"):
        self.selected = settings.choice(selected, CAMERA_CHANNELS, "selected_camera")

    def toggle(self):
        self.selected = CAMERA_CHANNELS[1 - CAMERA_CHANNELS.index(self.selected)]
        return self.selected

    def select(self, channel):
        """Channel 0 front, 1 bottom; ValueError for any other."""
        if channel not in (0, 1):
            raise ValueError(f"camera channel must be 0 (front) or 1 (bottom), got {channel}")
        self.selected = CAMERA_CHANNELS[channel]
        return self.selected
