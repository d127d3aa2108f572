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
//               ~max_corner_error [px] (rms reprojection of zbar's corners above which the code's
//               pose is refused: a code cut by the frame's edge, a diverged solver),
//               ~max_frames_without_code (how long the square is followed with no zbar decode: it
//               can slide onto a neighbouring code, whose payload differs), ~roi_margin (zbar scans
//               the tracked code's projection grown by this fraction of its size first),
//               ~search_window [code sizes] (then, where the last code was small, the frame in
//               overlapping windows of this many times its side, from the centre out, else the whole
//               frame; 0 = the whole frame always, as lagadic's),
//               ~timing_period [s of wall time]
//               (how often the cost per frame is logged; 0 = only at exit), ~code_size [m] and
//               ~model_code_size [m] (the map's printed codes and the model files' size: the model
//               is scaled by their ratio), ~fallback_camera (a camera_calibration file's contents:
//               the intrinsics used when the camera_info carries none).
// Debian's ViSP has no zbar, so QR codes are found and decoded with libzbar; ViSP computes the pose
// from the corners (vpPose) and tracks the code's square between detections (vpMbGenericTracker).
// Unlike lagadic's, a pose is published only while the code is tracked.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <unistd.h>
#include <iostream>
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
#include <visp3/core/vpMeterPixelConversion.h>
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
// The search's windows overlap by this many code sides: the bounding box of a square at any yaw is
// at most sqrt(2) = 1.41 sides wide, so every code lies wholly in one window, its quiet zone in part.
const double kWholeCode = 1.5;
// [px] the smallest side zbar decodes a version-1 code at (21 modules of 1.5 px): where a search
// that found nothing starts again
const double kSmallestCode = 32.0;
// a search that found nothing tries codes this much larger on the next frame
const double kSearchGrowth = 1.25;
// [px] codes this large leave room for few in the frame: the whole frame is scanned (as cheap as
// the windows there, and it needs no guess of their size), as lagadic's does
const double kWholeFrameCode = 64.0;
// whole-frame scans that find nothing before the windows look for small codes again (0.5 s at
// 60 fps: the drone may have climbed, or a crowd of codes hides them from the whole frame)
const int kWholeFrameTries = 30;

struct Detection
{
  std::string message;
  std::vector<vpImagePoint> corners;
};

// Wall time spent per stage of a frame, summed, for the periodic "ms per frame" line.
class StageTimes
{
public:
  using Clock = std::chrono::steady_clock;
  enum Stage
  {
    CONVERT,
    DECODE,
    POSE,
    REFINE,
    PUBLISH,
    STAGES
  };

  void add(Stage stage, Clock::time_point since)
  {
    seconds_[stage] += std::chrono::duration<double>(Clock::now() - since).count();
  }
  void searched(int windows)
  {
    ++searches_;
    windows_ += windows;
  }
  void frame(bool decoded, bool in_region, bool tracked)
  {
    ++frames_;
    decoded_ += decoded ? 1 : 0;
    in_region_ += in_region ? 1 : 0;
    tracked_ += tracked ? 1 : 0;
  }
  std::string report() const
  {
    static const char *names[STAGES] = { "convert", "decode", "pose", "refine", "publish" };
    std::ostringstream line;
    line.precision(3);
    double total = 0.0;
    for (double s : seconds_)
      total += s;
    const double per = frames_ ? 1e3 / frames_ : 0.0;
    line << frames_ << " frames, " << total * per << " ms per frame (";
    for (int i = 0; i < STAGES; ++i)
      line << (i ? ", " : "") << names[i] << " " << seconds_[i] * per;
    line << "); " << decoded_ << " decoded (" << in_region_ << " in the tracked code's region), " << tracked_
         << " with a pose; " << searches_ << " searches";
    if (searches_ && windows_)
      line << " (" << static_cast<double>(windows_) / searches_ << " windows each)";
    return line.str();
  }

private:
  double seconds_[STAGES] = {};
  long frames_ = 0, decoded_ = 0, in_region_ = 0, tracked_ = 0, searches_ = 0, windows_ = 0;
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
    refuseUnknownParameters();
    std::string model_path, model_name, config_path;
    private_.param<std::string>("model_path", model_path, "");
    private_.param<std::string>("model_name", model_name, "pattern");
    private_.param<std::string>("tracker_config_path", config_path, "");
    private_.param<std::string>("code_message", wanted_message_, "");
    private_.param<std::string>("tracker_ref_frame", ref_frame_, "/map");
    private_.param<double>("max_projection_error", max_projection_error_, 25.0);
    private_.param<double>("refine_projection_error", refine_projection_error_, 10.0);
    // zbar's corners place the code to about a centimetre; a refinement that moves it farther has
    // slid along the neighbouring codes' edges (seen at 5.8 cm with a 5 cm bound)
    private_.param<double>("max_refine_shift", max_refine_shift_, 0.02);
    private_.param<int>("max_frames_without_code", max_frames_without_code_, 15);
    private_.param<double>("max_refine_turn", max_refine_turn_, 15.0);
    private_.param<double>("roi_margin", roi_margin_, 0.5);
    private_.param<double>("search_window", search_window_, 2.5);
    if (search_window_ != 0.0 && !(search_window_ > kWholeCode))
    {
      std::ostringstream why;
      why << "~search_window must be 0 (the whole frame) or more than " << kWholeCode << " code sizes, got "
          << search_window_;
      throw std::runtime_error(why.str());
    }
    private_.param<double>("max_corner_error", max_corner_error_, 2.0);
    // a calibration in camera_calibration's format (config/cameras/bottom.yaml) for a camera_info without one
    private_.getParam("fallback_camera/camera_matrix/data", fallback_K_);
    double timing_period;
    private_.param<double>("timing_period", timing_period, 30.0);
    if (timing_period > 0)
      timing_timer_ = private_.createWallTimer(ros::WallDuration(timing_period),
                                              [this](const ros::WallTimerEvent &) { logTimes(); });
    bool debug_display;
    private_.param<bool>("debug_display", debug_display, false);
    if (debug_display)
      ROS_WARN("visp_auto_tracker: debug_display is not available here (headless); ignored");
    if (config_path.empty())
      config_path = model_path + "/" + model_name + ".cfg";
    corners_ = readFlashcodeCoordinates(config_path);
    // The printed size of the map's codes (the launch reads it from the map): the model files
    // describe model_code_size, so the symbol's corners and the tracked square scale by their ratio
    const double code_size = sizeParameter("code_size"), model_code_size = sizeParameter("model_code_size");
    if (code_size > 0 && model_code_size > 0 && std::abs(code_size - model_code_size) > 1e-9)
    {
      const double scale = code_size / model_code_size;
      for (vpPoint &corner : corners_)
        corner.setWorldCoordinates(corner.get_oX() * scale, corner.get_oY() * scale, corner.get_oZ() * scale);
      const std::string cao = scaledSquare(code_size);
      tracker_.loadModel(cao);
      std::remove(cao.c_str());
      ROS_INFO("visp_auto_tracker: codes of %.3f m (the model's %.3f m scaled)", code_size, model_code_size);
    }
    else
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

  ~AutoTracker()
  {
    logTimes();
  }

private:
  // Every key under ~ must be one this node reads (config/visp_auto_tracker.yaml): a misspelt key
  // would otherwise leave its default silently in force.
  void refuseUnknownParameters() const
  {
    static const std::vector<std::string> known = {
      "model_path", "model_name", "tracker_config_path", "code_message", "tracker_ref_frame", "debug_display",
      "max_projection_error", "refine_projection_error", "max_refine_shift", "max_refine_turn",
      "max_frames_without_code", "max_corner_error", "roi_margin", "search_window", "timing_period", "code_size",
      "model_code_size", "fallback_camera"
    };
    std::vector<std::string> names;
    ros::param::getParamNames(names);
    const std::string prefix = private_.getNamespace() + "/";
    for (const std::string &name : names)
    {
      if (name.compare(0, prefix.size(), prefix) != 0)
        continue;
      const std::string key = name.substr(prefix.size());
      if (std::find(known.begin(), known.end(), key.substr(0, key.find('/'))) == known.end())
        throw std::runtime_error("unknown parameter " + name + " (see config/visp_auto_tracker.yaml)");
    }
  }

  // A size parameter [m], a number or the text a launch file's command= left (0 when absent)
  double sizeParameter(const std::string &name) const
  {
    double value = 0.0;
    std::string text;
    if (private_.getParam(name, value))
      return value;
    if (private_.getParam(name, text))
      return std::stod(text);
    return 0.0;
  }

  // The printed square of side ``size`` as a .cao model (pattern.cao's layout), in a file of its own
  static std::string scaledSquare(double size)
  {
    char path[] = "/tmp/dron_path_code_XXXXXX";
    const int fd = mkstemp(path);
    if (fd < 0)
      throw std::runtime_error("cannot write the scaled code model");
    close(fd);
    const std::string cao = std::string(path) + ".cao";
    std::rename(path, cao.c_str());
    std::ofstream file(cao.c_str());
    const double h = size / 2;
    file << "V1\n4\n" << -h << " " << -h << " 0\n" << h << " " << -h << " 0\n" << h << " " << h << " 0\n"
         << -h << " " << h << " 0\n0\n0\n1\n4 0 3 2 1\n0\n0\n";
    return cao;
  }

  void logTimes() const
  {
    ROS_INFO("visp_auto_tracker: %s", times_.report().c_str());
  }

  // The tracked code's projection grown by roi_margin of its size, clipped to the image: where zbar
  // looks first.  False when no code is tracked or the region is most of the frame anyway.
  bool codeRegion(unsigned int width, unsigned int height, unsigned int &left, unsigned int &top,
                  unsigned int &right, unsigned int &bottom) const
  {
    if (status_ != TRACK_MODEL)
      return false;
    double u_min = width, u_max = 0.0, v_min = height, v_max = 0.0;
    for (vpPoint corner : corners_)
    {
      corner.project(cMo_);
      if (corner.get_Z() <= 0)
        return false;
      double u, v;
      vpMeterPixelConversion::convertPoint(camera_, corner.get_x(), corner.get_y(), u, v);
      u_min = std::min(u_min, u);
      u_max = std::max(u_max, u);
      v_min = std::min(v_min, v);
      v_max = std::max(v_max, v);
    }
    const double grow = roi_margin_ * std::max(u_max - u_min, v_max - v_min) + 8.0;
    left = static_cast<unsigned int>(std::max(0.0, std::floor(u_min - grow)));
    top = static_cast<unsigned int>(std::max(0.0, std::floor(v_min - grow)));
    right = static_cast<unsigned int>(std::min<double>(width, std::ceil(u_max + grow)));
    bottom = static_cast<unsigned int>(std::min<double>(height, std::ceil(v_max + grow)));
    return right > left + 16 && bottom > top + 16 && (right - left) * (bottom - top) < width * height / 2;
  }

  // Decode in the tracked code's region first (a quarter of the frame or less), then search the
  // frame: the same code as a full scan while it is in view, at a fraction of the cost.
  bool detectAnywhere(const vpImage<unsigned char> &grey, Detection &found, bool &in_region)
  {
    unsigned int left, top, right, bottom;
    in_region = false;
    if (codeRegion(grey.getWidth(), grey.getHeight(), left, top, right, bottom) &&
        detectIn(grey, left, top, right, bottom, found))
    {
      in_region = true;
      code_pixels_ = sidePixels(found);
      failed_whole_frames_ = 0;
      return true;
    }
    if (search_window_ <= 0.0)
      return detectIn(grey, 0, 0, grey.getWidth(), grey.getHeight(), found);
    if (code_pixels_ <= 0.0)
      code_pixels_ = kWholeFrameCode;  // no code seen yet: the whole frame first (a take-off sees big codes)
    if (code_pixels_ < kWholeFrameCode)
      return searchWindows(grey, found);
    if (detectIn(grey, 0, 0, grey.getWidth(), grey.getHeight(), found))
    {
      code_pixels_ = sidePixels(found);
      failed_whole_frames_ = 0;
      return true;
    }
    if (++failed_whole_frames_ >= kWholeFrameTries)
    {
      code_pixels_ = kSmallestCode;
      failed_whole_frames_ = 0;
    }
    return false;
  }

  // zbar on one rectangle of the frame (the whole frame without a copy)
  bool detectIn(const vpImage<unsigned char> &grey, unsigned int left, unsigned int top, unsigned int right,
                unsigned int bottom, Detection &found)
  {
    if (left == 0 && top == 0 && right == grey.getWidth() && bottom == grey.getHeight())
      return detect(grey.bitmap, grey.getWidth(), grey.getHeight(), grey.getWidth(), grey.getHeight(), 0, 0, found);
    const unsigned int width = right - left, height = bottom - top;
    region_.resize(width * height);  // keeps its capacity: no allocation once grown
    for (unsigned int row = 0; row < height; ++row)
      std::copy(grey[top + row] + left, grey[top + row] + right, region_.begin() + row * width);
    return detect(region_.data(), width, height, grey.getWidth(), grey.getHeight(), left, top, found);
  }

  // zbar's QR reader groups the finder patterns it sees into candidate codes: over a floor of codes
  // its time grows far faster than the codes in view (0.4 s a frame at 2 m over a 0.4 m grid, some
  // twenty codes, against 10 ms at 1 m).  So where codes are small (high up) the frame is searched
  // in square windows of search_window times the last code's side in pixels, overlapping so that a
  // code at any yaw lies wholly in one, from the centre out, up to the first that decodes: a few
  // codes each, 5-25 ms a frame at 1-2.5 m.  A search that finds nothing grows the size for the
  // next frame (the drone may have come down), up to the whole frame's kWholeFrameCode.
  bool searchWindows(const vpImage<unsigned char> &grey, Detection &found)
  {
    const double width = grey.getWidth(), height = grey.getHeight();
    code_pixels_ = std::max(code_pixels_, kSmallestCode);
    const double side = std::min(std::min(width, height), std::ceil(search_window_ * code_pixels_));
    const double stride = std::max(8.0, std::floor(side - kWholeCode * code_pixels_));
    search_windows_.clear();
    for (double u = 0.0;; u = std::min(u + stride, width - side))
    {
      for (double v = 0.0;; v = std::min(v + stride, height - side))
      {
        const double du = u + side / 2 - width / 2, dv = v + side / 2 - height / 2;
        search_windows_.push_back({ du * du + dv * dv, static_cast<unsigned int>(u), static_cast<unsigned int>(v) });
        if (v >= height - side)
          break;
      }
      if (u >= width - side)
        break;
    }
    std::sort(search_windows_.begin(), search_windows_.end(),
              [](const Window &a, const Window &b) { return a.distance < b.distance; });
    const unsigned int n = static_cast<unsigned int>(side);
    int tried = 0;
    for (const Window &window : search_windows_)
    {
      ++tried;
      if (detectIn(grey, window.left, window.top, window.left + n, window.top + n, found))
      {
        code_pixels_ = sidePixels(found);
        failed_whole_frames_ = 0;
        times_.searched(tried);
        return true;
      }
    }
    times_.searched(tried);
    code_pixels_ *= kSearchGrowth;
    return false;
  }

  // A decoded code's side in pixels: the mean of its quadrilateral's four edges
  static double sidePixels(const Detection &found)
  {
    double sum = 0.0;
    for (std::size_t i = 0; i < 4; ++i)
      sum += vpImagePoint::distance(found.corners[i], found.corners[(i + 1) % 4]);
    return sum / 4.0;
  }

  // The code to follow: with several in view, the one nearest the image centre (wholly in view,
  // so the model-based tracker sees its whole square).
  bool detect(unsigned char *pixels, unsigned int width, unsigned int height, unsigned int frame_width,
              unsigned int frame_height, unsigned int left, unsigned int top, Detection &found)
  {
    zbar::Image image(width, height, "Y800", pixels, width * height);
    scanner_.scan(image);
    double best = std::numeric_limits<double>::infinity();
    const double cu = frame_width / 2.0, cv = frame_height / 2.0;
    for (zbar::Image::SymbolIterator symbol = image.symbol_begin(); symbol != image.symbol_end(); ++symbol)
    {
      if (symbol->get_location_size() != 4 || (!wanted_message_.empty() && symbol->get_data() != wanted_message_))
        continue;
      double u = 0.0, v = 0.0;
      for (int i = 0; i < 4; ++i)
      {
        u += (symbol->get_location_x(i) + left) / 4.0;
        v += (symbol->get_location_y(i) + top) / 4.0;
      }
      const double distance = std::hypot(u - cu, v - cv);
      if (distance < best)
      {
        best = distance;
        found.message = symbol->get_data();
        found.corners.resize(4);
        for (int i = 0; i < 4; ++i)
          found.corners[i].set_ij(symbol->get_location_y(i) + top + kPixelEdgeToCentre,
                                  symbol->get_location_x(i) + left + kPixelEdgeToCentre);
      }
    }
    image.set_data(NULL, 0);  // the buffer is the caller's
    return std::isfinite(best);
  }

  // The code's pose from its four corners; false when no pose fits them (a degenerate quadrilateral
  // from a code cut by the image's edge, a solver that diverged): the reprojected corners must land
  // within max_corner_error px (rms) and the code in front of the camera.
  bool poseFromCorners(const Detection &found, vpHomogeneousMatrix &cMo, vpMatrix &covariance)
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
    // Lagrange's linear start, refined; Dementhon's when that does not fit (each can fail on a
    // near-degenerate square)
    for (vpPose::vpPoseMethodType method : { vpPose::LAGRANGE_VIRTUAL_VS, vpPose::DEMENTHON_VIRTUAL_VS })
    {
      try
      {
        pose.computePose(method, cMo);
      }
      catch (const vpException &)
      {
        continue;
      }
      const double rms_px = std::sqrt(pose.computeResidual(cMo) / 4.0) * camera_.get_px();
      const vpTranslationVector t = cMo.getTranslationVector();
      if (std::isfinite(rms_px) && rms_px <= max_corner_error_ && std::isfinite(t.frobeniusNorm()) && t[2] > 0)
      {
        covariance = pose.getCovarianceMatrix();
        return true;
      }
    }
    return false;
  }

  void onFrame(const sensor_msgs::ImageConstPtr &image, const sensor_msgs::CameraInfoConstPtr &info)
  {
    StageTimes::Clock::time_point start = StageTimes::Clock::now();
    try
    {
      toGrey(*image, grey_);
    }
    catch (const std::exception &error)
    {
      ROS_WARN_THROTTLE(5.0, "visp_auto_tracker: %s", error.what());
      return;
    }
    // the driver's calibration when it has one (its camera_info), else ours (~fallback_camera)
    const bool calibrated = info->K[0] > 0 && info->K[4] > 0;
    if (!calibrated && fallback_K_.size() != 9)
    {
      ROS_WARN_THROTTLE(5.0, "visp_auto_tracker: camera_info has no focal length and no ~fallback_camera is given");
      return;
    }
    if (!calibrated)
      ROS_WARN_ONCE("visp_auto_tracker: the camera_info is uncalibrated: using ~fallback_camera's (README, 'The camera')");
    const double *K = calibrated ? info->K.data() : fallback_K_.data();
    camera_.initPersProjWithoutDistortion(K[0], K[4], K[2], K[5]);
    tracker_.setCameraParameters(camera_);

    times_.add(StageTimes::CONVERT, start);

    start = StageTimes::Clock::now();
    Detection &found = found_;
    covariance_ = 0.0;
    vpMatrix &covariance = covariance_;
    bool tracked = false, in_region = false;
    bool decoded = detectAnywhere(grey_, found, in_region);
    times_.add(StageTimes::DECODE, start);
    start = StageTimes::Clock::now();
    vpHomogeneousMatrix from_corners;
    decoded = decoded && poseFromCorners(found, from_corners, covariance);
    if (decoded)
    {
      cMo_ = from_corners;
      message_ = found.message;
      times_.add(StageTimes::POSE, start);
      start = StageTimes::Clock::now();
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
    times_.add(StageTimes::REFINE, start);
    frames_without_code_ = decoded ? 0 : frames_without_code_ + 1;
    status_ = tracked ? TRACK_MODEL : (status_ == WAITING_FOR_INPUT || status_ == DETECT_FLASHCODE ?
                                         DETECT_FLASHCODE : REDETECT_FLASHCODE);
    if (!tracked)
      message_.clear();
    start = StageTimes::Clock::now();
    publish(image->header, tracked, covariance);
    times_.add(StageTimes::PUBLISH, start);
    times_.frame(decoded, in_region, tracked);
  }

  // In lagadic's order: the pose and its covariance, then the status, then the payload (a listener
  // pairing the two topics must not count on it: they arrive on separate connections)
  void publish(const std_msgs::Header &image_header, bool tracked, const vpMatrix &covariance)
  {
    if (tracked)
    {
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
    std_msgs::Int8 status;
    status.data = status_;
    status_pub_.publish(status);
    std_msgs::String message;
    message.data = message_;
    message_pub_.publish(message);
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
  std::vector<unsigned char> region_;  // the code's region, copied for zbar
  struct Window
  {
    double distance;  // of its centre from the frame's, squared [px^2]
    unsigned int left, top;
  };
  std::vector<Window> search_windows_;  // a search's windows (kept: no allocation per frame)
  double code_pixels_ = 0.0;           // the last decoded code's side [px]; the search's scale
  int failed_whole_frames_ = 0;        // whole-frame scans in a row that found nothing
  Detection found_;
  vpMatrix covariance_{ 6, 6, 0.0 };
  StageTimes times_;
  ros::WallTimer timing_timer_;
  vpHomogeneousMatrix cMo_;
  std::vector<vpPoint> corners_;
  std::vector<double> fallback_K_;  // row-major 3 x 3, empty without ~fallback_camera
  std::string wanted_message_, ref_frame_, message_;
  double max_projection_error_, refine_projection_error_, max_refine_shift_, max_refine_turn_, roi_margin_,
      max_corner_error_, search_window_;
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
    // straight to stderr: rosconsole's FATAL line is lost when the node exits this early
    std::cerr << "[FATAL] visp_auto_tracker: " << error.what() << std::endl;
    return 1;
  }
  return 0;
}
