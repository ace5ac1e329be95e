#include "components/detector/hog_classifier.hpp"

#include <pcl/people/person_classifier.h>

#include <fstream>
#include <stdexcept>

namespace ptg::detection {

struct HogClassifier::Impl {
  pcl::people::PersonClassifier<pcl::RGB> classifier;
  pcl::PointCloud<pcl::RGB>::Ptr image{new pcl::PointCloud<pcl::RGB>};
};

HogClassifier::HogClassifier(const std::filesystem::path& svm_file)
    : impl_(std::make_unique<Impl>()) {
  if (!std::ifstream(svm_file)) {
    throw std::runtime_error(svm_file.string() + ": cannot read the HOG + SVM classifier file");
  }
  if (!impl_->classifier.loadSVMFromFile(svm_file.string())) {
    throw std::runtime_error(svm_file.string() +
                             ": not a PCL person classifier file (expected window_height, "
                             "window_width, SVM_offset and SVM_weights)");
  }
  int window_height = 0, window_width = 0;
  std::vector<float> weights;
  float offset = 0;
  impl_->classifier.getSVM(window_height, window_width, weights, offset);
  if (weights.empty() || window_height <= 0 || window_width <= 0) {
    throw std::runtime_error(svm_file.string() + ": the classifier file holds no SVM weights");
  }
}

HogClassifier::~HogClassifier() = default;
HogClassifier::HogClassifier(HogClassifier&&) noexcept = default;
HogClassifier& HogClassifier::operator=(HogClassifier&&) noexcept = default;

void HogClassifier::set_image(int width, int height, const std::uint8_t* rgb) {
  auto& image = *impl_->image;
  // PointCloud::resize makes the cloud one row: the shape is set after it.
  image.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  image.width = static_cast<std::uint32_t>(width);
  image.height = static_cast<std::uint32_t>(height);
  for (std::size_t i = 0; i < image.size(); ++i) {
    image[i].r = rgb[3 * i];
    image[i].g = rgb[3 * i + 1];
    image[i].b = rgb[3 * i + 2];
  }
}

double HogClassifier::evaluate(const PersonWindow& window) const {
  if (impl_->image->empty()) return -1000;  // PCL's own answer for "cannot evaluate"
  return impl_->classifier.evaluate(static_cast<float>(window.height_px),
                                    static_cast<float>(window.centre_u),
                                    static_cast<float>(window.centre_v), impl_->image);
}

}  // namespace ptg::detection
