#include "render/frame_output.h"

#include <algorithm>
#include <cmath>

#include <unistd.h>

#include <fmt/format.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/atomic_file.h"
#include "core/error.h"

namespace hrlq::render {

namespace {
cv::Mat ToBgr(const std::vector<uint8_t>& rgb, int w, int h) {
  HRLQ_CHECK(rgb.size() == static_cast<size_t>(w) * h * 3, "image size mismatch");
  cv::Mat m(h, w, CV_8UC3, const_cast<uint8_t*>(rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}
}  // namespace

void SavePng(const std::vector<uint8_t>& rgb, int width, int height, const std::filesystem::path& out) {
  std::vector<uchar> png;
  if (!cv::imencode(".png", ToBgr(rgb, width, height), png))
    throw std::runtime_error("PNG encoding failed for " + out.string());
  try {
    WriteFileAtomic(out, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
  } catch (const std::exception& e) {
    throw InputError(out.string(), 0, "", std::string("cannot write: ") + e.what());
  }
}

void DrawOverlay(std::vector<uint8_t>* rgb, int width, int height, const std::vector<ImageLabel>& labels,
                 const std::vector<ImageSegment>& segments) {
  HRLQ_CHECK(rgb->size() == static_cast<size_t>(width) * height * 3, "image size mismatch");
  cv::Mat m(height, width, CV_8UC3, rgb->data());  // drawn in place, RGB order
  const double scale = std::max(0.45, height / 1200.0);
  const int thick = std::max(1, static_cast<int>(std::lround(2 * scale)));
  for (const ImageSegment& g : segments) {
    const cv::Point a(static_cast<int>(std::lround(g.col0)), static_cast<int>(std::lround(g.row0)));
    const cv::Point b(static_cast<int>(std::lround(g.col1)), static_cast<int>(std::lround(g.row1)));
    cv::line(m, a, b, cv::Scalar(255, 255, 255), thick + 4, cv::LINE_AA);
    cv::line(m, a, b, cv::Scalar(20, 20, 20), thick + 1, cv::LINE_AA);
    for (const cv::Point& end : {a, b}) {  // end ticks
      cv::line(m, end - cv::Point(0, 6 * thick), end + cv::Point(0, 6 * thick), cv::Scalar(20, 20, 20), thick + 1,
               cv::LINE_AA);
    }
  }
  for (const ImageLabel& l : labels) {
    int base = 0;
    const cv::Size size = cv::getTextSize(l.text, cv::FONT_HERSHEY_SIMPLEX, scale, thick, &base);
    const cv::Point at(static_cast<int>(std::lround(l.col - 0.5 * size.width)),
                       static_cast<int>(std::lround(l.row + 0.5 * size.height)));
    const cv::Rect box = cv::Rect(at.x - 4, at.y - size.height - 4, size.width + 8, size.height + base + 6) &
                         cv::Rect(0, 0, width, height);
    if (box.empty()) continue;  // wholly outside the image: nothing to draw
    cv::Mat roi = m(box);
    roi = 0.25 * roi + 0.75 * cv::Scalar(255, 255, 255);  // a light box, so that text reads on any ground
    cv::putText(m, l.text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(20, 20, 20), thick, cv::LINE_AA);
  }
}

struct VideoFile::Impl {
  cv::VideoWriter writer;
};

VideoFile::VideoFile(const std::filesystem::path& out, double fps, int width, int height)
    : impl_(std::make_unique<Impl>()), out_(out), width_(width), height_(height) {
  const std::string ext = out.extension().string();
  std::vector<std::string> codecs;
  if (ext == ".mp4")
    codecs = {"avc1", "mp4v"};
  else if (ext == ".avi")
    codecs = {"MJPG"};
  else
    throw InputError(out.string(), 0, "", "unknown video format (use .mp4 or .avi)");
  std::error_code ec;
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path(), ec);
  tmp_ = (out.has_parent_path() ? out.parent_path() : std::filesystem::path(".")) /
         fmt::format(".{}.tmp{}{}", out.stem().string(), static_cast<long>(::getpid()), ext);
  for (const std::string& c : codecs) {
    // OpenCV's FFmpeg backend prints a warning when an encoder is missing;
    // the fallback is stated in codec().
    if (impl_->writer.open(tmp_.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc(c[0], c[1], c[2], c[3]), fps,
                           cv::Size(width, height)) &&
        impl_->writer.isOpened()) {
      codec_ = c;
      return;
    }
  }
  std::filesystem::remove(tmp_, ec);
  throw InputError(out.string(), 0, "", "cannot open a video writer here (no codec, or the folder is not writable)");
}

VideoFile::~VideoFile() {
  if (!finished_) {
    impl_->writer.release();
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void VideoFile::Add(const std::vector<uint8_t>& rgb) {
  impl_->writer.write(ToBgr(rgb, width_, height_));
  ++frames_;
}

void VideoFile::Finish() {
  impl_->writer.release();
  std::filesystem::rename(tmp_, out_);
  finished_ = true;
}

}  // namespace hrlq::render
