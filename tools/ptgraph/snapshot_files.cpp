#include "tools/ptgraph/snapshot_files.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace ptg::tools {

namespace {

namespace fs = std::filesystem;

// "out.png" -> "out.raw.png": the raw values beside the picture.
fs::path companion(const fs::path& file, const std::string& what) {
  fs::path p = file;
  p.replace_filename(file.stem().string() + "." + what + file.extension().string());
  return p;
}

bool write_png(const fs::path& file, const cv::Mat& image, std::string& error) {
  try {
    if (cv::imwrite(file.string(), image)) return true;
  } catch (const cv::Exception& e) {
    error = "cannot write " + file.string() + ": " + e.what();
    return false;
  }
  error = "cannot write " + file.string();
  return false;
}

// Metres (NaN, 0 or below: invalid) as a turbo colour map over the valid range, invalid black.
cv::Mat colour_mapped(const cv::Mat& metres) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (int r = 0; r < metres.rows; ++r) {
    for (int c = 0; c < metres.cols; ++c) {
      const float v = metres.at<float>(r, c);
      if (std::isfinite(v) && v > 0) {
        lo = std::min(lo, static_cast<double>(v));
        hi = std::max(hi, static_cast<double>(v));
      }
    }
  }
  cv::Mat grey(metres.size(), CV_8UC1, cv::Scalar(0));
  const double span = hi > lo ? hi - lo : 1.0;
  for (int r = 0; r < metres.rows; ++r) {
    for (int c = 0; c < metres.cols; ++c) {
      const float v = metres.at<float>(r, c);
      if (std::isfinite(v) && v > 0) {
        grey.at<std::uint8_t>(r, c) =
            static_cast<std::uint8_t>(1 + std::lround(254 * (v - lo) / span));
      }
    }
  }
  cv::Mat colour;
  cv::applyColorMap(grey, colour, cv::COLORMAP_TURBO);
  colour.setTo(cv::Scalar(0, 0, 0), grey == 0);
  return colour;
}

// Metres as unsigned millimetres, 0 for invalid.
cv::Mat millimetres(const cv::Mat& metres) {
  cv::Mat mm(metres.size(), CV_16UC1, cv::Scalar(0));
  for (int r = 0; r < metres.rows; ++r) {
    for (int c = 0; c < metres.cols; ++c) {
      const float v = metres.at<float>(r, c);
      if (std::isfinite(v) && v > 0) {
        mm.at<std::uint16_t>(r, c) =
            static_cast<std::uint16_t>(std::min(65535L, std::lround(v * 1000)));
      }
    }
  }
  return mm;
}

std::vector<fs::path> depth_files(const cv::Mat& metres, const fs::path& file, std::string& error) {
  const fs::path raw = companion(file, "raw");
  if (!write_png(file, colour_mapped(metres), error)) return {};
  if (!write_png(raw, millimetres(metres), error)) return {};
  return {file, raw};
}

bool sizes_agree(std::size_t have, std::size_t want, const char* what, std::string& error) {
  if (have >= want) return true;
  error = std::string("malformed sample: ") + what + " has " + std::to_string(have) +
          " bytes, the header says " + std::to_string(want);
  return false;
}

std::vector<fs::path> image_file(const msg::Image& m, const fs::path& file, std::string& error) {
  const std::string encoding = m.encoding().to_string();
  int type = CV_8UC3;
  if (encoding == "mono8") type = CV_8UC1;
  if (encoding == "mono16") type = CV_16UC1;
  if (encoding != "rgb8" && encoding != "bgr8" && encoding != "mono8" && encoding != "mono16") {
    error = "image encoding '" + encoding + "' is not rgb8, bgr8, mono8 or mono16";
    return {};
  }
  if (!sizes_agree(m.data().size(), std::size_t{m.step()} * m.height(), "data", error)) return {};
  const cv::Mat view(static_cast<int>(m.height()), static_cast<int>(m.width()), type,
                     const_cast<std::uint8_t*>(m.data().data()), m.step());
  cv::Mat out;
  if (encoding == "rgb8") {
    cv::cvtColor(view, out, cv::COLOR_RGB2BGR);
  } else {
    out = view.clone();
  }
  if (!write_png(file, out, error)) return {};
  return {file};
}

std::vector<fs::path> depth_image_files(const msg::DepthImage& m, const fs::path& file,
                                        std::string& error) {
  const std::string encoding = m.encoding().to_string();
  if (!sizes_agree(m.data().size(), std::size_t{m.step()} * m.height(), "data", error)) return {};
  cv::Mat metres(static_cast<int>(m.height()), static_cast<int>(m.width()), CV_32FC1);
  for (std::uint32_t r = 0; r < m.height(); ++r) {
    const std::uint8_t* row = m.data().data() + std::size_t{r} * m.step();
    for (std::uint32_t c = 0; c < m.width(); ++c) {
      float v = std::numeric_limits<float>::quiet_NaN();
      if (encoding == "16UC1") {
        std::uint16_t raw = 0;
        std::memcpy(&raw, row + std::size_t{2} * c, 2);
        if (raw != 0) v = static_cast<float>(raw) * m.depth_scale();
      } else if (encoding == "32FC1") {
        std::memcpy(&v, row + std::size_t{4} * c, 4);
      } else {
        error = "depth encoding '" + encoding + "' is not 16UC1 or 32FC1";
        return {};
      }
      metres.at<float>(static_cast<int>(r), static_cast<int>(c)) = v;
    }
  }
  return depth_files(metres, file, error);
}

std::vector<fs::path> tof_files(const msg::ToFFrame& m, const fs::path& file, std::string& error) {
  const std::size_t n = std::size_t{m.width()} * m.height();
  if (m.depth().size() != n) {
    error = "malformed sample: " + std::to_string(m.depth().size()) + " depth values for " +
            std::to_string(m.width()) + "x" + std::to_string(m.height());
    return {};
  }
  const cv::Mat metres(static_cast<int>(m.height()), static_cast<int>(m.width()), CV_32FC1,
                       const_cast<float*>(m.depth().data()));
  auto files = depth_files(metres, file, error);
  if (files.empty() || m.amplitude().size() != n) return files;
  const fs::path amplitude = companion(file, "amplitude");
  const cv::Mat a(static_cast<int>(m.height()), static_cast<int>(m.width()), CV_16UC1,
                  const_cast<std::uint16_t*>(m.amplitude().data()));
  if (!write_png(amplitude, a, error)) return {};
  files.push_back(amplitude);
  return files;
}

// PCD 0.7, binary: x y z, and rgb (packed as PCL packs it) when the cloud has colours.
std::vector<fs::path> pcd_file(const msg::PointCloud& m, const fs::path& file, std::string& error) {
  const auto& p = m.points();
  const std::size_t n = p.x().size();
  if (p.y().size() != n || p.z().size() != n || std::size_t{m.width()} * m.height() != n) {
    error = "malformed sample: " + std::to_string(n) + " points for " + std::to_string(m.width()) +
            "x" + std::to_string(m.height());
    return {};
  }
  const bool colour = m.rgb().size() == 3 * n;
  std::ofstream out(file, std::ios::binary);
  if (!out) {
    error = "cannot write " + file.string() + ": " + std::strerror(errno);
    return {};
  }
  out << "# .PCD v0.7 - written by ptgraph spy snapshot\nVERSION 0.7\n"
      << (colour ? "FIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\n"
                 : "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n")
      << "WIDTH " << m.width() << "\nHEIGHT " << m.height() << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS "
      << n << "\nDATA binary\n";
  for (std::size_t i = 0; i < n; ++i) {
    const float xyz[3] = {p.x()[i], p.y()[i], p.z()[i]};
    out.write(reinterpret_cast<const char*>(xyz), sizeof xyz);
    if (colour) {
      const std::uint32_t rgb = (std::uint32_t{m.rgb()[3 * i]} << 16U) |
                                (std::uint32_t{m.rgb()[3 * i + 1]} << 8U) | m.rgb()[3 * i + 2];
      out.write(reinterpret_cast<const char*>(&rgb), sizeof rgb);
    }
  }
  if (!out.flush()) {
    error = "cannot write " + file.string();
    return {};
  }
  return {file};
}

}  // namespace

std::vector<fs::path> write_snapshot(const spy::HeavySample& sample, const fs::path& file,
                                     std::string& error) {
  const bool cloud = std::holds_alternative<msg::PointCloud>(sample);
  const std::string want = cloud ? ".pcd" : ".png";
  if (file.extension() != want) {
    error = std::string("a ") + (cloud ? "point cloud" : "frame") + " is written as " +
            want.substr(1) + ": give -o FILE" + want;
    return {};
  }
  return std::visit(
      [&](const auto& m) -> std::vector<fs::path> {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, msg::Image>) return image_file(m, file, error);
        if constexpr (std::is_same_v<T, msg::DepthImage>) return depth_image_files(m, file, error);
        if constexpr (std::is_same_v<T, msg::ToFFrame>) return tof_files(m, file, error);
        if constexpr (std::is_same_v<T, msg::PointCloud>) return pcd_file(m, file, error);
      },
      sample);
}

}  // namespace ptg::tools
