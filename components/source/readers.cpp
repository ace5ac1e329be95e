#include "components/source/readers.hpp"

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <stdexcept>

#include "idl/msgs/cv.hpp"
#include "idl/msgs/pcl.hpp"

namespace ptg::source {

msg::PointCloud read_pcd(const std::filesystem::path& file) {
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  // PCL 1.13 crashes reading the data of a file whose header it could not make sense of: the
  // header is checked first, and only a cloud with points and x, y, z is read.
  {
    pcl::PCLPointCloud2 header;
    Eigen::Vector4f origin;
    Eigen::Quaternionf orientation;
    int version = 0, data_type = 0;
    unsigned int data_index = 0;
    const int status = reader.readHeader(file.string(), header, origin, orientation, version,
                                         data_type, data_index);
    const auto has = [&](const char* name) {
      return std::any_of(header.fields.begin(), header.fields.end(),
                         [&](const auto& f) { return f.name == name; });
    };
    if (status != 0 || header.width * header.height == 0 || !has("x") || !has("y") || !has("z")) {
      throw std::runtime_error(file.string() +
                               ": not a readable PCD file (expected a header with FIELDS x y z, "
                               "WIDTH, HEIGHT, POINTS and DATA)");
    }
  }
  if (reader.read(file.string(), blob) != 0) {
    throw std::runtime_error(file.string() + ": not a readable PCD file");
  }
  const bool has_rgb = std::any_of(blob.fields.begin(), blob.fields.end(), [](const auto& f) {
    return f.name == "rgb" || f.name == "rgba";
  });
  // PCL warns about fields it does not copy; the fields we keep are x, y, z and colour.
  if (has_rgb) {
    pcl::PointCloud<pcl::PointXYZRGBA> cloud;
    pcl::fromPCLPointCloud2(blob, cloud);
    return msgs::from_pcl(cloud);
  }
  pcl::PointCloud<pcl::PointXYZ> cloud;
  pcl::fromPCLPointCloud2(blob, cloud);
  return msgs::from_pcl(cloud);
}

msg::Image read_image(const std::filesystem::path& file) {
  const cv::Mat raw = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  if (raw.empty()) throw std::runtime_error(file.string() + ": not a readable image");
  if (raw.type() == CV_8UC1) return msgs::to_image(raw, "mono8");
  if (raw.type() == CV_16UC1) return msgs::to_image(raw, "mono16");
  cv::Mat rgb;
  if (raw.type() == CV_8UC3) {
    cv::cvtColor(raw, rgb, cv::COLOR_BGR2RGB);
  } else if (raw.type() == CV_8UC4) {
    cv::cvtColor(raw, rgb, cv::COLOR_BGRA2RGB);
  } else {
    throw std::runtime_error(file.string() + ": unsupported pixel format (OpenCV type " +
                             std::to_string(raw.type()) +
                             "); expected 8-bit colour or grey, or 16-bit grey");
  }
  return msgs::to_image(rgb, "rgb8");
}

}  // namespace ptg::source
