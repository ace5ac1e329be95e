#include "idl/msgs/cv.hpp"

#include <array>
#include <cstring>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>

namespace ptg::msgs {

namespace {

struct Encoding {
  std::string_view name;
  int cv_type;
};

constexpr std::array<Encoding, 6> kEncodings = {{{"rgb8", CV_8UC3},
                                                 {"bgr8", CV_8UC3},
                                                 {"mono8", CV_8UC1},
                                                 {"mono16", CV_16UC1},
                                                 {"16UC1", CV_16UC1},
                                                 {"32FC1", CV_32FC1}}};

[[noreturn]] void fail(std::string_view type, const std::string& what) {
  throw std::invalid_argument(std::string(type) + ": " + what);
}

// Checks that the buffer holds height rows of `step` bytes, each wide enough for `width` pixels.
template <class M>
cv::Mat checked_view(std::string_view type, const M& m, std::size_t buffer_size, void* data) {
  const int cv_type = cv_type_of(m.encoding().c_str());
  const std::size_t pixel = CV_ELEM_SIZE(cv_type);
  if (m.width() == 0 || m.height() == 0) {
    fail(type, "width " + std::to_string(m.width()) + " x height " + std::to_string(m.height()) +
                   " is empty");
  }
  if (static_cast<std::size_t>(m.step()) < m.width() * pixel) {
    fail(type, "step " + std::to_string(m.step()) + " is less than width " +
                   std::to_string(m.width()) + " x " + std::to_string(pixel) + " bytes");
  }
  if (buffer_size != static_cast<std::size_t>(m.step()) * m.height()) {
    fail(type, "data has " + std::to_string(buffer_size) + " bytes, step x height is " +
                   std::to_string(static_cast<std::size_t>(m.step()) * m.height()));
  }
  return cv::Mat(static_cast<int>(m.height()), static_cast<int>(m.width()), cv_type, data,
                 m.step());
}

template <class M>
cv::Mat plain_view(std::string_view type, M& m, int cv_type, int max_width, int max_height) {
  if (m.width() == 0 || m.height() == 0 || m.width() > static_cast<std::uint32_t>(max_width) ||
      m.height() > static_cast<std::uint32_t>(max_height)) {
    fail(type, "width " + std::to_string(m.width()) + " x height " + std::to_string(m.height()) +
                   " outside 1.." + std::to_string(max_width) + " x 1.." +
                   std::to_string(max_height));
  }
  // Rows are packed at the actual width; the rest of the fixed array is unused.
  if constexpr (requires { m.step(); }) {
    const auto packed = m.width() * static_cast<std::uint32_t>(CV_ELEM_SIZE(cv_type));
    if (m.step() != packed) {
      fail(type, "step " + std::to_string(m.step()) + " must equal width x pixel size " +
                     std::to_string(packed) + " (plain types are packed)");
    }
  }
  return cv::Mat(static_cast<int>(m.height()), static_cast<int>(m.width()), cv_type,
                 m.data().data());
}

template <class M>
M filled_from(const cv::Mat& mat, std::string_view encoding) {
  M m;
  m.width(static_cast<std::uint32_t>(mat.cols));
  m.height(static_cast<std::uint32_t>(mat.rows));
  const std::size_t row = mat.cols * mat.elemSize();
  m.step(static_cast<std::uint32_t>(row));
  m.encoding(std::string(encoding));
  m.data().resize(row * mat.rows);
  if (mat.isContinuous()) {
    std::memcpy(m.data().data(), mat.data, m.data().size());
  } else {
    for (int r = 0; r < mat.rows; ++r) std::memcpy(m.data().data() + r * row, mat.ptr(r), row);
  }
  return m;
}

}  // namespace

int cv_type_of(std::string_view encoding) {
  for (const auto& e : kEncodings) {
    if (e.name == encoding) return e.cv_type;
  }
  std::string known;
  for (const auto& e : kEncodings) known += (known.empty() ? "" : ", ") + std::string(e.name);
  throw std::invalid_argument("encoding '" + std::string(encoding) + "' is not one of " + known);
}

cv::Mat view(msg::Image& m) {
  return checked_view("Image", m, m.data().size(), m.data().data());
}
cv::Mat view(const msg::Image& m) {
  return checked_view("Image", m, m.data().size(), const_cast<std::uint8_t*>(m.data().data()));
}
cv::Mat view(msg::DepthImage& m) {
  return checked_view("DepthImage", m, m.data().size(), m.data().data());
}
cv::Mat view(const msg::DepthImage& m) {
  return checked_view("DepthImage", m, m.data().size(), const_cast<std::uint8_t*>(m.data().data()));
}
cv::Mat view(msg::ImageRgb8FullHd& m) {
  return plain_view("ImageRgb8FullHd", m, CV_8UC3, 1920, 1080);
}
cv::Mat view(msg::ImageMono8FullHd& m) {
  return plain_view("ImageMono8FullHd", m, CV_8UC1, 1920, 1080);
}
cv::Mat view(msg::DepthVga& m) {
  return plain_view("DepthVga", m, CV_16UC1, 640, 480);
}
cv::Mat view(msg::DepthKinect2& m) {
  return plain_view("DepthKinect2", m, CV_16UC1, 512, 424);
}

msg::Image make_image(int width, int height, std::string_view encoding) {
  const int cv_type = cv_type_of(encoding);
  if (width <= 0 || height <= 0) {
    fail("Image",
         "width " + std::to_string(width) + " x height " + std::to_string(height) + " is empty");
  }
  msg::Image m;
  m.width(static_cast<std::uint32_t>(width));
  m.height(static_cast<std::uint32_t>(height));
  m.step(static_cast<std::uint32_t>(width * CV_ELEM_SIZE(cv_type)));
  m.encoding(std::string(encoding));
  m.data().resize(static_cast<std::size_t>(m.step()) * m.height());
  return m;
}

msg::Image to_image(const cv::Mat& mat, std::string_view encoding) {
  if (mat.empty()) fail("Image", "the cv::Mat is empty");
  if (mat.type() != cv_type_of(encoding)) {
    fail("Image", "encoding '" + std::string(encoding) + "' does not match the cv::Mat type " +
                      cv::typeToString(mat.type()));
  }
  return filled_from<msg::Image>(mat, encoding);
}

msg::DepthImage to_depth_image(const cv::Mat& mat, float depth_scale) {
  if (mat.empty()) fail("DepthImage", "the cv::Mat is empty");
  std::string_view encoding;
  if (mat.type() == CV_16UC1) {
    encoding = "16UC1";
  } else if (mat.type() == CV_32FC1) {
    encoding = "32FC1";
  } else {
    fail("DepthImage",
         "cv::Mat type " + cv::typeToString(mat.type()) + " is neither CV_16UC1 nor CV_32FC1");
  }
  auto m = filled_from<msg::DepthImage>(mat, encoding);
  m.depth_scale(mat.type() == CV_16UC1 ? depth_scale : 1.0F);
  return m;
}

}  // namespace ptg::msgs
