#include "logs/c3d.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "cli_fixture.h"
#include "core/error.h"
#include "logs/log_kind.h"

namespace hrlq::logs {
namespace {

MocapLog ThreeMarkers() {
  MocapLog log;
  log.kind = MocapKind::kMarkers;
  for (int k = 0; k < 4; ++k) {
    MocapFrame f;
    f.t_s = 0.5 + k * 0.01;
    for (int id : {1, 2, 5}) {
      if (k == 2 && id == 2) continue;  // not seen in the third frame
      MarkerObservation m;
      m.id = id;
      m.position = Eigen::Vector3d(0.1 * id + 0.001 * k, -0.02 * id, 0.25 + 0.0005 * k);
      f.markers.push_back(m);
    }
    log.frames.push_back(f);
  }
  return log;
}

// Write, read, identical points (to float32 storage); writing what was read
// gives the same bytes; the gap stays a gap; the start time is kept.
TEST(C3d, WriteReadRoundTrip) {
  const MocapLog in = ThreeMarkers();
  for (const UpAxis up : {UpAxis::kZ, UpAxis::kY})
    for (const LengthUnit units : {LengthUnit::kMillimetre, LengthUnit::kMetre}) {
      C3dWriteOptions o;
      o.up = up;
      o.units = units;
      const std::string bytes = FormatMocapC3d(in, o);
      ASSERT_TRUE(LooksLikeC3d(bytes));
      const MocapLog out = ParseMocapC3d(bytes, "round.c3d");
      EXPECT_EQ(*out.format.units, units);
      EXPECT_EQ(*out.format.up, up);
      ASSERT_EQ(out.frames.size(), in.frames.size());
      for (size_t k = 0; k < in.frames.size(); ++k) {
        EXPECT_NEAR(out.frames[k].t_s, in.frames[k].t_s, 1e-12);
        ASSERT_EQ(out.frames[k].markers.size(), in.frames[k].markers.size()) << k;
        for (size_t j = 0; j < in.frames[k].markers.size(); ++j) {
          EXPECT_EQ(out.frames[k].markers[j].id, in.frames[k].markers[j].id);
          EXPECT_LT((out.frames[k].markers[j].position - in.frames[k].markers[j].position).norm(), 1e-6);
        }
      }
      EXPECT_EQ(FormatMocapC3d(out, o), bytes);
    }
}

void U16(std::string& s, size_t at, int v) {
  s[at] = static_cast<char>(v & 0xff);
  s[at + 1] = static_cast<char>((v >> 8) & 0xff);
}
void F32(std::string& s, size_t at, float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  for (int i = 0; i < 4; ++i) s[at + i] = static_cast<char>((u >> (8 * i)) & 0xff);
}

// A C3D file built byte by byte from the format's description (not by our
// writer): integer storage with scale 0.5, two points labelled LFT1 and
// RGT2, two frames from frame 3 at 50 Hz, the second point unseen (negative
// residual word) in the first frame, an analog sample per frame to skip.
std::string ByHand() {
  std::string h(512, '\0');
  h[0] = 2;           // parameter section: block 2
  h[1] = 0x50;        // key
  U16(h, 2, 2);       // points
  U16(h, 4, 1);       // analog measurements per frame
  U16(h, 6, 3);       // first frame
  U16(h, 8, 4);       // last frame
  F32(h, 12, 0.5f);   // scale: positive, integer storage
  U16(h, 16, 3);      // data: block 3
  F32(h, 20, 50.0f);  // frame rate
  std::string p(512, '\0');
  p[0] = 1;
  p[1] = 0x50;
  p[2] = 1;   // one parameter block
  p[3] = 84;  // Intel
  size_t at = 4;
  auto entry = [&](int id, const std::string& name, const std::string& body) {
    p[at] = static_cast<char>(name.size());
    p[at + 1] = static_cast<char>(id);
    p.replace(at + 2, name.size(), name);
    U16(p, at + 2 + name.size(), static_cast<int>(2 + body.size()));
    p.replace(at + 4 + name.size(), body.size(), body);
    at += 4 + name.size() + body.size();
  };
  entry(-1, "POINT", std::string("\x03", 1) + "3-D");  // a group with a description
  entry(1, "UNITS", std::string("\xff\x01\x02", 3) + "mm" + std::string(1, '\0'));
  entry(1, "Y_SCREEN", std::string("\xff\x01\x02", 3) + "+Z" + std::string(1, '\0'));
  entry(1, "LABELS", std::string("\xff\x02\x04\x02", 4) + "LFT1RGT2" + std::string(1, '\0'));
  p[at] = 0;  // end
  std::string d(512, '\0');
  auto point = [&](size_t q, int x, int y, int z, int residual) {
    U16(d, q, x);
    U16(d, q + 2, y);
    U16(d, q + 4, z);
    U16(d, q + 6, residual);
  };
  // Frame 3: point 1 (10, 20, 30) * 0.5 mm, residual word 0x0201; point 2 unseen.
  point(0, 10, 20, 30, 0x0201);
  point(8, 0, 0, 0, -1);
  U16(d, 16, 7);  // the analog sample
  // Frame 4: point 1 (-4, 0, 2) * 0.5, point 2 (100, 200, 300) * 0.5.
  point(18, -4, 0, 2, 0);
  point(26, 100, 200, 300, 0x0103);
  U16(d, 34, 9);
  return h + p + d;
}

TEST(C3d, AFileBuiltFromTheSpecificationReads) {
  const MocapLog log = ParseMocapC3d(ByHand(), "hand.c3d");
  ASSERT_EQ(log.frames.size(), 2u);
  EXPECT_DOUBLE_EQ(log.frames[0].t_s, 2.0 / 50);  // frame 3 of a capture starting at frame 1
  EXPECT_DOUBLE_EQ(log.frames[1].t_s, 3.0 / 50);
  ASSERT_EQ(log.frames[0].markers.size(), 1u);
  EXPECT_EQ(log.frames[0].markers[0].id, 1);
  EXPECT_LT((log.frames[0].markers[0].position - Eigen::Vector3d(0.005, 0.010, 0.015)).norm(), 1e-15);
  ASSERT_EQ(log.frames[1].markers.size(), 2u);
  EXPECT_LT((log.frames[1].markers[0].position - Eigen::Vector3d(-0.002, 0, 0.001)).norm(), 1e-15);
  EXPECT_EQ(log.frames[1].markers[1].id, 2);
  EXPECT_LT((log.frames[1].markers[1].position - Eigen::Vector3d(0.05, 0.1, 0.15)).norm(), 1e-15);
}

std::string ErrorOf(const std::string& bytes, const MocapFormat& declared = {}) {
  try {
    ParseMocapC3d(bytes, "bad.c3d", declared);
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "bad.c3d");
    return e.what();
  }
  ADD_FAILURE() << "accepted";
  return "";
}

TEST(C3d, BadFilesAreOneLineNamingTheFileAndTheByte) {
  const std::string good = ByHand();
  EXPECT_NE(ErrorOf(good.substr(0, 300)).find("byte 0: the header block runs past the end"), std::string::npos);
  std::string key = good;
  key[1] = 0x51;
  EXPECT_NE(ErrorOf(key).find("byte 1: not a C3D file"), std::string::npos);
  std::string dec = good;
  dec[512 + 3] = 85;
  EXPECT_NE(ErrorOf(dec).find("byte 515: processor type 85 (DEC)"), std::string::npos);
  EXPECT_NE(ErrorOf(good.substr(0, 1024 + 20)).find("frames of 2 points need"), std::string::npos);
  std::string frames = good;
  U16(frames, 8, 2);  // last frame before the first
  EXPECT_NE(ErrorOf(frames).find("byte 8: 0 frames"), std::string::npos);
  std::string offset = good;
  U16(offset, 512 + 4 + 2 + 5, 4000);  // the group's offset points past the section
  EXPECT_NE(ErrorOf(offset).find("offset points outside the parameter section"), std::string::npos);
  std::string units = good;
  units.replace(units.find("mm"), 2, "ft");
  EXPECT_NE(ErrorOf(units).find("POINT:UNITS 'ft'"), std::string::npos);
  MocapFormat metres;
  metres.units = LengthUnit::kMetre;
  EXPECT_NE(ErrorOf(good, metres).find("units: the file declares 'mm' but the flag says 'm'"), std::string::npos);
  std::string nan = good;
  F32(nan, 12, std::numeric_limits<float>::quiet_NaN());
  EXPECT_NE(ErrorOf(nan).find("byte 12: scale factor"), std::string::npos);
}

// hrl log show reads a C3D capture as it reads the CSV (by its name, or by
// its content under another name).
using C3dCli = hrlq::testing::CliTest;
TEST_F(C3dCli, LogShowReadsACapture) {
  for (const char* name : {"capture.c3d", "capture.bin"}) {
    {
      C3dWriteOptions o;
      o.synthetic = "SYNTHETIC test capture";
      std::ofstream(Path(name), std::ios::binary) << FormatMocapC3d(ThreeMarkers(), o);
    }
    const auto r = Hrl(std::string("log show ") + Path(name));
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("frames: 4"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("synthetic: SYNTHETIC test capture"), std::string::npos) << r.out;
  }
}

}  // namespace
}  // namespace hrlq::logs
