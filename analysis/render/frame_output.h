#pragma once
// Frames to files: PNG stills and videos through OpenCV (imgcodecs,
// videoio). Files appear atomically (written beside, then renamed).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace hrlq::render {

// RGB, rows top first.
void SavePng(const std::vector<uint8_t>& rgb, int width, int height, const std::filesystem::path& out);

// Text and lines drawn over an image (RGB, rows top first): the composite
// still's time stamps and length scale.
struct ImageLabel {
  double col = 0, row = 0;  // the text's centre, px
  std::string text;
};
struct ImageSegment {
  double col0 = 0, row0 = 0, col1 = 0, row1 = 0;  // px
};
void DrawOverlay(std::vector<uint8_t>* rgb, int width, int height, const std::vector<ImageLabel>& labels,
                 const std::vector<ImageSegment>& segments);

// A video file: .mp4 with H.264 (avc1), else MPEG-4 part 2 (mp4v) where the
// encoder is missing; .avi with MJPG. codec() says which was used.
class VideoFile {
 public:
  // Throws InputError(out) for another extension or when no codec works.
  VideoFile(const std::filesystem::path& out, double fps, int width, int height);
  ~VideoFile();
  void Add(const std::vector<uint8_t>& rgb);
  // Closes the file and renames it into place.
  void Finish();
  const std::string& codec() const { return codec_; }
  int frames() const { return frames_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::filesystem::path out_, tmp_;
  std::string codec_;
  int width_, height_, frames_ = 0;
  bool finished_ = false;
};

}  // namespace hrlq::render
