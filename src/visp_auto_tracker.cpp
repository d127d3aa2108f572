// visp_auto_tracker: lagadic's visp_auto_tracker for the bottom camera, on Debian's ViSP 3.5 + libzbar.
//
// Same node name, topics and parameters as lagadic/vision_visp's visp_auto_tracker (ROS 1):
//   subscribes  ~image_raw, ~camera_info (synchronised; remap them to the camera)
//   publishes   ~object_position (PoseStamped: the code in the camera frame, cMo),
//               ~object_position_covariance, ~code_message (String, "" when not tracking),
//               ~status (Int8: 0 waiting for input, 1 detect flashcode, 3 track model,
//               4 re-detect flashcode after a loss)
//   parameters  ~model_path, ~model_name (<model_name>.cfg: flashcode-coordinates, the code's four
//               corners in its object frame; <model_name>.cao: the printed square the model-based
//               tracker follows), ~tracker_config_path (overrides the .cfg), ~code_message (track
//               only this payload; empty = any), ~tracker_ref_frame (frame_id of the poses; default
//               "/map" as lagadic's, set it to the camera frame), ~debug_display (no display here),
//               ~max_projection_error, ~refine_projection_error [deg], ~max_refine_shift [m],
//               ~max_refine_turn [deg] (when the model-based tracker's pose is trusted),
//               ~max_frames_without_code (how long the square is followed with no zbar decode: it
//               can slide onto a neighbouring code, whose payload differs).
// Debian's ViSP has no zbar, so QR codes are found and decoded with libzbar; ViSP computes the pose
// from the corners (vpPose) and tracks the code's square between detections (vpMbGenericTracker).
// Unlike lagadic's, a pose is published only while the code is tracked.
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <message_filters/subscriber.h>
#include <message_filters/time_synchronizer.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/Int8.h>
#include <std_msgs/String.h>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImageConvert.h>
#include <visp3/core/vpPixelMeterConversion.h>
#include <visp3/core/vpQuaternionVector.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/mbt/vpMbGenericTracker.h>
#include <visp3/vision/vpPose.h>
#include <zbar.h>

namespace
{
enum Status : int8_t
{
  WAITING_FOR_INPUT = 0,
  DETECT_FLASHCODE = 1,
  TRACK_MODEL = 3,
  REDETECT_FLASHCODE = 4,
};

// zbar gives a QR code's corners top-left, bottom-left, bottom-right, top-right, on pixel edges.
const double kPixelEdgeToCentre = -0.5;

struct Detection
{
  std::string message;
  std::vector<vpImagePoint> corners;
};

// The flashcode-coordinates of a visp_auto_tracker .cfg file: 4 corners x (X, Y, Z) [m].
std::vector<vpPoint> readFlashcodeCoordinates(const std::string &path)
{
  std::ifstream file(path.c_str());
  if (!file)
    throw std::runtime_error("cannot read tracker configuration " + path);
  std::vector<double> values;
  std::string line;
  while (std::getline(file, line))
  {
    const std::string key = "flashcode-coordinates=";
    const std::size_t at = line.find(key);
    if (line.empty() || line[0] == '#' || at == std::string::npos)
      continue;
    values.push_back(std::stod(line.substr(at + key.size())));
  }
  if (values.size() != 12)
    throw std::runtime_error(path + ": expected 4 flashcode-coordinates points (12 values), got " +
                             std::to_string(values.size()));
  std::vector<vpPoint> points;
  for (int i = 0; i < 4; ++i)
    points.push_back(vpPoint(values[3 * i], values[3 * i + 1], values[3 * i + 2]));
  return points;
}

void toGrey(const sensor_msgs::Image &image, vpImage<unsigned char> &grey)
{
  grey.resize(image.height, image.width);
  const unsigned int pixels = image.width * image.height;
  if (image.encoding == "mono8" && image.step == image.width)
    std::copy(image.data.begin(), image.data.begin() + pixels, grey.bitmap);
  else if (image.encoding == "rgb8" && image.step == 3 * image.width)
    vpImageConvert::RGBToGrey(const_cast<unsigned char *>(image.data.data()), grey.bitmap, pixels);
  else if (image.encoding == "bgr8" && image.step == 3 * image.width)
    vpImageConvert::BGRToGrey(const_cast<unsigned char *>(image.data.data()), grey.bitmap, image.width,
                              image.height);
  else
    throw std::runtime_error("unsupported image encoding " + image.encoding + " (mono8, rgb8, bgr8)");
}
}  // namespace

class AutoTracker
{
public:
  AutoTracker()
    : private_("~"), image_sub_(private_, "image_raw", 1), info_sub_(private_, "camera_info", 1),
      sync_(image_sub_, info_sub_, 5), tracker_(1, vpMbGenericTracker::EDGE_TRACKER), status_(WAITING_FOR_INPUT)
  {
    std::string model_path, model_name, config_path;
    private_.param<std::string>("model_path", model_path, "");
    private_.param<std::string>("model_name", model_name, "pattern");
    private_.param<std::string>("tracker_config_path", config_path, "");
    private_.param<std::string>("code_message", wanted_message_, "");
    private_.param<std::string>("tracker_ref_frame", ref_frame_, "/map");
    private_.param<double>("max_projection_error", max_projection_error_, 25.0);
    private_.param<double>("refine_projection_error", refine_projection_error_, 10.0);
    private_.param<double>("max_refine_shift", max_refine_shift_, 0.05);
    private_.param<int>("max_frames_without_code", max_frames_without_code_, 15);
    private_.param<double>("max_refine_turn", max_refine_turn_, 15.0);
    bool debug_display;
    private_.param<bool>("debug_display", debug_display, false);
    if (debug_display)
      ROS_WARN("visp_auto_tracker: debug_display is not available here (headless); ignored");
    if (config_path.empty())
      config_path = model_path + "/" + model_name + ".cfg";
    corners_ = readFlashcodeCoordinates(config_path);
    tracker_.loadModel(model_path + "/" + model_name + ".cao");
    vpMe me;
    me.setMaskSize(5);
    me.setMaskNumber(180);
    me.setRange(8);
    me.setThreshold(10000);
    me.setMu1(0.5);
    me.setMu2(0.5);
    me.setSampleStep(4);
    tracker_.setMovingEdge(me);
    tracker_.setAngleAppear(vpMath::rad(89));     // a flat model seen from any side
    tracker_.setAngleDisappear(vpMath::rad(89));
    tracker_.setNearClippingDistance(0.01);
    tracker_.setProjectionErrorComputation(true);
    tracker_.setCovarianceComputation(true);
    scanner_.set_config(zbar::ZBAR_NONE, zbar::ZBAR_CFG_ENABLE, 0);
    scanner_.set_config(zbar::ZBAR_QRCODE, zbar::ZBAR_CFG_ENABLE, 1);

    pose_pub_ = private_.advertise<geometry_msgs::PoseStamped>("object_position", 1);
    covariance_pub_ = private_.advertise<geometry_msgs::PoseWithCovarianceStamped>("object_position_covariance", 1);
    message_pub_ = private_.advertise<std_msgs::String>("code_message", 1);
    status_pub_ = private_.advertise<std_msgs::Int8>("status", 1);
    sync_.registerCallback(boost::bind(&AutoTracker::onFrame, this, boost::placeholders::_1, boost::placeholders::_2));
    ROS_INFO("visp_auto_tracker: model %s/%s, poses in frame '%s'", model_path.c_str(), model_name.c_str(),
             ref_frame_.c_str());
  }

private:
  // The code to follow: with several in view, the one nearest the image centre (wholly in view,
  // so the model-based tracker sees its whole square).
  bool detect(const vpImage<unsigned char> &grey, Detection &found)
  {
    zbar::Image image(grey.getWidth(), grey.getHeight(), "Y800", grey.bitmap, grey.getWidth() * grey.getHeight());
    scanner_.scan(image);
    double best = std::numeric_limits<double>::infinity();
    const double cu = grey.getWidth() / 2.0, cv = grey.getHeight() / 2.0;
    for (zbar::Image::SymbolIterator symbol = image.symbol_begin(); symbol != image.symbol_end(); ++symbol)
    {
      if (symbol->get_location_size() != 4 || (!wanted_message_.empty() && symbol->get_data() != wanted_message_))
        continue;
      Detection candidate;
      candidate.message = symbol->get_data();
      double u = 0.0, v = 0.0;
      for (int i = 0; i < 4; ++i)
      {
        candidate.corners.push_back(vpImagePoint(symbol->get_location_y(i) + kPixelEdgeToCentre,
                                                 symbol->get_location_x(i) + kPixelEdgeToCentre));
        u += symbol->get_location_x(i) / 4.0;
        v += symbol->get_location_y(i) / 4.0;
      }
      const double distance = std::hypot(u - cu, v - cv);
      if (distance < best)
      {
        best = distance;
        found = candidate;
      }
    }
    image.set_data(NULL, 0);  // the buffer belongs to grey
    return std::isfinite(best);
  }

  vpHomogeneousMatrix poseFromCorners(const Detection &found, vpMatrix &covariance)
  {
    vpPose pose;
    for (std::size_t i = 0; i < 4; ++i)
    {
      vpPoint point = corners_[i];
      double x, y;
      vpPixelMeterConversion::convertPoint(camera_, found.corners[i], x, y);
      point.set_x(x);
      point.set_y(y);
      pose.addPoint(point);
    }
    pose.setCovarianceComputation(true);
    vpHomogeneousMatrix cMo;
    pose.computePose(vpPose::LAGRANGE_VIRTUAL_VS, cMo);
    covariance = pose.getCovarianceMatrix();
    return cMo;
  }

  void onFrame(const sensor_msgs::ImageConstPtr &image, const sensor_msgs::CameraInfoConstPtr &info)
  {
    try
    {
      toGrey(*image, grey_);
    }
    catch (const std::exception &error)
    {
      ROS_WARN_THROTTLE(5.0, "visp_auto_tracker: %s", error.what());
      return;
    }
    if (info->K[0] <= 0 || info->K[4] <= 0)
    {
      ROS_WARN_THROTTLE(5.0, "visp_auto_tracker: camera_info has no focal length");
      return;
    }
    camera_.initPersProjWithoutDistortion(info->K[0], info->K[4], info->K[2], info->K[5]);
    tracker_.setCameraParameters(camera_);

    Detection found;
    vpMatrix covariance(6, 6, 0.0);
    bool tracked = false;
    const bool decoded = detect(grey_, found);
    if (decoded)
    {
      cMo_ = poseFromCorners(found, covariance);
      message_ = found.message;
      try
      {
        // zbar's corners are good to a pixel; the printed square's edges, followed to sub-pixel by
        // the model-based tracker from that pose, pin the orientation down better
        tracker_.initFromPose(grey_, cMo_);
        tracker_.track(grey_);
        vpHomogeneousMatrix refined;
        tracker_.getPose(refined);
        // keep the refinement only when it fits the edges and stays near the corners' pose (it can
        // slide onto a neighbouring code's square)
        const vpHomogeneousMatrix change = cMo_.inverse() * refined;
        const double moved = change.getTranslationVector().frobeniusNorm();
        const double turned = vpThetaUVector(change.getRotationMatrix()).getTheta();
        if (tracker_.getProjectionError() < refine_projection_error_ && moved < max_refine_shift_ &&
            turned < vpMath::rad(max_refine_turn_))
        {
          cMo_ = refined;
          covariance = tracker_.getCovarianceMatrix();
        }
        else
          tracker_.initFromPose(grey_, cMo_);
      }
      catch (const vpException &error)
      {
        ROS_WARN_THROTTLE(5.0, "visp_auto_tracker: cannot start the model tracker: %s", error.what());
      }
      tracked = true;
    }
    else if (status_ == TRACK_MODEL && frames_without_code_ < max_frames_without_code_)
    {
      // zbar lost the code (too far, blurred, cut by the image edge): follow its square
      try
      {
        tracker_.track(grey_);
        tracker_.getPose(cMo_);
        tracked = tracker_.getProjectionError() < max_projection_error_;
        covariance = tracker_.getCovarianceMatrix();
      }
      catch (const vpException &)
      {
        tracked = false;
      }
    }
    frames_without_code_ = decoded ? 0 : frames_without_code_ + 1;
    status_ = tracked ? TRACK_MODEL : (status_ == WAITING_FOR_INPUT || status_ == DETECT_FLASHCODE ?
                                         DETECT_FLASHCODE : REDETECT_FLASHCODE);
    if (!tracked)
      message_.clear();
    publish(image->header, tracked, covariance);
  }

  void publish(const std_msgs::Header &image_header, bool tracked, const vpMatrix &covariance)
  {
    std_msgs::Int8 status;
    status.data = status_;
    status_pub_.publish(status);
    std_msgs::String message;
    message.data = message_;
    message_pub_.publish(message);
    if (!tracked)
      return;
    geometry_msgs::PoseStamped pose;
    pose.header = image_header;
    pose.header.frame_id = ref_frame_;
    const vpTranslationVector t = cMo_.getTranslationVector();
    const vpQuaternionVector q(cMo_.getRotationMatrix());
    pose.pose.position.x = t[0];
    pose.pose.position.y = t[1];
    pose.pose.position.z = t[2];
    pose.pose.orientation.x = q.x();
    pose.pose.orientation.y = q.y();
    pose.pose.orientation.z = q.z();
    pose.pose.orientation.w = q.w();
    pose_pub_.publish(pose);
    geometry_msgs::PoseWithCovarianceStamped with_covariance;
    with_covariance.header = pose.header;
    with_covariance.pose.pose = pose.pose;
    for (unsigned int i = 0; i < 6 && i < covariance.getRows(); ++i)
      for (unsigned int j = 0; j < 6 && j < covariance.getCols(); ++j)
        with_covariance.pose.covariance[6 * i + j] = covariance[i][j];
    covariance_pub_.publish(with_covariance);
  }

  ros::NodeHandle private_;
  message_filters::Subscriber<sensor_msgs::Image> image_sub_;
  message_filters::Subscriber<sensor_msgs::CameraInfo> info_sub_;
  message_filters::TimeSynchronizer<sensor_msgs::Image, sensor_msgs::CameraInfo> sync_;
  ros::Publisher pose_pub_, covariance_pub_, message_pub_, status_pub_;
  vpMbGenericTracker tracker_;
  zbar::ImageScanner scanner_;
  vpCameraParameters camera_;
  vpImage<unsigned char> grey_;
  vpHomogeneousMatrix cMo_;
  std::vector<vpPoint> corners_;
  std::string wanted_message_, ref_frame_, message_;
  double max_projection_error_, refine_projection_error_, max_refine_shift_, max_refine_turn_;
  Status status_;
  int frames_without_code_ = 0, max_frames_without_code_;
};

int main(int argc, char **argv)
{
  ros::init(argc, argv, "visp_auto_tracker");
  try
  {
    AutoTracker tracker;
    ros::spin();
  }
  catch (const std::exception &error)
  {
    ROS_FATAL("visp_auto_tracker: %s", error.what());
    return 1;
  }
  return 0;
}
