#include "logs/mocap.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace hrlq::logs {
namespace {

const char* kLayout =
    "min_markers: 3\n"
    "markers:\n"
    "  - {id: 1, position: [0.1, 0.05, 0.02]}\n"
    "  - {id: 2, position: [0.1, -0.05, 0.02]}\n"
    "  - {id: 7, position: [-0.1, 0.0, 0.04]}\n";

const char* kMarkers =
    "# hrlq-mocap: 1\n"
    "# kind: markers\n"
    "# units: mm\n"
    "# up: y\n"
    "time_s,marker_id,x,y,z,confidence\n"
    "10.0,1,1000,200,-3000,1\n"
    "10.0,2,1100,200,-3000,0.5\n"
    "10.0,7,1200,200,-3000,-1\n"
    "10.01,1,1000,210,-3000,1\n";

std::string ErrorOf(const std::string& text, const MocapFormat& declared = {}, bool with_layout = true) {
  const MarkerLayout layout = ParseMarkerLayout(kLayout, "layout.yaml");
  try {
    ParseMocapCsv(text, "cap.csv", declared, with_layout ? &layout : nullptr);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Mocap, MarkersInMillimetresYUpBecomeMetresZUp) {
  const MarkerLayout layout = ParseMarkerLayout(kLayout, "layout.yaml");
  const MocapLog log = ParseMocapCsv(kMarkers, "cap.csv", {}, &layout);
  ASSERT_EQ(log.frames.size(), 2u);
  ASSERT_EQ(log.frames[0].markers.size(), 2u);  // confidence -1: not seen
  // Y up (x, y, z) -> Z up (x, -z, y), mm -> m.
  EXPECT_TRUE(log.frames[0].markers[0].position.isApprox(Eigen::Vector3d(1.0, 3.0, 0.2)));
  EXPECT_EQ(log.frames[1].markers[0].line, 9);
  const MocapSummary s = Summarise(log, &layout);
  EXPECT_EQ(s.frames_below_min, 2);
  EXPECT_NEAR(s.rate_hz, 100, 1e-6);
}

TEST(Mocap, RigidBodyRoundTripInEitherQuaternionOrder) {
  MocapLog log;
  log.kind = MocapKind::kRigidBody;
  for (int i = 0; i < 3; ++i) {
    MocapFrame f;
    f.t_s = 0.1 * i;
    f.position = {0.5 * i, 1.0, 0.2};
    f.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d::UnitZ()));
    log.frames.push_back(f);
  }
  for (auto q : {QuaternionOrder::kWxyz, QuaternionOrder::kXyzw}) {
    MocapFormat fmt_out;
    fmt_out.units = LengthUnit::kMillimetre;
    fmt_out.up = UpAxis::kY;
    fmt_out.quaternion = q;
    const MocapLog back = ParseMocapCsv(FormatMocapCsv(log, fmt_out), "rb.csv");
    ASSERT_EQ(back.frames.size(), 3u);
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE((back.frames[i].position - log.frames[i].position).norm() < 1e-6);
      EXPECT_NEAR(back.frames[i].orientation.angularDistance(log.frames[i].orientation), 0, 1e-8);
    }
  }
}

TEST(Mocap, UndeclaredOrConflictingFormatIsAnError) {
  std::string no_units = kMarkers;
  no_units.erase(no_units.find("# units: mm\n"), 12);
  EXPECT_EQ(ErrorOf(no_units), "cap.csv: units: not declared: add '# units: m|mm' or --mocap-units");
  MocapFormat flags;
  flags.units = LengthUnit::kMetre;
  EXPECT_EQ(ErrorOf(no_units, flags), "");
  EXPECT_EQ(ErrorOf(kMarkers, flags), "cap.csv:3: units: the file declares 'mm' but the flag says 'm'");
}

TEST(Mocap, BadFramesNameLineAndColumn) {
  const std::string head = "# kind: markers\n# units: m\n# up: z\ntime_s,marker_id,x,y,z,confidence\n";
  EXPECT_EQ(ErrorOf(head + "1,1,0,0,0,1\n0.5,1,0,0,0,1\n"),
            "cap.csv:6: time_s: time goes backwards: 0.5 s after 1 s (line 5)");
  EXPECT_EQ(ErrorOf(head + "1,1,nan,0,0,1\n"), "cap.csv:5: x: not finite: nan");
  EXPECT_EQ(ErrorOf(head + "1,4,0,0,0,1\n"), "cap.csv:5: marker_id: marker 4 is not in the marker layout layout.yaml");
  EXPECT_EQ(ErrorOf(head + "1,1,0,0,0,1\n1,1,0,0,0,1\n"),
            "cap.csv:6: marker_id: marker 1 twice in the frame at 1 s (line 5)");
  EXPECT_EQ(ErrorOf("# kind: markers\n# units: m\n# up: z\ntime_s,marker_id,x,y,confidence\n1,1,0,0,1\n"),
            "cap.csv:1: z: missing column");
  EXPECT_EQ(ErrorOf(head), "cap.csv: no frames");
}

TEST(MarkerLayout, RejectsDuplicatesAndShortPositions) {
  EXPECT_THROW(ParseMarkerLayout("markers:\n  - {id: 1, position: [0, 0, 0]}\n  - {id: 1, position: [1, 0, 0]}\n"
                                 "  - {id: 2, position: [0, 1, 0]}\n",
                                 "l.yaml"),
               InputError);
  try {
    ParseMarkerLayout("markers:\n  - {id: 1, position: [0, 0]}\n", "l.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("l.yaml:2: markers[0].position: expected [x, y, z]"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace hrlq::logs
