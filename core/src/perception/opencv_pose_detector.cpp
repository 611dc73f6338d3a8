// The keypoint steps every backend shares (COCO-18 mapping, derived points, depth lift) and the OpenCV DNN backend.
// The backend is compiled when OpenCV's dnn headers are on the include path, i.e. when hs_core links OpenCV; without
// them the factory says so with an InputError and the shared steps still work.
#include "hs/perception/keypoint_detector.hpp"

#include "hs/common/error.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <system_error>
#include <utility>

#if __has_include(<opencv2/dnn.hpp>)
#define HS_HAVE_OPENCV_DNN 1
#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>
#else
#define HS_HAVE_OPENCV_DNN 0
#endif

namespace hs {

// ---- Shared steps --------------------------------------------------------------------------------------------------

namespace {

// COCO-18 part -> hs::Keypoint for the parts hs keeps; the derived hand and torso points are not in this table.
struct PartMapping {
  Coco18Part part;
  Keypoint keypoint;
};
constexpr PartMapping kCoco18ToKeypoint[] = {
    {Coco18Part::kNose, Keypoint::kNose},
    {Coco18Part::kNeck, Keypoint::kNeck},
    {Coco18Part::kRightShoulder, Keypoint::kRightShoulder},
    {Coco18Part::kRightElbow, Keypoint::kRightElbow},
    {Coco18Part::kRightWrist, Keypoint::kRightWrist},
    {Coco18Part::kLeftShoulder, Keypoint::kLeftShoulder},
    {Coco18Part::kLeftElbow, Keypoint::kLeftElbow},
    {Coco18Part::kLeftWrist, Keypoint::kLeftWrist},
    {Coco18Part::kRightHip, Keypoint::kRightHip},
    {Coco18Part::kLeftHip, Keypoint::kLeftHip},
};

bool detected(const SkeletonDetection::Point& p) {
  return p.confidence > 0.0f;
}

void derive_hand(SkeletonDetection& s, Keypoint elbow, Keypoint wrist, Keypoint hand) {
  const auto& e = s[elbow];
  const auto& w = s[wrist];
  if (!detected(e) || !detected(w)) return;
  s[hand].pixel = w.pixel + kHandBeyondWristFraction * (w.pixel - e.pixel);
  s[hand].confidence = std::min(e.confidence, w.confidence);
}

void derive_torso(SkeletonDetection& s) {
  const auto& neck = s[Keypoint::kNeck];
  if (!detected(neck)) return;
  Eigen::Vector2f hip_sum = Eigen::Vector2f::Zero();
  int hips = 0;
  float confidence = neck.confidence;
  for (const Keypoint k : {Keypoint::kRightHip, Keypoint::kLeftHip}) {
    if (!detected(s[k])) continue;
    hip_sum += s[k].pixel;
    confidence = std::min(confidence, s[k].confidence);
    ++hips;
  }
  if (hips == 0) return;
  s[Keypoint::kTorso].pixel = 0.5f * (neck.pixel + hip_sum / static_cast<float>(hips));
  s[Keypoint::kTorso].confidence = confidence;
}

// Median of `values` (reordered); the mean of the two middle values for an even count.
double median_of(std::vector<double>& values) {
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  const double upper = *mid;
  if (values.size() % 2 == 1) return upper;
  const double lower = *std::max_element(values.begin(), mid);
  return 0.5 * (lower + upper);
}

}  // namespace

SkeletonDetection skeleton_from_coco18(const std::array<HeatmapPeak, kNumCoco18Parts>& peaks, float threshold) {
  SkeletonDetection s;
  for (const auto& [part, keypoint] : kCoco18ToKeypoint) {
    const HeatmapPeak& peak = peaks[static_cast<std::size_t>(part)];
    // NaN peaks (a broken net) fail this test and count as not detected.
    if (!(peak.value >= threshold && peak.value > 0.0f)) continue;
    s[keypoint].pixel = peak.pixel;
    s[keypoint].confidence = peak.value;
  }
  derive_hand(s, Keypoint::kRightElbow, Keypoint::kRightWrist, Keypoint::kRightHand);
  derive_hand(s, Keypoint::kLeftElbow, Keypoint::kLeftWrist, Keypoint::kLeftHand);
  derive_torso(s);
  return s;
}

std::optional<Vec3> median_point_near(const PointCloud& cloud, const Eigen::Vector2f& pixel, int radius) {
  HS_ASSERT(cloud.points.size() == static_cast<std::size_t>(std::max(cloud.width, 0)) * std::max(cloud.height, 0),
            "an organised cloud has width x height points");
  if (!pixel.allFinite() || radius < 0 || cloud.width <= 0 || cloud.height <= 0) return std::nullopt;
  // Far-off pixels would overflow the int conversion; they have no depth anyway.
  const float limit = static_cast<float>(std::max(cloud.width, cloud.height) + radius + 1);
  if (std::abs(pixel.x()) > limit || std::abs(pixel.y()) > limit) return std::nullopt;
  const int u0 = static_cast<int>(std::lround(pixel.x()));
  const int v0 = static_cast<int>(std::lround(pixel.y()));
  const int u_begin = std::max(0, u0 - radius), u_end = std::min(cloud.width - 1, u0 + radius);
  const int v_begin = std::max(0, v0 - radius), v_end = std::min(cloud.height - 1, v0 + radius);
  std::array<std::vector<double>, 3> coordinates;
  for (int v = v_begin; v <= v_end; ++v) {
    for (int u = u_begin; u <= u_end; ++u) {
      const Eigen::Vector3f& p = cloud.at(u, v);
      if (!p.allFinite() || !(p.z() > 0.0f)) continue;
      for (int i = 0; i < 3; ++i) coordinates[static_cast<std::size_t>(i)].push_back(p[i]);
    }
  }
  if (coordinates[0].empty()) return std::nullopt;
  return Vec3(median_of(coordinates[0]), median_of(coordinates[1]), median_of(coordinates[2]));
}

void lift_keypoints(SkeletonDetection& skeleton, const PointCloud* aligned_depth, int radius) {
  if (aligned_depth != nullptr) skeleton.frame = aligned_depth->frame;
  for (auto& point : skeleton.points) {
    point.position = Vec3::Zero();
    if (!detected(point) || aligned_depth == nullptr) continue;
    if (const auto p = median_point_near(*aligned_depth, point.pixel, radius)) point.position = *p;
  }
}

// ---- The OpenCV DNN backend ----------------------------------------------------------------------------------------

namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const fs::path& file, std::string message) {
  throw InputError(SourcePlace{file.string()}, std::move(message));
}

[[noreturn]] void fail_setting(const char* setting, std::string message) {
  throw InputError(SourcePlace{std::string("pose detector setting '") + setting + "'"}, std::move(message));
}

std::string lower_extension(const fs::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string quoted_extension(const fs::path& file) {
  const std::string ext = lower_extension(file);
  return ext.empty() ? std::string("(no extension)") : "'" + ext + "'";
}

// The file must exist, be a regular non-empty file and open for reading; `role` says what it is for.
void require_readable_file(const fs::path& file, const char* role) {
  std::error_code ec;
  const fs::file_status status = fs::status(file, ec);
  if (ec || !fs::exists(status)) fail(file, std::string(role) + " not found");
  if (fs::is_directory(status)) fail(file, std::string(role) + " is a directory, expected a file");
  if (!fs::is_regular_file(status)) fail(file, std::string(role) + " is not a regular file");
  const auto size = fs::file_size(file, ec);
  if (ec) fail(file, std::string(role) + " cannot be read: " + ec.message());
  if (size == 0) fail(file, std::string(role) + " is empty");
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, std::string(role) + " cannot be opened for reading");
}

enum class ModelFormat { kCaffe, kCaffeWithoutWeights, kOnnx };

// Which importer the files need, after checking that they exist and belong together.
ModelFormat check_files(const OpenCvPoseConfig& config) {
  if (config.model.empty())
    fail_setting("model", "no pose model file given (a .caffemodel with its .prototxt, or .onnx)");
  const std::string ext = lower_extension(config.model);
  if (ext != ".caffemodel" && ext != ".onnx" && ext != ".prototxt") {
    fail(config.model, "unsupported pose model format " + quoted_extension(config.model) +
                           ": expected a .caffemodel (with its .prototxt as config) or an .onnx file");
  }
  require_readable_file(config.model, "pose model file");
  if (ext == ".onnx") {
    if (!config.config.empty()) fail(config.config, "an ONNX pose model takes no config file; leave config empty");
    return ModelFormat::kOnnx;
  }
  if (ext == ".prototxt") {
    if (!config.config.empty()) {
      fail(config.model,
           "a .prototxt is the Caffe config, not the weights: give the .caffemodel as model and the "
           ".prototxt as config");
    }
    return ModelFormat::kCaffeWithoutWeights;
  }
  if (config.config.empty()) fail(config.model, "a Caffe pose model needs its .prototxt as config");
  if (lower_extension(config.config) != ".prototxt") {
    fail(config.config, "unsupported Caffe config format " + quoted_extension(config.config) + ": expected .prototxt");
  }
  require_readable_file(config.config, "pose model config file");
  return ModelFormat::kCaffe;
}

void check_settings(const OpenCvPoseConfig& config) {
  if (config.layout != "coco18")
    fail_setting("layout", "unknown heatmap layout '" + config.layout + "': expected coco18");
  if (config.input_width < 8 || config.input_height < 8 || config.input_width > 4096 || config.input_height > 4096) {
    fail_setting("input size", "net input size " + std::to_string(config.input_width) + " x " +
                                   std::to_string(config.input_height) + " is outside 8..4096 pixels");
  }
  if (!(std::isfinite(config.threshold) && config.threshold >= 0.0)) {
    fail_setting("threshold", "heatmap threshold " + std::to_string(config.threshold) + " must be a number >= 0");
  }
  if (config.depth_window < 0 || config.depth_window > 50) {
    fail_setting("depth_window", "depth window half-size " + std::to_string(config.depth_window) + " is outside 0..50");
  }
}

}  // namespace

#if HS_HAVE_OPENCV_DNN

namespace {

void check_inputs(const ColorImage& image, const PointCloud* depth) {
  const std::size_t pixels = static_cast<std::size_t>(std::max(image.width, 0)) * std::max(image.height, 0);
  if (image.rgb.size() != pixels * 3) {
    throw InputError(SourcePlace{"colour image '" + image.frame + "'"},
                     std::to_string(image.width) + " x " + std::to_string(image.height) + " pixels need " +
                         std::to_string(pixels * 3) + " RGB bytes, got " + std::to_string(image.rgb.size()));
  }
  if (depth == nullptr) return;
  if (depth->width != image.width || depth->height != image.height ||
      depth->points.size() != static_cast<std::size_t>(depth->width) * std::max(depth->height, 0)) {
    throw InputError(SourcePlace{"depth cloud '" + depth->frame + "'"},
                     "is " + std::to_string(depth->width) + " x " + std::to_string(depth->height) + " with " +
                         std::to_string(depth->points.size()) + " points; the aligned colour image is " +
                         std::to_string(image.width) + " x " + std::to_string(image.height));
  }
}

// The OpenCV message without its "OpenCV(x.y) file:line: error: (code)" prefix, for an InputError.
std::string opencv_reason(const cv::Exception& e) {
  return e.err.empty() ? std::string(e.what()) : e.err;
}

// The strongest cell of one heatmap, refined to sub-cell precision by a parabola through it and its neighbours.
HeatmapPeak find_peak(const float* heatmap, int rows, int cols, float to_image_x, float to_image_y) {
  int best = 0;
  for (int i = 1; i < rows * cols; ++i) {
    if (heatmap[i] > heatmap[best]) best = i;
  }
  const int row = best / cols, col = best % cols;
  const float centre = heatmap[best];
  // Offset of the vertex of the parabola through (-1, before), (0, centre), (1, after), within half a cell.
  const auto refine = [centre](float before, float after) {
    const float curvature = before - 2.0f * centre + after;
    if (!(curvature < 0.0f)) return 0.0f;
    return std::clamp(0.5f * (before - after) / curvature, -0.5f, 0.5f);
  };
  float x = static_cast<float>(col), y = static_cast<float>(row);
  if (col > 0 && col < cols - 1) x += refine(heatmap[best - 1], heatmap[best + 1]);
  if (row > 0 && row < rows - 1) y += refine(heatmap[best - cols], heatmap[best + cols]);
  // Cell centres to pixel centres: cell i covers image pixels [i, i + 1) * scale.
  HeatmapPeak peak;
  peak.pixel = {(x + 0.5f) * to_image_x - 0.5f, (y + 0.5f) * to_image_y - 0.5f};
  peak.value = centre;
  return peak;
}

class OpenCvPoseDetector final : public KeypointDetector {
 public:
  OpenCvPoseDetector(OpenCvPoseConfig config, ModelFormat format) : config_(std::move(config)) {
    load(format);
    check_output();
  }

  std::string name() const override {
    return "opencv-dnn " + config_.layout + " (" + config_.model.filename().string() + ")";
  }

  std::optional<SkeletonDetection> detect(const ColorImage& image, const PointCloud* aligned_depth) override {
    check_inputs(image, aligned_depth);
    if (image.empty()) return std::nullopt;
    // cv::Mat wants a mutable pointer; blobFromImage only reads it.
    const cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.rgb.data()));
    cv::Mat heatmaps;
    try {
      const cv::Mat blob = cv::dnn::blobFromImage(rgb, 1.0 / 255.0, cv::Size(config_.input_width, config_.input_height),
                                                  cv::Scalar(), config_.bgr_input, false, CV_32F);
      net_.setInput(blob);
      heatmaps = net_.forward(output_name_);
    } catch (const cv::Exception& e) {
      fail(config_.model, "the pose net failed on a " + std::to_string(image.width) + " x " +
                              std::to_string(image.height) + " image: " + opencv_reason(e));
    }
    if (heatmaps.dims != 4 || heatmaps.size[1] < kNumCoco18Parts || heatmaps.type() != CV_32F) {
      fail(config_.model, "the pose net's output is not N x C x H x W float heatmaps with at least " +
                              std::to_string(kNumCoco18Parts) + " channels");
    }
    const int rows = heatmaps.size[2], cols = heatmaps.size[3];
    const float to_image_x = static_cast<float>(image.width) / static_cast<float>(cols);
    const float to_image_y = static_cast<float>(image.height) / static_cast<float>(rows);
    std::array<HeatmapPeak, kNumCoco18Parts> peaks;
    for (int c = 0; c < kNumCoco18Parts; ++c) {
      peaks[static_cast<std::size_t>(c)] = find_peak(heatmaps.ptr<float>(0, c), rows, cols, to_image_x, to_image_y);
    }
    SkeletonDetection skeleton = skeleton_from_coco18(peaks, static_cast<float>(config_.threshold));
    const bool any = std::any_of(skeleton.points.begin(), skeleton.points.end(), detected);
    if (!any) return std::nullopt;
    skeleton.stamp = image.stamp;
    skeleton.arrival = image.stamp;
    skeleton.frame = image.frame;
    lift_keypoints(skeleton, aligned_depth, config_.depth_window);
    return skeleton;
  }

 private:
  void load(ModelFormat format) {
    const fs::path& blamed = format == ModelFormat::kCaffe ? config_.config : config_.model;
    try {
      switch (format) {
        case ModelFormat::kOnnx:
          net_ = cv::dnn::readNetFromONNX(config_.model.string());
          break;
        case ModelFormat::kCaffeWithoutWeights:
          net_ = cv::dnn::readNetFromCaffe(config_.model.string());
          break;
        case ModelFormat::kCaffe:
          net_ = cv::dnn::readNetFromCaffe(config_.config.string(), config_.model.string());
          break;
      }
    } catch (const cv::Exception& e) {
      // OpenCV names the file it could not parse; blame that one (the .prototxt or the weights).
      const std::string reason = opencv_reason(e);
      const bool weights = format == ModelFormat::kCaffe && reason.find(config_.model.string()) != std::string::npos;
      fail(weights ? config_.model : blamed, "not a pose net OpenCV can read: " + reason);
    }
    if (net_.empty()) fail(blamed, "OpenCV read no layers from this pose net");
    net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  }

  // The heatmaps are the output of the net's last layer (what Net::forward() returns by default); check their shape
  // for the configured input size without running the net.
  void check_output() {
    const std::vector<std::string> layers = net_.getLayerNames();
    if (layers.empty()) fail(config_.model, "the pose net has no layers");
    output_name_ = layers.back();
    std::vector<cv::dnn::MatShape> in_shapes, out_shapes;
    try {
      net_.getLayerShapes(cv::dnn::MatShape{1, 3, config_.input_height, config_.input_width},
                          net_.getLayerId(output_name_), in_shapes, out_shapes);
    } catch (const cv::Exception& e) {
      fail(config_.model, "the pose net cannot take a 3 x " + std::to_string(config_.input_height) + " x " +
                              std::to_string(config_.input_width) + " input: " + opencv_reason(e));
    }
    if (out_shapes.empty() || out_shapes.front().size() != 4) {
      fail(config_.model, "the pose net's output '" + output_name_ + "' is not N x C x H x W heatmaps");
    }
    const int channels = out_shapes.front()[1];
    if (channels < kNumCoco18Parts) {
      fail(config_.model, "the pose net's output '" + output_name_ + "' has " + std::to_string(channels) +
                              " channels; the " + config_.layout + " layout needs at least " +
                              std::to_string(kNumCoco18Parts) + " heatmaps");
    }
  }

  OpenCvPoseConfig config_;
  cv::dnn::Net net_;
  std::string output_name_;
};

}  // namespace

bool opencv_pose_backend_available() {
  return true;
}

std::unique_ptr<KeypointDetector> make_opencv_pose_detector(const OpenCvPoseConfig& config) {
  check_settings(config);
  const ModelFormat format = check_files(config);
  return std::make_unique<OpenCvPoseDetector>(config, format);
}

#else  // !HS_HAVE_OPENCV_DNN

bool opencv_pose_backend_available() {
  return false;
}

std::unique_ptr<KeypointDetector> make_opencv_pose_detector(const OpenCvPoseConfig& config) {
  check_settings(config);
  check_files(config);
  fail(config.model,
       "this build of handover-studio has no OpenCV DNN backend (OpenCV was not found when it was "
       "built); install libopencv-dev and rebuild");
}

#endif  // HS_HAVE_OPENCV_DNN

}  // namespace hs
