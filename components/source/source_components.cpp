// Real data as streams: PCD files (source.pcd), image files (source.images) and OpenNI2
// devices or .oni recordings (source.openni2). Each runs on the host that has the data.
#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "components/api/component.hpp"
#include "components/api/registry.hpp"
#include "components/source/core/file_sequence.hpp"
#include "components/source/openni2_camera.hpp"
#include "components/source/readers.hpp"
#include "idl/fastdds/sensors.h"

namespace ptg::component {
namespace {

constexpr double kHeader = traffic::kHeaderBytes;

// Which file is due at each tick: at the rate given, or at the pace of the times in the files'
// names (PCL grabber recordings), looping or stopping at the end.
class FilePlayer {
 public:
  static constexpr TimeNs kMaxLagNs = 500'000'000;

  struct Due {
    const source::SequenceFile* file = nullptr;  // nullptr: none is due
    TimeNs stamp = 0;
  };

  FilePlayer(std::vector<source::SequenceFile> files, bool loop, bool use_names)
      : files_(std::move(files)), loop_(loop), use_names_(use_names && files_.front().taken_ns) {}

  // The file to send at this tick and its stamp: the tick, or, when timed by the names, the
  // instant the name gives on this lap, so that a late tick (a loaded host) does not shift the
  // recording's own spacing.
  Due due(TimeNs at) {
    if (!lap_origin_) lap_origin_ = at;
    if (next_ >= files_.size()) {
      if (!loop_) return {};
      next_ = 0;
      lap_origin_ = at;
    }
    if (!use_names_) return {&files_[next_++], at};
    TimeNs place = *lap_origin_ + *files_[next_].taken_ns;
    if (place > at) return {};
    // Far behind (fps below the recording's rate, a stalled host): the names' clock restarts
    // here rather than stamping ever older clouds that every reader would refuse as late.
    if (at - place > kMaxLagNs) {
      *lap_origin_ += at - place;
      place = at;
    }
    return {&files_[next_++], place};
  }
  bool finished() const { return !loop_ && next_ >= files_.size(); }
  std::size_t size() const { return files_.size(); }

 private:
  std::vector<source::SequenceFile> files_;
  bool loop_;
  bool use_names_;
  std::size_t next_ = 0;
  std::optional<TimeNs> lap_origin_;  // the tick the names' times count from on this lap
};

// What a file's stamp is: the tick, or the time in the file's name.
enum class Timing { kRate, kNames };

// The params of source.pcd and source.images (source.images has no timing: always kRate).
struct FileSourceParams {
  std::string path;
  double fps = 10.0;
  Timing timing = Timing::kRate;
  bool loop = true;
  std::string frame_id = "camera_optical";
};

// One file per due tick, as message M on output `port`. A bad file is skipped, not the stream:
// named in the log as an error. A single file looped over is read once and kept.
template <class M, M (*Read)(const std::filesystem::path&)>
class FileSource final : public Component {
 public:
  FileSource(Setup& setup, const FileSourceParams& p, Out<M> port,
             const std::vector<std::string>& extensions)
      : player_(source::list_sequence(p.path, extensions), p.loop, p.timing == Timing::kNames),
        port_(port),
        frame_(p.frame_id) {
    setup.every(period_of(p.fps), [this](TimeNs at, Context& ctx) { tick(at, ctx); });
  }

 private:
  void tick(TimeNs at, Context& ctx) {
    const auto [file, stamp] = player_.due(at);
    if (file == nullptr) {
      if (player_.finished() && !announced_) {
        ctx.log(LogLevel::kInfo, "sent all " + std::to_string(player_.size()) + " files");
        announced_ = true;
      }
      return;
    }
    try {
      if (player_.size() > 1 || !cached_) cached_ = std::make_shared<M>(Read(file->path));
      auto message = std::make_shared<M>(*cached_);
      message->header().stamp_ns(stamp);
      msgs::set_frame_id(*message, frame_);
      ctx.emit(port_, std::move(message));
    } catch (const std::exception& e) {
      ctx.log(LogLevel::kError, e.what());
    }
  }

  FilePlayer player_;
  Out<M> port_;
  std::string frame_;
  std::shared_ptr<M> cached_;
  bool announced_ = false;
};

using PcdFiles = FileSource<msg::PointCloud, &source::read_pcd>;
using ImageFiles = FileSource<msg::Image, &source::read_image>;

const ParamTable<FileSourceParams>& pcd_params() {
  using P = FileSourceParams;
  static const auto table =
      ParamTable<P>()
          .required("path", &P::path, "", "a .pcd file or a folder of them")
          .reads_file()
          .param("fps", &P::fps, "Hz", {0.1, 120}, "clouds per second (timing: rate)")
          .choice("timing", &P::timing, {{"rate", Timing::kRate}, {"names", Timing::kNames}},
                  "rate: fps; names: the times in PCL grabber file names "
                  "(frame_YYYYMMDDTHHMMSS.ffffff)")
          .flag("loop", &P::loop, "start over after the last file")
          .text("frame_id", &P::frame_id, {}, "frame id of the clouds");
  return table;
}

constexpr Out<msg::PointCloud> kCloud{"cloud"};

Contract source_pcd() {
  return Contract("source.pcd",
                  "PCD files as a point cloud stream: one file, or a folder in name order")
      .output(
          kCloud,
          [](const Params& params, const InputTraffic&) {
            const auto p = pcd_params().from(params);
            return Traffic{kHeader + 640.0 * 480 * 15, p.fps};  // a Kinect-size cloud
          },
          "xyz (+ rgb when the file has it), organized when the file is; stamp: the tick, or the "
          "time in the file name with timing: names")
      .params(pcd_params())
      .implementation(Factory([](Setup& setup) -> std::unique_ptr<Component> {
        return std::make_unique<PcdFiles>(setup, pcd_params().from(setup.params()), kCloud,
                                          std::vector<std::string>{".pcd"});
      }));
}
PTG_REGISTER_COMPONENT(source_pcd)

const ParamTable<FileSourceParams>& images_params() {
  using P = FileSourceParams;
  static const auto table =
      ParamTable<P>()
          .required("path", &P::path, "", "an image file (PNG, JPEG, ...) or a folder of them")
          .reads_file()
          .param("fps", &P::fps, "Hz", {0.1, 120}, "images per second")
          .flag("loop", &P::loop, "start over after the last file")
          .text("frame_id", &P::frame_id, {}, "frame id of the images");
  return table;
}

constexpr Out<msg::Image> kImage{"image"};

Contract source_images() {
  return Contract("source.images", "image files as a camera: one file, or a folder in name order")
      .output(kImage, traffic::at_param_rate(kHeader + 1920.0 * 1080 * 3, "fps"),
              "rgb8 (colour files), mono8 or mono16 (grey files); stamp: the tick")
      .params(images_params())
      .implementation(Factory([](Setup& setup) -> std::unique_ptr<Component> {
        return std::make_unique<ImageFiles>(
            setup, images_params().from(setup.params()), kImage,
            std::vector<std::string>{".png", ".jpg", ".jpeg", ".ppm", ".pgm", ".bmp", ".tif",
                                     ".tiff"});
      }));
}
PTG_REGISTER_COMPONENT(source_images)

struct OpenNi2Params {
  std::string uri;
  double fps = 30.0;
  bool colour = true;
  bool registration = true;
  std::string frame_id = "camera_optical";
};

const ParamTable<OpenNi2Params>& openni2_params() {
  using P = OpenNi2Params;
  static const auto table =
      ParamTable<P>()
          .text("uri", &P::uri, {}, "device URI or .oni file; empty: the first device found")
          .param("fps", &P::fps, "Hz", {1, 60}, "how often frames are read")
          .flag("colour", &P::colour, "open the colour stream too")
          .flag("registration", &P::registration,
                "register depth to colour (devices that support it)")
          .text("frame_id", &P::frame_id, {}, "frame id of the messages");
  return table;
}

constexpr Out<msg::DepthImage> kDepth{"depth"};
constexpr Out<msg::Image> kRgb{"rgb"};
constexpr Out<msg::CameraInfo> kCameraInfo{"camera_info"};

class OpenNi2Source final : public Component {
 public:
  explicit OpenNi2Source(Setup& setup)
      : OpenNi2Source(setup, openni2_params().from(setup.params())) {}
  OpenNi2Source(Setup& setup, const OpenNi2Params& p)
      : camera_(p.uri, p.colour, p.registration), frame_(p.frame_id) {
    setup.every(period_of(p.fps), [this](TimeNs at, Context& ctx) { tick(at, ctx); });
  }

 private:
  void tick(TimeNs at, Context& ctx) {
    auto frames = camera_.read(std::chrono::milliseconds(0));
    if (!frames) return;
    if (frames->depth) {
      frames->depth->header().stamp_ns(at);
      msgs::set_frame_id(*frames->depth, frame_);
      ctx.emit(kDepth, std::move(frames->depth));
    }
    if (frames->colour) {
      frames->colour->header().stamp_ns(at);
      msgs::set_frame_id(*frames->colour, frame_);
      ctx.emit(kRgb, std::move(frames->colour));
    }
    auto info = camera_.camera_info();
    info.header().stamp_ns(at);
    msgs::set_frame_id(info, frame_);
    ctx.emit(kCameraInfo, std::move(info));
  }

  source::OpenNi2Camera camera_;
  std::string frame_;
};

Contract source_openni2() {
  return Contract("source.openni2",
                  "an OpenNI2 depth camera (Kinect v1, Xtion) or an .oni recording")
      .output(kDepth, traffic::at_param_rate(kHeader + 640.0 * 480 * 2, "fps"),
              "16UC1 millimetres, 0 = invalid; stamp: when read")
      .output(kRgb, traffic::at_param_rate(kHeader + 640.0 * 480 * 3, "fps"),
              "rgb8; depth is registered to it when registration is on")
      .output(kCameraInfo, traffic::at_param_rate(400, "fps"),
              "depth intrinsics from the device's field of view")
      .params(openni2_params())
      .implementation<OpenNi2Source>();
}
PTG_REGISTER_COMPONENT(source_openni2)

}  // namespace
}  // namespace ptg::component
