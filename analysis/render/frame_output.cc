#include "render/frame_output.h"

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
