#pragma once
// The hardware emulator: SYNTHETIC "real" logs, made by simulating a policy
// on a robot perturbed as a real one is, and recording it as the robot's
// logger and a motion-capture system would. No real logs are within the
// suite's reach; these stand in for them in tests and demonstrations, and
// every file written says that it is synthetic.
//
// The robot (what differs from the nominal simulation):
//   lower ground friction (foot slip), weaker motors (strength ratio),
//   extra actuation and sensing latency; the robot log has communication
//   drops (bursts of info_valid = false steps), trailing pre-allocated unused
//   steps, IMU angles with noise, and a dead-reckoned base position (truth
//   plus a random-walk drift) or none (zeros), as on the hardware.
// The motion capture:
//   markers at `layout` positions on the base, each frame at capture times
//   t_mocap = clock_offset_s + (1 + clock_drift) t_robot, at capture_rate_hz;
//   a mocap frame rotated by frame_yaw_rad and shifted from the path frame:
//     p_path(x, y) = R(frame_yaw_rad) p_mocap(x, y) + frame_shift_m;
//   Gaussian marker noise, markers hidden when they face away from the
//   cameras (the body occludes them) or at random (legs), dropped frames;
//   written in millimetres, Y up.
//   every frame at a whole period of the capture's own clock (frame n at
//   n / capture_rate_hz, as a capture system numbers its frames: the clock
//   offset need not be a whole frame); written as CSV, or as C3D (a dropped
//   frame is then a frame in which every marker is a gap).
// The body: a point mass (payload_kg at payload_position_m, ModelOptions)
// added to the base, for the body's mass and its centre.
// Not modelled: camera calibration error, marker swaps.
#include <Eigen/Core>
#include <filesystem>
#include <string>

#include "control/hierarchical_policy.h"
#include "logs/mocap.h"
#include "logs/robot_log.h"
#include "replay/replay.h"
#include "sim/sim_options.h"
#include "task/path.h"

namespace hrlq::replay {

struct HardwareEmulatorOptions {
  // --- robot ---
  double ground_friction = 0.6;       // nominal 1.0: the feet slip more
  double motor_strength_ratio = 0.9;  // nominal 1.0
  double extra_latency_s = 0.004;     // added to the PD and control latencies
  // The body's mass and its centre: a point mass on the base (the robot's
  // battery and cabling against its URDF), kg and m in the base frame.
  double payload_kg = 0.25;
  Eigen::Vector3d payload_position_m = Eigen::Vector3d(0.03, -0.015, 0.0);
  double time_limit_s = 10;  // episode length, s
  // The run stops at a fall, the goal or the time limit, or on leaving the
  // arena: the path's region widened by this much per side (arena.h), m.
  double arena_margin_m = 0.3;
  double drop_rate_per_s = 2;  // communication drops (bursts), per second
  int drop_max_steps = 4;      // a burst lasts 1 .. this many steps
  int preallocated_unused_steps = 100;
  double imu_noise_rad = 0.002;  // on the logged roll, pitch, yaw
  bool log_position = true;      // dead-reckoned base position; false: zeros
  double odometry_drift_m_per_sqrt_s = 0.01;
  // --- motion capture ---
  double capture_rate_hz = 120;
  enum class MocapFormat { kCsv, kC3d } mocap_format = MocapFormat::kCsv;  // mocap.csv or mocap.c3d
  double clock_offset_s = 12.345;                                          // mocap clock at the robot's t = 0
  double clock_drift = 2e-4;                                               // relative rate error of the robot's clock
  double frame_yaw_rad = 0.5;
  Eigen::Vector2d frame_shift_m = Eigen::Vector2d(0.8, -0.4);
  double marker_noise_m = 0.0015;
  double random_occlusion = 0.05;  // probability a visible marker is hidden anyway
  double frame_drop = 0.01;        // probability a frame is missing
  // Capture before the robot's t = 0 (standing) and after its end, s.
  double capture_lead_s = 0.5, capture_tail_s = 0.3;
  uint64_t seed = 1;

  bool IsValid(std::string* error) const;
};

// The shipped synthetic marker layout: eight markers on the Minitaur's base
// (top face and sides), body frame, m.
logs::MarkerLayout SyntheticMarkerLayout();

struct EmulatedRun {
  logs::RobotLog robot;
  logs::MocapLog mocap;  // Z up, metres in memory; written mm, Y up
  logs::MarkerLayout layout;
  std::vector<TrajectorySample> truth;  // the perturbed simulation, path frame
  SimOptions sim;                       // the perturbed simulation's options
  std::vector<HighLevelRecord> decisions;
};

EmulatedRun EmulateHardware(const HierarchicalPolicy& policy, std::shared_ptr<const Path> path,
                            const SimOptions& nominal, const HardwareEmulatorOptions& options);

// The emulated run as a real run for the replay: its robot log, capture and
// marker layout.
RealRunInput AsRealRun(const EmulatedRun& run, const std::string& name);

// Writes robot_log.pb, mocap.csv (or mocap.c3d), layout.yaml, truth.yaml
// (the known perturbation, offsets and transform, and the perturbed
// simulation's config, truth_sim.yaml, for `--sim-config`) and
// truth_trajectory.csv into `dir`.
void WriteEmulatedRun(const EmulatedRun& run, const HardwareEmulatorOptions& options, const std::filesystem::path& dir);

}  // namespace hrlq::replay
