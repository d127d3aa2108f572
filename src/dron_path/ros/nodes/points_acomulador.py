"""points_acomulador (§3.8, §4.4): holds the map, marks what the sonar sees, serves poses.

Parameters: ~map (a shipped map's name or a file), ~frame_id (the map's frame) and ~cone_rate [Hz]
(config/nodes.yaml); config/coverage.yaml's sections, among them ~sonar/{half_angle,range,
max_incidence} [rad, m] and ~recommend/{depth,standoff} [hops, m].
Publishes (latched): ~cloud (PointCloud2, rgb green = seen, red = unseen), ~coverage (Float32,
fraction seen), ~markers (MarkerArray: walls, obstacles, checked poses, the sonar cone at the last one).
Services: ~check_pose (dron_path/CheckPose), ~recommend_pose (dron_path/RecommendPose),
~reset (std_srvs/Trigger).  With odometry/filtered arriving, ~drone_cone (Marker) shows the sonar
cone at the drone's estimated pose, ~cone_rate [Hz] times a second.
"""
import numpy as np
import rospy
from geometry_msgs.msg import Point
from nav_msgs.msg import Odometry
from sensor_msgs.msg import PointCloud2, PointField
from std_msgs.msg import ColorRGBA, Float32
from std_srvs.srv import Trigger, TriggerResponse
from visualization_msgs.msg import Marker, MarkerArray

from dron_path import settings
from dron_path.coverage.coverage import Coverage, PoseInObstacle
from dron_path.coverage.display import seen_colours, wall_faces, wall_outline
from dron_path.coverage.sonar import sonar_cone_mesh
from dron_path.poses import require_inside
from dron_path.ros import node
from dron_path.ros.conversions import PoseInFrame, pose_of
from dron_path.ros.messages import pose_msg, pose_stamped
from dron_path.ros.publisher import Publisher
from dron_path.srv import CheckPose, CheckPoseResponse, RecommendPose, RecommendPoseResponse, SetSeen, SetSeenResponse
from dron_path.world.maps import load_map

CLOUD_FIELDS = [PointField(name, offset, PointField.FLOAT32, 1) for name, offset in
                (("x", 0), ("y", 4), ("z", 8), ("rgb", 12))]


# every section of config/coverage.yaml (the map node reads its sonar and recommend sections; a
# user's coverage file, loaded whole, is taken as it is)
PARAMETERS = settings.Parameters("points_acomulador", files=[("coverage.yaml", None)])


class PointsAcomulador:
    def __init__(self, config):
        self.frame_id = config["frame_id"]
        coverage_map = load_map(config["map"])
        self.coverage = Coverage.from_config(coverage_map, config)
        self.checked = []
        self.cloud_pub = Publisher("~cloud", PointCloud2, queue_size=1, latch=True)
        self.coverage_pub = Publisher("~coverage", Float32, queue_size=1, latch=True)
        self.markers_pub = Publisher("~markers", MarkerArray, queue_size=1, latch=True)
        rospy.Service("~check_pose", CheckPose, self.check_pose)
        rospy.Service("~recommend_pose", RecommendPose, self.recommend_pose)
        rospy.Service("~reset", Trigger, self.reset)
        rospy.Service("~set_seen", SetSeen, self.set_seen)
        self.in_frame = PoseInFrame(self.frame_id)
        self.cone_pub = Publisher("~drone_cone", Marker, queue_size=1)
        self.cone_period = 1.0 / config["cone_rate"]
        self.last_cone = -float("inf")
        rospy.Subscriber("odometry/filtered", Odometry, self.on_odometry, queue_size=1)
        rospy.loginfo("points_acomulador: map %s, %d points, frame %s", coverage_map.name, len(coverage_map),
                      self.frame_id)
        self.publish()

    def _pose_in_map(self, stamped):
        if stamped.header.frame_id not in ("", self.frame_id):
            raise rospy.ServiceException(f"pose is in frame '{stamped.header.frame_id}', expected '{self.frame_id}'")
        try:
            pose = pose_of(stamped.pose)
            require_inside(pose, self.coverage.map.bounds)
        except ValueError as error:
            raise rospy.ServiceException(str(error)) from None
        return pose

    def on_odometry(self, odometry):
        """The sonar cone at the drone's estimated pose, at most cone_rate times a second."""
        now = rospy.get_time()
        if now - self.last_cone < self.cone_period or self.cone_pub.get_num_connections() == 0:
            return
        self.last_cone = now
        try:
            pose = self.in_frame.odometry(odometry)
        except ValueError as error:  # FrameError too
            rospy.logwarn_throttle(10.0, f"points_acomulador: no cone at the drone: {error}")
            return
        cone = self._marker(rospy.Time.now(), "drone_cone", Marker.TRIANGLE_LIST, (1.0, 0.5, 0.0, 0.3), (1, 1, 1))
        cone.points = [Point(*v) for v in sonar_cone_mesh(pose, self.coverage.cone)]
        self.cone_pub.publish(cone)

    def check_pose(self, request):
        pose = self._pose_in_map(request.pose)
        try:
            new = len(self.coverage.mark(pose))
        except PoseInObstacle as error:  # refused, as the mission's own mark refuses it
            raise rospy.ServiceException(str(error)) from None
        self.checked.append(pose)
        self.publish()
        seen = int(np.count_nonzero(self.coverage.seen))
        return CheckPoseResponse(new_points=new, seen_points=seen, coverage=self.coverage.fraction)

    def recommend_pose(self, _request):
        pose = self.coverage.recommend()
        if pose is None:
            return RecommendPoseResponse(found=False)
        return RecommendPoseResponse(found=True, pose=pose_stamped(pose, self.frame_id),
                                     new_points=int(self.coverage.new_points(pose)))

    def set_seen(self, request):
        """The mission's seen set, whole: the mirror brought back after a respawn or a resume."""
        try:
            self.coverage.assign_seen(np.frombuffer(bytes(request.seen), dtype=np.uint8) != 0)
        except ValueError as error:
            return SetSeenResponse(success=False, message=str(error), seen_points=self._seen_count(),
                                   coverage=self.coverage.fraction)
        self.publish()
        return SetSeenResponse(success=True, message="seen set replaced", seen_points=self._seen_count(),
                               coverage=self.coverage.fraction)

    def _seen_count(self):
        return int(np.count_nonzero(self.coverage.seen))

    def reset(self, _request):
        self.coverage.reset()
        self.checked = []
        self.publish()
        return TriggerResponse(success=True, message="every point marked unseen")

    def publish(self):
        stamp = rospy.Time.now()
        points = self.coverage.map.points
        rows = np.empty((len(points), 4), dtype=np.float32)
        rows[:, :3] = points
        rows[:, 3] = seen_colours(self.coverage.seen)
        cloud = PointCloud2(height=1, width=len(points), fields=CLOUD_FIELDS, is_bigendian=False,
                            point_step=16, row_step=16 * len(points), is_dense=True, data=rows.tobytes())
        cloud.header.frame_id, cloud.header.stamp = self.frame_id, stamp
        self.cloud_pub.publish(cloud)
        self.coverage_pub.publish(Float32(self.coverage.fraction))
        self.markers_pub.publish(self._markers(stamp))

    def _marker(self, stamp, namespace, kind, rgba, scale):
        marker = Marker(ns=namespace, id=0, type=kind, action=Marker.ADD)
        marker.header.frame_id, marker.header.stamp = self.frame_id, stamp
        marker.pose.orientation.w = 1.0
        marker.scale.x, marker.scale.y, marker.scale.z = scale
        marker.color = ColorRGBA(*rgba)
        return marker

    def _markers(self, stamp):
        walls = self._marker(stamp, "walls", Marker.LINE_LIST, (0.6, 0.6, 0.6, 1.0), (0.03, 0, 0))
        walls.points = [Point(*v) for v in wall_outline(self.coverage.map.walls, self.coverage.map.height)]
        markers = [walls]
        for index, obstacle in enumerate(self.coverage.map.obstacles):  # pillars, partitions, tables
            faces = self._marker(stamp, "obstacles", Marker.TRIANGLE_LIST, (0.8, 0.45, 0.25, 0.8), (1, 1, 1))
            faces.id = index
            faces.points = [Point(*v) for v in wall_faces(obstacle.walls, obstacle.height)]
            markers.append(faces)
        for index, pose in enumerate(self.checked):
            arrow = self._marker(stamp, "checked_poses", Marker.ARROW, (0.1, 0.3, 0.9, 1.0), (0.4, 0.05, 0.05))
            arrow.id = index
            arrow.pose = pose_msg(pose)
            markers.append(arrow)
        cone = self._marker(stamp, "sonar_cone", Marker.TRIANGLE_LIST, (1.0, 0.8, 0.1, 0.35), (1, 1, 1))
        if self.checked:
            cone.points = [Point(*v) for v in sonar_cone_mesh(self.checked[-1], self.coverage.cone)]
        else:
            cone.action = Marker.DELETE
        markers.append(cone)
        return MarkerArray(markers)


def main():
    node.run("points_acomulador", PointsAcomulador, PARAMETERS)
