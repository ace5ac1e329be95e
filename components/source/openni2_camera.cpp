#include "components/source/openni2_camera.hpp"

#include <OpenNI.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <stdexcept>

namespace ptg::source {

namespace {

// OpenNI is one library-wide state (initialize/shutdown): every camera of the process holds it,
// and the last one to close shuts it down. This is the one place that wraps that global.
class Library {
 public:
  Library() {
    if (openni::OpenNI::initialize() != openni::STATUS_OK) {
      throw std::runtime_error(std::string("OpenNI2 did not initialise: ") +
                               openni::OpenNI::getExtendedError());
    }
  }
  ~Library() { openni::OpenNI::shutdown(); }
  Library(const Library&) = delete;
  Library& operator=(const Library&) = delete;

  static std::shared_ptr<Library> acquire() {
    static std::mutex mutex;
    static std::weak_ptr<Library> current;
    const std::lock_guard lock(mutex);
    auto library = current.lock();
    if (!library) {
      library = std::make_shared<Library>();
      current = library;
    }
    return library;
  }
};

// OpenNI's message, on one line: it comes with tabs and line breaks.
std::string reason() {
  std::string text = openni::OpenNI::getExtendedError();
  for (auto& c : text) {
    if (c == '\t' || c == '\n' || c == '\r') c = ' ';
  }
  const auto first = text.find_first_not_of(' ');
  const auto last = text.find_last_not_of(' ');
  return first == std::string::npos ? std::string("no reason given")
                                    : text.substr(first, last - first + 1);
}

// A frame's rows without the driver's padding.
void copy_rows(const openni::VideoFrameRef& frame, std::uint32_t row_bytes,
               std::vector<std::uint8_t>& out) {
  out.resize(static_cast<std::size_t>(row_bytes) * static_cast<std::size_t>(frame.getHeight()));
  const auto* rows = static_cast<const std::uint8_t*>(frame.getData());
  const auto stride = static_cast<std::size_t>(frame.getStrideInBytes());
  for (int v = 0; v < frame.getHeight(); ++v) {
    const auto row = static_cast<std::size_t>(v);
    std::memcpy(out.data() + row * row_bytes, rows + row * stride, row_bytes);
  }
}

}  // namespace

struct OpenNi2Camera::Impl {
  std::shared_ptr<Library> library = Library::acquire();
  openni::Device device;
  openni::VideoStream depth;
  openni::VideoStream colour;
  bool has_colour = false;
  int width = 640, height = 480;
  double hfov = 1.0144, vfov = 0.7898;  // Kinect v1, rad
  double fps = 30;

  ~Impl() {
    if (colour.isValid()) {
      colour.stop();
      colour.destroy();
    }
    if (depth.isValid()) {
      depth.stop();
      depth.destroy();
    }
    if (device.isValid()) device.close();
  }
};

OpenNi2Camera::OpenNi2Camera(const std::string& uri, bool colour, bool registration)
    : impl_(std::make_unique<Impl>()) {
  auto& d = *impl_;
  const bool is_file = uri.size() > 4 && uri.substr(uri.size() - 4) == ".oni";
  if (is_file && !std::filesystem::exists(uri)) {
    throw std::runtime_error(uri + ": no such .oni recording");
  }
  if (d.device.open(uri.empty() ? openni::ANY_DEVICE : uri.c_str()) != openni::STATUS_OK) {
    if (uri.empty()) {
      throw std::runtime_error("no OpenNI2 device found (" + reason() +
                               "): is it plugged in (lsusb), and may this user open it (udev "
                               "rules)? Drivers are in /usr/lib/x86_64-linux-gnu/OpenNI2/Drivers");
    }
    throw std::runtime_error(
        (is_file ? uri + ": not an OpenNI recording (" : "cannot open device " + uri + " (") +
        reason() + ")");
  }
  if (d.depth.create(d.device, openni::SENSOR_DEPTH) != openni::STATUS_OK) {
    throw std::runtime_error("the device has no depth stream: " + reason());
  }
  if (colour && d.device.hasSensor(openni::SENSOR_COLOR)) {
    d.has_colour = d.colour.create(d.device, openni::SENSOR_COLOR) == openni::STATUS_OK;
  }
  if (registration && d.has_colour &&
      d.device.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR)) {
    d.device.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR);
  }
  if (d.depth.start() != openni::STATUS_OK)
    throw std::runtime_error("depth stream did not start: " + reason());
  if (d.has_colour && d.colour.start() != openni::STATUS_OK) d.has_colour = false;
  const auto mode = d.depth.getVideoMode();
  d.width = mode.getResolutionX();
  d.height = mode.getResolutionY();
  d.fps = mode.getFps() > 0 ? mode.getFps() : 30;
  d.hfov = d.depth.getHorizontalFieldOfView();
  d.vfov = d.depth.getVerticalFieldOfView();
}

OpenNi2Camera::~OpenNi2Camera() = default;

double OpenNi2Camera::fps() const {
  return impl_->fps;
}

msg::CameraInfo OpenNi2Camera::camera_info() const {
  const auto& d = *impl_;
  msg::CameraInfo info;
  info.width(static_cast<std::uint32_t>(d.width));
  info.height(static_cast<std::uint32_t>(d.height));
  const double fx = d.width / 2.0 / std::tan(d.hfov / 2);
  const double fy = d.height / 2.0 / std::tan(d.vfov / 2);
  info.k() = {fx, 0, (d.width - 1) / 2.0, 0, fy, (d.height - 1) / 2.0, 0, 0, 1};
  info.distortion_model("none");
  return info;
}

std::optional<OpenNiFrames> OpenNi2Camera::read(std::chrono::milliseconds timeout) {
  auto& d = *impl_;
  openni::VideoStream* streams[] = {&d.depth};
  int ready = -1;
  if (openni::OpenNI::waitForAnyStream(streams, 1, &ready, static_cast<int>(timeout.count())) !=
      openni::STATUS_OK) {
    return std::nullopt;
  }
  OpenNiFrames out;
  openni::VideoFrameRef frame;
  if (d.depth.readFrame(&frame) == openni::STATUS_OK && frame.isValid() &&
      frame.getVideoMode().getPixelFormat() == openni::PIXEL_FORMAT_DEPTH_1_MM) {
    auto m = std::make_shared<msg::DepthImage>();
    m->width(static_cast<std::uint32_t>(frame.getWidth()));
    m->height(static_cast<std::uint32_t>(frame.getHeight()));
    m->step(static_cast<std::uint32_t>(frame.getWidth() * 2));
    m->encoding("16UC1");
    m->depth_scale(0.001F);
    copy_rows(frame, m->step(), m->data());
    out.depth = std::move(m);
  }
  if (d.has_colour && d.colour.readFrame(&frame) == openni::STATUS_OK && frame.isValid() &&
      frame.getVideoMode().getPixelFormat() == openni::PIXEL_FORMAT_RGB888) {
    auto m = std::make_shared<msg::Image>();
    m->width(static_cast<std::uint32_t>(frame.getWidth()));
    m->height(static_cast<std::uint32_t>(frame.getHeight()));
    m->step(static_cast<std::uint32_t>(frame.getWidth() * 3));
    m->encoding("rgb8");
    copy_rows(frame, m->step(), m->data());
    out.colour = std::move(m);
  }
  if (!out.depth && !out.colour) return std::nullopt;
  return out;
}

}  // namespace ptg::source
