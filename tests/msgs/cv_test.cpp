#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "idl/msgs/cv.hpp"

namespace ptg {
namespace {

TEST(CvViews, ViewSharesTheMessageBuffer) {
  auto image = msgs::make_image(4, 3, "rgb8");
  cv::Mat v = msgs::view(image);
  ASSERT_EQ(v.type(), CV_8UC3);
  ASSERT_EQ(v.cols, 4);
  ASSERT_EQ(v.rows, 3);
  EXPECT_EQ(static_cast<const void*>(v.data), static_cast<const void*>(image.data().data()));
  v.at<cv::Vec3b>(2, 1) = cv::Vec3b(10, 20, 30);
  EXPECT_EQ(image.data()[2 * image.step() + 1 * 3 + 1], 20);
}

TEST(CvViews, RoundTripThroughMatCopiesPixelsAndRespectsStep) {
  cv::Mat big(5, 7, CV_16UC1);
  cv::randu(big, 0, 65535);
  const cv::Mat roi = big(cv::Rect(1, 1, 4, 3));  // not continuous
  const auto depth = msgs::to_depth_image(roi, 0.001F);
  EXPECT_EQ(depth.encoding(), "16UC1");
  EXPECT_EQ(depth.step(), 8U);
  EXPECT_FLOAT_EQ(depth.depth_scale(), 0.001F);
  const cv::Mat back = msgs::view(depth);
  EXPECT_EQ(cv::norm(back, roi, cv::NORM_INF), 0.0);

  const cv::Mat metres(2, 2, CV_32FC1, cv::Scalar(1.5));
  const auto m = msgs::to_depth_image(metres);
  EXPECT_EQ(m.encoding(), "32FC1");
  EXPECT_FLOAT_EQ(msgs::view(m).at<float>(1, 1), 1.5F);
}

TEST(CvViews, InconsistentMessagesAreRefusedWithTheField) {
  auto image = msgs::make_image(4, 3, "mono8");
  image.data().pop_back();
  try {
    (void)msgs::view(image);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "Image: data has 11 bytes, step x height is 12");
  }
  image = msgs::make_image(4, 3, "mono8");
  image.step(3);
  EXPECT_THROW((void)msgs::view(image), std::invalid_argument);
  image.encoding("yuv422");
  try {
    (void)msgs::view(image);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("encoding 'yuv422' is not one of rgb8, bgr8"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)msgs::to_image(cv::Mat(2, 2, CV_8UC1), "rgb8"), std::invalid_argument);
  EXPECT_THROW((void)msgs::to_depth_image(cv::Mat(2, 2, CV_8UC3)), std::invalid_argument);
}

TEST(CvViews, PlainFullHdImageIsViewedInPlace) {
  auto image = std::make_unique<msg::ImageRgb8FullHd>();
  image->width(1920);
  image->height(1080);
  image->step(1920 * 3);
  cv::Mat v = msgs::view(*image);
  EXPECT_EQ(v.data, image->data().data());
  EXPECT_EQ(v.cols, 1920);
  image->width(2000);
  EXPECT_THROW((void)msgs::view(*image), std::invalid_argument);

  auto depth = std::make_unique<msg::DepthVga>();
  depth->width(640);
  depth->height(480);
  msgs::view(*depth).at<std::uint16_t>(479, 639) = 1234;
  EXPECT_EQ(depth->data()[479 * 640 + 639], 1234);
}

}  // namespace
}  // namespace ptg
