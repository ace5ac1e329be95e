// The HOG + linear SVM person classifier of PCL's people module (Dalal and Triggs features of a
// 64x128 window, weights from a trained file such as
// ../shared/data/pcl/trainedLinearSVMForPeopleDetectionWithHOG.yaml), as the ground-based
// detector's optional confidence. PCL stays inside the .cpp: this header is plain.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>

#include "components/detector/core/ground_based.hpp"

namespace ptg::detection {

class HogClassifier {
 public:
  // Throws std::runtime_error naming the file when it cannot be read or holds no weights.
  explicit HogClassifier(const std::filesystem::path& svm_file);
  ~HogClassifier();
  HogClassifier(HogClassifier&&) noexcept;
  HogClassifier& operator=(HogClassifier&&) noexcept;

  // Takes the colour of an organized cloud (r, g, b per point, row-major) as the image the
  // windows are cut from, until the next call.
  void set_image(int width, int height, const std::uint8_t* rgb);
  // PCL's PersonClassifier::evaluate on the window: the SVM margin (about -3..1; PCL's app keeps
  // people above -1.5).
  double evaluate(const PersonWindow& window) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ptg::detection
