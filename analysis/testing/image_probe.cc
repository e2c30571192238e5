#include "testing/image_probe.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>

#include "core/error.h"

namespace hrlq::testing {

ImageProbe::ImageProbe(const std::filesystem::path& png) {
  cv::Mat bgr = cv::imread(png.string(), cv::IMREAD_COLOR);
  HRLQ_CHECK(!bgr.empty(), "cannot read image " + png.string());
  width_ = bgr.cols;
  height_ = bgr.rows;
  rgb_.resize(static_cast<size_t>(width_) * height_ * 3);
  for (int r = 0; r < height_; ++r)
    for (int c = 0; c < width_; ++c) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(r, c);
      unsigned char* q = &rgb_[(static_cast<size_t>(r) * width_ + c) * 3];
      q[0] = p[2], q[1] = p[1], q[2] = p[0];
    }
}

plot::Color ImageProbe::At(double col, double row) const {
  const int c = std::clamp(static_cast<int>(std::lround(col)), 0, width_ - 1);
  const int r = std::clamp(static_cast<int>(std::lround(row)), 0, height_ - 1);
  const unsigned char* q = &rgb_[(static_cast<size_t>(r) * width_ + c) * 3];
  return plot::Color{q[0], q[1], q[2]};
}

bool Near(const plot::Color& a, const plot::Color& b, int tol) {
  return std::abs(a.r - b.r) <= tol && std::abs(a.g - b.g) <= tol && std::abs(a.b - b.b) <= tol;
}

int ImageProbe::Count(const plot::Color& col, int tol, double c0, double r0, double c1, double r1) const {
  const int ca = std::clamp(static_cast<int>(c0), 0, width_), cb = std::clamp(static_cast<int>(c1), 0, width_);
  const int ra = std::clamp(static_cast<int>(r0), 0, height_), rb = std::clamp(static_cast<int>(r1), 0, height_);
  int n = 0;
  for (int r = ra; r < rb; ++r)
    for (int c = ca; c < cb; ++c)
      if (Near(At(c, r), col, tol)) ++n;
  return n;
}

int ImageProbe::HueSectors(int sectors, double c0, double r0, double c1, double r1) const {
  std::set<int> seen;
  const int ca = std::clamp(static_cast<int>(c0), 0, width_), cb = std::clamp(static_cast<int>(c1), 0, width_);
  const int ra = std::clamp(static_cast<int>(r0), 0, height_), rb = std::clamp(static_cast<int>(r1), 0, height_);
  for (int r = ra; r < rb; ++r)
    for (int c = ca; c < cb; ++c) {
      const plot::Color p = At(c, r);
      const int mx = std::max({p.r, p.g, p.b}), mn = std::min({p.r, p.g, p.b});
      if (mx - mn < 80) continue;  // grey, white, black, anti-aliasing
      const double rr = p.r, gg = p.g, bb = p.b;
      const double h = std::atan2(std::sqrt(3.0) * (gg - bb), 2 * rr - gg - bb);  // [-pi, pi]
      seen.insert(std::clamp(static_cast<int>((h + M_PI) / (2 * M_PI) * sectors), 0, sectors - 1));
    }
  return static_cast<int>(seen.size());
}

}  // namespace hrlq::testing
