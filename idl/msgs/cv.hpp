// Image and DepthImage <-> cv::Mat. Views share the message's buffer (no copy) and are valid
// while the message lives; conversions from cv::Mat copy once into the message.
#pragma once

#include <string_view>

#include <opencv2/core/mat.hpp>

#include "idl/fastdds/plain.h"
#include "idl/fastdds/sensors.h"

namespace ptg::msgs {

// Bytes per pixel and OpenCV type of an encoding: rgb8, bgr8 (CV_8UC3), mono8 (CV_8UC1),
// mono16 (CV_16UC1), 16UC1, 32FC1. Throws std::invalid_argument for any other.
int cv_type_of(std::string_view encoding);

// Views. Throw std::invalid_argument naming the field when width, height, step, encoding and the
// buffer size disagree.
cv::Mat view(msg::Image& m);
cv::Mat view(const msg::Image& m);  // the caller must not write through it
cv::Mat view(msg::DepthImage& m);
cv::Mat view(const msg::DepthImage& m);
cv::Mat view(msg::ImageRgb8FullHd& m);
cv::Mat view(msg::ImageMono8FullHd& m);
cv::Mat view(msg::DepthVga& m);
cv::Mat view(msg::DepthKinect2& m);

// An image of the given size and encoding with its buffer allocated, to draw into through view()
// without a further copy.
msg::Image make_image(int width, int height, std::string_view encoding);

// Copies. `encoding` must match the Mat's type (e.g. rgb8 for CV_8UC3).
msg::Image to_image(const cv::Mat& mat, std::string_view encoding);
// CV_16UC1 (units of depth_scale metres) or CV_32FC1 (metres).
msg::DepthImage to_depth_image(const cv::Mat& mat, float depth_scale = 0.001F);

}  // namespace ptg::msgs
