#include "idl/msgs/pcl.hpp"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <stdexcept>
#include <string>

namespace ptg::msgs {

namespace {

std::size_t checked_size(const msg::PointCloud& in, bool need_rgb) {
  const std::size_t n = static_cast<std::size_t>(in.width()) * in.height();
  const auto& p = in.points();
  if (p.x().size() != n || p.y().size() != n || p.z().size() != n) {
    throw std::invalid_argument("PointCloud: width x height is " + std::to_string(n) +
                                " but points.x/y/z hold " + std::to_string(p.x().size()) + "/" +
                                std::to_string(p.y().size()) + "/" + std::to_string(p.z().size()));
  }
  if (need_rgb && !in.rgb().empty() && in.rgb().size() != 3 * n) {
    throw std::invalid_argument("PointCloud: rgb holds " + std::to_string(in.rgb().size()) +
                                " bytes, expected 0 or 3 x " + std::to_string(n));
  }
  return n;
}

template <class P>
void copy_header(const msg::PointCloud& in, pcl::PointCloud<P>& out) {
  out.header.stamp = static_cast<std::uint64_t>(in.header().stamp_ns() / 1000);
  out.header.frame_id = in.header().frame_id().to_string();
  out.header.seq = static_cast<std::uint32_t>(in.header().seq());
  out.width = in.width();
  out.height = in.height();
  out.is_dense = in.is_dense();
}

template <class P>
msg::PointCloud header_from(const pcl::PointCloud<P>& in) {
  msg::PointCloud m;
  m.header().stamp_ns(static_cast<std::int64_t>(in.header.stamp) * 1000);
  m.header().frame_id(in.header.frame_id);
  m.header().seq(in.header.seq);
  m.width(in.width);
  m.height(in.height);
  m.is_dense(in.is_dense);
  const std::size_t n = in.size();
  m.points().x().resize(n);
  m.points().y().resize(n);
  m.points().z().resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    m.points().x()[i] = in[i].x;
    m.points().y()[i] = in[i].y;
    m.points().z()[i] = in[i].z;
  }
  return m;
}

}  // namespace

void to_pcl(const msg::PointCloud& in, pcl::PointCloud<pcl::PointXYZ>& out) {
  const std::size_t n = checked_size(in, false);
  out.resize(n);
  copy_header(in, out);
  const auto& p = in.points();
  for (std::size_t i = 0; i < n; ++i) out[i] = pcl::PointXYZ(p.x()[i], p.y()[i], p.z()[i]);
}

void to_pcl(const msg::PointCloud& in, pcl::PointCloud<pcl::PointXYZRGBA>& out) {
  const std::size_t n = checked_size(in, true);
  out.resize(n);
  copy_header(in, out);
  const auto& p = in.points();
  const bool has_rgb = !in.rgb().empty();
  for (std::size_t i = 0; i < n; ++i) {
    auto& q = out[i];
    q.x = p.x()[i];
    q.y = p.y()[i];
    q.z = p.z()[i];
    q.r = has_rgb ? in.rgb()[3 * i] : 255;
    q.g = has_rgb ? in.rgb()[3 * i + 1] : 255;
    q.b = has_rgb ? in.rgb()[3 * i + 2] : 255;
    q.a = 255;
  }
}

msg::PointCloud from_pcl(const pcl::PointCloud<pcl::PointXYZ>& in) {
  return header_from(in);
}

msg::PointCloud from_pcl(const pcl::PointCloud<pcl::PointXYZRGBA>& in) {
  auto m = header_from(in);
  m.rgb().resize(3 * in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    m.rgb()[3 * i] = in[i].r;
    m.rgb()[3 * i + 1] = in[i].g;
    m.rgb()[3 * i + 2] = in[i].b;
  }
  return m;
}

Eigen::Matrix3Xf to_eigen(const msg::PointArrays& in) {
  const auto n = in.x().size();
  if (in.y().size() != n || in.z().size() != n) {
    throw std::invalid_argument("PointArrays: x/y/z hold " + std::to_string(n) + "/" +
                                std::to_string(in.y().size()) + "/" +
                                std::to_string(in.z().size()) + " values");
  }
  Eigen::Matrix3Xf out(3, static_cast<Eigen::Index>(n));
  out.row(0) = Eigen::Map<const Eigen::RowVectorXf>(in.x().data(), static_cast<Eigen::Index>(n));
  out.row(1) = Eigen::Map<const Eigen::RowVectorXf>(in.y().data(), static_cast<Eigen::Index>(n));
  out.row(2) = Eigen::Map<const Eigen::RowVectorXf>(in.z().data(), static_cast<Eigen::Index>(n));
  return out;
}

msg::PointArrays from_eigen(const Eigen::Matrix3Xf& in) {
  msg::PointArrays out;
  const auto n = static_cast<std::size_t>(in.cols());
  out.x().resize(n);
  out.y().resize(n);
  out.z().resize(n);
  Eigen::Map<Eigen::RowVectorXf>(out.x().data(), in.cols()) = in.row(0);
  Eigen::Map<Eigen::RowVectorXf>(out.y().data(), in.cols()) = in.row(1);
  Eigen::Map<Eigen::RowVectorXf>(out.z().data(), in.cols()) = in.row(2);
  return out;
}

}  // namespace ptg::msgs
