// PointCloud <-> pcl::PointCloud and PointArrays <-> Eigen. PCL is only forward-declared here so
// that including this header costs nothing; callers that build PCL clouds include PCL themselves.
#pragma once

#include <Eigen/Core>

#include "idl/fastdds/common.h"
#include "idl/fastdds/sensors.h"

namespace pcl {
struct PointXYZ;
struct PointXYZRGBA;
template <typename PointT>
class PointCloud;
}  // namespace pcl

namespace ptg::msgs {

// Header mapping: stamp ns <-> PCL's microseconds, frame_id, seq. Organized clouds keep their
// width x height; NaN points stay NaN (is_dense false). Throws std::invalid_argument when the
// message's arrays disagree with width x height.
void to_pcl(const msg::PointCloud& in, pcl::PointCloud<pcl::PointXYZ>& out);
void to_pcl(const msg::PointCloud& in, pcl::PointCloud<pcl::PointXYZRGBA>& out);
msg::PointCloud from_pcl(const pcl::PointCloud<pcl::PointXYZ>& in);
msg::PointCloud from_pcl(const pcl::PointCloud<pcl::PointXYZRGBA>& in);

// 3 x N, one column per point.
Eigen::Matrix3Xf to_eigen(const msg::PointArrays& in);
msg::PointArrays from_eigen(const Eigen::Matrix3Xf& in);

}  // namespace ptg::msgs
