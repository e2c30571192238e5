#pragma once
// Motion-capture frames from a CSV, and the marker layout of the robot.
//
// The CSV (documented in analysis/logs/README.md) starts with directive
// comment lines, then a header row, then one row per observation:
//
//   # hrlq-mocap: 1
//   # kind: markers            markers | rigid_body
//   # units: mm                m | mm
//   # up: y                    y | z
//   # quaternion: wxyz         wxyz | xyzw   (rigid_body only)
//   # synthetic: ...           free text (the emulator labels its files)
//   markers:     time_s,marker_id,x,y,z,confidence   (one row per visible marker;
//                rows of one frame share time_s; confidence <= 0: not seen)
//   rigid_body:  time_s,x,y,z,q0,q1,q2,q3           (q in the declared order)
//
// Units, up axis and quaternion order are never guessed: each must be
// declared in the file or by the caller (flags), and the two must agree.
// Frames are converted on reading to the suite's convention: metres, Z up,
// right-handed; a Y-up frame (x, y up, z) becomes (x, -z, y), a rotation.
// A rigid body's own axes must be the robot's (x forward, y left, z up).
//
// Errors (InputError naming the file, the line and the column): a missing
// or undeclared directive, a missing column, a non-number or NaN, time going
// backwards, a marker id not in the layout (when a layout is given), a
// repeated marker in one frame, a quaternion of zero length, no frames.
#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"

namespace hrlq::logs {

enum class MocapKind { kMarkers, kRigidBody };
enum class LengthUnit { kMetre, kMillimetre };
enum class UpAxis { kY, kZ };
enum class QuaternionOrder { kWxyz, kXyzw };

// The declarations that the file or the flags make; unset = not declared.
struct MocapFormat {
  std::optional<MocapKind> kind;
  std::optional<LengthUnit> units;
  std::optional<UpAxis> up;
  std::optional<QuaternionOrder> quaternion;
  std::string synthetic;  // label, empty if none
};

struct MarkerObservation {
  int id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m, Z up
  double confidence = 1;                               // > 0 (rows with confidence <= 0 are dropped)
  int line = 0;                                        // CSV line, for messages
};

struct MocapFrame {
  double t_s = 0;                                      // capture clock, s
  int line = 0;                                        // first CSV line of the frame
  std::vector<MarkerObservation> markers;              // kind markers
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // kind rigid_body: m, Z up
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

struct MocapLog {
  std::string source;
  MocapFormat format;  // resolved: every field needed is set
  MocapKind kind = MocapKind::kMarkers;
  std::vector<MocapFrame> frames;
};

// Marker positions in the robot's body frame (x forward, y left, z up; m).
// YAML: markers: [{id: 3, position: [0.1, 0.05, 0.02]}, ...], min_markers: 3
// Each coordinate within kMaxMarkerOffsetM of the origin (the robot is 0.4 m).
inline constexpr double kMaxMarkerOffsetM = 2.0;
struct MarkerLayout {
  std::string source;
  std::vector<int> ids;
  std::vector<Eigen::Vector3d> body_positions;  // m
  int min_markers = 3;                          // fewer visible in a frame: no pose
  int IndexOf(int id) const;                    // -1 if absent
};

MarkerLayout ReadMarkerLayout(const std::filesystem::path& path);
MarkerLayout ParseMarkerLayout(const std::string& text, const std::string& source);
std::string FormatMarkerLayout(const MarkerLayout& layout);

// `declared` are the flags' declarations (override nothing: a flag that
// disagrees with the file is an error). `layout` may be null (ids unchecked).
MocapLog ReadMocapCsv(const std::filesystem::path& path, const MocapFormat& declared = {},
                      const MarkerLayout* layout = nullptr);
MocapLog ParseMocapCsv(const std::string& text, const std::string& source, const MocapFormat& declared = {},
                       const MarkerLayout* layout = nullptr);

// Writes frames (Z up, m internally) in the given declared format.
std::string FormatMocapCsv(const MocapLog& log, const MocapFormat& format);

// From the suite's Z-up frame to the declared one and back.
Eigen::Vector3d ToZUp(const Eigen::Vector3d& p, UpAxis up);
Eigen::Vector3d FromZUp(const Eigen::Vector3d& p, UpAxis up);

struct MocapSummary {
  int frames = 0;
  double start_s = 0, end_s = 0;
  double median_period_s = 0, rate_hz = 0;
  int gaps = 0;  // inter-frame intervals over 1.5 median periods
  double longest_gap_s = 0;
  double mean_markers = 0;   // markers per frame (kind markers)
  int frames_below_min = 0;  // frames with fewer markers than the layout's minimum (if given)
};
MocapSummary Summarise(const MocapLog& log, const MarkerLayout* layout = nullptr);
std::string FormatSummary(const MocapSummary& s, const MocapLog& log);

// CSV of frames: markers as read (time_s, marker_id, x_m, y_m, z_m,
// confidence, Z up); rigid bodies as time_s, x_m, y_m, z_m, qw, qx, qy, qz.
void WriteMocapFramesCsv(const MocapLog& log, std::ostream& out);

std::string ToString(MocapKind k);
std::string ToString(LengthUnit u);
std::string ToString(UpAxis u);
std::string ToString(QuaternionOrder q);
// A declaration of the file's merged with the flag's: the flag fills what
// the file leaves out; a flag that contradicts the file is an InputError
// naming the source, the line (0: a binary file's) and the key. Both capture
// readers (CSV, C3D) merge through it.
template <class T>
void MergeDeclaration(const std::string& source, int line, const char* key, std::optional<T>& file_value,
                      const std::optional<T>& flag_value);

// Parse a directive or flag value; nullopt if unknown.
std::optional<MocapKind> ParseMocapKind(const std::string& s);
std::optional<LengthUnit> ParseLengthUnit(const std::string& s);
std::optional<UpAxis> ParseUpAxis(const std::string& s);
std::optional<QuaternionOrder> ParseQuaternionOrder(const std::string& s);

template <class T>
void MergeDeclaration(const std::string& source, int line, const char* key, std::optional<T>& file_value,
                      const std::optional<T>& flag_value) {
  if (file_value && flag_value && *file_value != *flag_value)
    throw InputError(
        source, line, key,
        "the file declares '" + ToString(*file_value) + "' but the flag says '" + ToString(*flag_value) + "'");
  if (!file_value) file_value = flag_value;
}

}  // namespace hrlq::logs
