#pragma once
// Motion capture in C3D, the binary format Vicon, Qualisys and OptiTrack
// export: read into the same MocapLog as the CSV (kind markers), and written
// (for tests and the emulator).
//
// Read: the header block, the parameter section and the 3-D point data with
// residuals, in integer (scaled) or float storage, Intel byte order
// (processor type 84; DEC and SGI/MIPS files are refused naming the type).
// Units from POINT:UNITS ("mm" or "m"), the up axis from POINT:Y_SCREEN
// ("+Z": Z up, "+Y": Y up); either missing must be declared by the caller
// (the flags), as for the CSV, and a declaration that disagrees with the
// file is an error. The rate from the header (POINT:RATE when the header
// has none). A point whose residual is negative is not seen in that frame
// (a gap). Marker ids from POINT:LABELS: a label's trailing integer
// ("M3", "marker_12", "7"); labels without one, or two labels of one id,
// number the points 0, 1, ... in their order instead (said in no error:
// the layout's ids are then the point numbers). Analog data are skipped.
//
// Errors: InputError naming the file and the byte offset of what is wrong
// ("robot.c3d: byte 518: parameter entry runs past the parameter section").
#include <string>

#include "logs/mocap.h"

namespace hrlq::logs {

// Whether `bytes` start as a C3D file (the header's key byte 0x50).
bool LooksLikeC3d(const std::string& bytes);

MocapLog ParseMocapC3d(const std::string& bytes, const std::string& source, const MocapFormat& declared = {},
                       const MarkerLayout* layout = nullptr);

struct C3dWriteOptions {
  double rate_hz = 100;  // frames are written at this rate from the first frame's time
  LengthUnit units = LengthUnit::kMillimetre;
  UpAxis up = UpAxis::kZ;
  std::string synthetic;  // written as the parameter SUBJECTS:SYNTHETIC when not empty
};
// A marker log (ids as labels "M<id>") in float storage, Intel byte order.
// Every frame has every id of the log; an id not seen in a frame is written
// with a negative residual. Frames must be at `rate_hz` (t = t0 + k / rate).
std::string FormatMocapC3d(const MocapLog& log, const C3dWriteOptions& options);

}  // namespace hrlq::logs
