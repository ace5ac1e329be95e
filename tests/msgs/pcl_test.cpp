#include <gtest/gtest.h>

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include "idl/msgs/pcl.hpp"

namespace ptg {
namespace {

TEST(PclConversion, OrganizedCloudWithNaNRoundTrips) {
  pcl::PointCloud<pcl::PointXYZRGBA> cloud(3, 2);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    cloud[i].x = static_cast<float>(i);
    cloud[i].y = -static_cast<float>(i);
    cloud[i].z = 2.0F;
    cloud[i].r = static_cast<std::uint8_t>(10 * i);
    cloud[i].g = 7;
    cloud[i].b = 9;
  }
  cloud[4].z = std::numeric_limits<float>::quiet_NaN();
  cloud.is_dense = false;
  cloud.header.stamp = 1'700'000'000'123'456;  // microseconds
  cloud.header.frame_id = "kinect1_optical";

  const auto m = msgs::from_pcl(cloud);
  EXPECT_EQ(m.width(), 3U);
  EXPECT_EQ(m.height(), 2U);
  EXPECT_FALSE(m.is_dense());
  EXPECT_EQ(m.header().stamp_ns(), 1'700'000'000'123'456'000);
  EXPECT_EQ(m.rgb().size(), 18U);
  EXPECT_TRUE(std::isnan(m.points().z()[4]));

  pcl::PointCloud<pcl::PointXYZRGBA> back;
  msgs::to_pcl(m, back);
  ASSERT_EQ(back.size(), cloud.size());
  EXPECT_EQ(back.width, 3U);
  EXPECT_EQ(back.header.frame_id, "kinect1_optical");
  EXPECT_EQ(back.header.stamp, cloud.header.stamp);
  EXPECT_EQ(back[5].r, 50);
  EXPECT_TRUE(std::isnan(back[4].z));

  pcl::PointCloud<pcl::PointXYZ> xyz;
  msgs::to_pcl(m, xyz);
  EXPECT_EQ(xyz[5].x, 5.0F);
}

TEST(PclConversion, InconsistentSizesAreRefused) {
  msg::PointCloud m;
  m.width(4);
  m.height(1);
  m.points().x().resize(4);
  m.points().y().resize(4);
  m.points().z().resize(3);
  pcl::PointCloud<pcl::PointXYZ> out;
  try {
    msgs::to_pcl(m, out);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "PointCloud: width x height is 4 but points.x/y/z hold 4/4/3");
  }
}

TEST(EigenConversion, ColumnsArePoints) {
  Eigen::Matrix3Xf pts(3, 2);
  pts << 1, 2, 3, 4, 5, 6;
  const auto arrays = msgs::from_eigen(pts);
  EXPECT_EQ(arrays.x(), (std::vector<float>{1, 2}));
  EXPECT_EQ(arrays.z(), (std::vector<float>{5, 6}));
  EXPECT_EQ(msgs::to_eigen(arrays), pts);
}

// Real data: PCL's five_people.pcd survives message conversion point for point.
TEST(PclConversion, FivePeopleRecording) {
  const char* shared = std::getenv("PTG_SHARED_DATA");
  const std::filesystem::path file =
      std::filesystem::path(shared != nullptr ? shared : "../shared/data") / "pcl/five_people.pcd";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " is absent";
  pcl::PointCloud<pcl::PointXYZRGBA> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(file.string(), cloud), 0);
  ASSERT_EQ(cloud.width, 640U);
  ASSERT_EQ(cloud.height, 480U);
  const auto m = msgs::from_pcl(cloud);
  pcl::PointCloud<pcl::PointXYZRGBA> back;
  msgs::to_pcl(m, back);
  std::size_t nan_points = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (std::isnan(cloud[i].z)) {
      ++nan_points;
      ASSERT_TRUE(std::isnan(back[i].z));
      continue;
    }
    ASSERT_EQ(back[i].x, cloud[i].x);
    ASSERT_EQ(back[i].z, cloud[i].z);
    ASSERT_EQ(back[i].rgba, cloud[i].rgba | 0xff000000U);
  }
  EXPECT_GT(nan_points, 0U) << "a real Kinect cloud has invalid pixels";
}

}  // namespace
}  // namespace ptg
