#pragma once
// Policies Modulating Trajectory Generators (PMTG; Iscen et al. 2018), as the
// paper uses it: four trajectory generators (TGs), one per leg, in leg order
// front-left, back-left, front-right, back-right. Each produces a (swing,
// extension) pair in the units of sim/leg_model.h; the policy modulates them
// with 8 parameters and adds 8 bounded residuals; the sum goes through
// LegToMotorAngles to 8 motor angles.
//
// One low-level step (Pmtg::Step), given the policy's 16 outputs u:
//   1. TG parameters (8): u[8..11] -> frequency_hz of legs 0..3,
//      u[12..15] -> intensity (amplitude) of legs 0..3; each u is clipped to
//      [-1, 1] and mapped piecewise linearly onto its ParameterRange so that
//      u = -1, 0, 1 give min, default, max (MapUnitToRange); then the
//      frequencies are pulled towards their mean by frequency_coupling.
//   2. Each leg's phase advances by frequency_hz * control_period_s cycles
//      (2 pi f dt rad; unevenly over the cycle when swing_stance_ratio != 1).
//   3. Each TG's output at the new phase (order as in tg_simple: advance, then
//      evaluate), with phase phi in [0, 2 pi) and intensity I:
//        swing     = I * swing_amplitude * cos(phi)
//        extension = walking_height - I * A(phi) * sin(phi),
//        A = stance_amplitude for phi in [0, pi) (the stance half: the foot
//        sweeps from front to back, so the robot moves forward), lift_amplitude
//        for phi in [pi, 2 pi) (the swing half: sin < 0, the leg shortens and
//        the foot returns to the front in the air).
//      Leg-model extension grows as the leg shortens, so a positive
//      lift_amplitude lifts the foot and a positive stance_amplitude pushes.
//   4. Residuals (8): u[2l] (swing) and u[2l+1] (extension) of leg l, clipped
//      to [-1, 1] and scaled by residual_range, are added to the TG output.
//      (Scaled rather than clipped at +-residual_range so that every one of
//      the 16 outputs lives in [-1, 1] and one search step size suits all.)
//
// The shape is tg_simple's asymmetric sine (bulletphysics/bullet3,
// pybullet_envs/minitaur/agents/trajectory_generator) converted from its leg
// model (radians around motors at pi/2) to ours (units of pi/4, extension
// reversed, reset pose at extension 0.5): multiply its amplitudes by 4/pi and
// flip the sign of its extension amplitudes.
//
// Why per-leg frequency and intensity as the 8 parameters: the paper's 8 PMTG
// parameters with one TG per leg suggest two per leg. The public wrapper
// modulates a shared time scale, intensity, walking height and swing/stance
// ratio (4 numbers for coupled legs). Steering with legs that only move in the
// sagittal plane needs a left/right difference in stride: per-leg intensity
// gives it directly, per-leg frequency lets the legs change their timing
// (gait). Walking height and the swing/stance ratio stay fixed settings here;
// the extension residuals still let the policy shift the height by +-0.15.
//
// With all outputs zero the TGs run at the default frequency and intensity in
// the default gait, so a zero-initialised policy already steps forward.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "sim/leg_model.h"
#include "sim/robot_model.h"

namespace hrlq {

using Vec16 = Eigen::Matrix<double, 16, 1>;

inline constexpr int kNumLegs = 4;
inline constexpr int kPmtgActionDim = 16;  // 8 residuals + 8 TG parameters
inline constexpr int kPmtgStateDim = 8;    // sin and cos of each leg's phase

// A policy output u in [-1, 1] maps to [min, max] with u = 0 at default_value.
struct ParameterRange {
  double min = 0;
  double default_value = 0;
  double max = 0;
};

// Clips u to [-1, 1], then default + u (max - default) for u >= 0 and
// default + u (default - min) for u < 0 (one linear piece per side, so the
// default is independent of the range's midpoint). NaN maps to the default.
double MapUnitToRange(double u, const ParameterRange& range);

// Leg phase offsets (fraction of a cycle, leg order) of the public wrapper's
// named gaits: walk 0, .25, .5, .75; trot 0, .5, .5, 0; bound 0, .5, 0, .5;
// pace 0, 0, .5, .5; pronk 0, 0, 0, 0.
std::optional<Eigen::Vector4d> GaitPhaseOffsets(const std::string& gait_name);
std::vector<std::string> GaitNames();

struct PmtgOptions {
  // Low-level control period, s: the phase advances by frequency * this per
  // step. The paper's 6 ms; must equal the simulation's control period.
  double control_period_s = 0.006;
  // Initial phase of each leg as a fraction of a cycle, in [0, 1). Default:
  // the trot (diagonal legs together; GaitPhaseOffsets("trot")).
  //
  // The defaults below were chosen by running the zero-output policy for 10 s
  // in the default simulation (SimOptions::Preset("default")): trot, 2.5 Hz,
  // intensity 0.5, walking height 0.3 walks 3.5 m forward (+x), drifts 3 mm
  // sideways, turns 0.004 rad, with |roll|, |pitch| <= 0.11 rad and the base
  // never below 0.153 m. At walking height 0.5 the walk gait tilts more than
  // the trot (0.19 against 0.11 rad) and goes half as far; intensity 1 (tg_simple's default) drops the
  // base under the 0.13 m "fallen" height within 0.1 s, because a 0.64 swing
  // shortens the stance legs' vertical reach.
  Eigen::Vector4d leg_phase_offsets{0.0, 0.5, 0.5, 0.0};
  // Per-leg gait frequency, Hz (the public wrapper's time-scale range [0, 3]).
  // The default is what the zero-output policy walks at.
  ParameterRange frequency_hz{0.0, 2.5, 3.0};
  // Per-leg intensity: scales the whole TG motion (tg_simple's range [0, 1.5]).
  ParameterRange intensity{0.0, 0.5, 1.5};
  // Time in stance over time in swing (phase speed in swing over phase speed
  // in stance), [0.2, 5]; 1 is a symmetric sine. Fixed, not modulated.
  double swing_stance_ratio = 1.0;
  // Leg-model extension at the centre of the motion; 0.5 is the reset pose,
  // smaller is a longer leg (a taller stance).
  double walking_height = 0.3;
  // Swing amplitude at intensity 1 (tg_simple's 0.5 rad = 0.64 here).
  double swing_amplitude = 0.64;
  // Extension amplitude in the swing half; > 0 lifts the foot (tg_simple's
  // 0.9 rad = 1.15 here).
  double lift_amplitude = 1.15;
  // Extension amplitude in the stance half; > 0 lengthens the leg (pushes).
  // tg_simple's -0.02 rad is -0.025 here, a slight bend.
  double stance_amplitude = -0.025;
  // Residual scale: a residual output in [-1, 1] adds at most this to swing
  // and to extension (the public wrapper's 0.15).
  double residual_range = 0.15;
  // How far the four legs' frequencies are pulled to their mean, in [0, 1]:
  // leg l runs at (1 - c) f_l + c mean(f). 0 (the default): each leg at its
  // own mapped frequency, so unequal frequency outputs change the legs' phase
  // offsets, i.e. the gait, for as long as they last (a fixed latent command
  // whose frequency outputs differ by 0.1 Hz turns the trot into another gait
  // within 5 s). 1: one frequency for all legs, the gait stays at
  // leg_phase_offsets (as the public wrapper's shared time scale); the four
  // frequency outputs then act only through their mean.
  double frequency_coupling = 0.0;

  // Names the first violated constraint in *error, e.g.
  // "frequency_hz.min: -1 is below 0".
  bool IsValid(std::string* error) const;
};

// The fields of a ParameterRange and of PmtgOptions, in the policy file's
// order: the one list its reader, writer and comparison go through
// (control/policy_io.cc). `Fields` has Field(key, double*),
// Field(key, Eigen::Vector4d*) and Section(key, visit).
template <class Fields>
void VisitParameterRange(Fields& f, ParameterRange* r) {
  f.Field("min", &r->min);
  f.Field("default", &r->default_value);
  f.Field("max", &r->max);
}

template <class Fields>
void VisitPmtgOptions(Fields& f, PmtgOptions* o) {
  f.Field("control_period_s", &o->control_period_s);
  f.Field("leg_phase_offsets", &o->leg_phase_offsets);
  f.Section("frequency_hz", [&](Fields& r) { VisitParameterRange(r, &o->frequency_hz); });
  f.Section("intensity", [&](Fields& r) { VisitParameterRange(r, &o->intensity); });
  f.Field("swing_stance_ratio", &o->swing_stance_ratio);
  f.Field("walking_height", &o->walking_height);
  f.Field("swing_amplitude", &o->swing_amplitude);
  f.Field("lift_amplitude", &o->lift_amplitude);
  f.Field("stance_amplitude", &o->stance_amplitude);
  f.Field("residual_range", &o->residual_range);
  // Added after format 1's first files: absent means the default (and the
  // default is not written, so policies that do not use it keep their bytes).
  f.FieldWithDefault("frequency_coupling", &o->frequency_coupling, 0.0);
}

// Per-rollout state of the four TGs.
struct PmtgState {
  Eigen::Vector4d phase_rad = Eigen::Vector4d::Zero();  // per leg, [0, 2 pi)
  // sin and cos of phase_rad, kept in step with it (the policy's TG input).
  Eigen::Vector4d sin_phase = Eigen::Vector4d::Zero();
  Eigen::Vector4d cos_phase = Eigen::Vector4d::Ones();
};

// The 8 TG parameters after mapping.
struct TgParameters {
  Eigen::Vector4d frequency_hz = Eigen::Vector4d::Zero();  // per leg
  Eigen::Vector4d intensity = Eigen::Vector4d::Zero();     // per leg
};

struct PmtgOutput {
  TgParameters tg;                   // the parameters used in this step
  LegPose tg_pose;                   // the TGs' output (before residuals)
  LegPose residual;                  // the scaled residuals
  LegPose legs;                      // tg_pose + residual, what LegToMotorAngles received
  Vec8 motor_angles = Vec8::Zero();  // rad, motor convention
};

// Box that PMTG's output never leaves for any action (any finite u; outputs
// are clipped to [-1, 1] first).
struct PmtgBounds {
  double max_abs_swing = 0;
  double min_extension = 0, max_extension = 0;
  double min_motor_angle_rad = 0, max_motor_angle_rad = 0;
};

// Phase after advancing `phase_rad` by `cycles` (>= 0) of the asymmetric
// integrator: the stance half [0, pi) takes ratio / (1 + ratio) of a cycle,
// the swing half [pi, 2 pi) the rest, so one cycle always returns to the same
// phase. Result in [0, 2 pi).
double AdvancePhase(double phase_rad, double cycles, double swing_stance_ratio);

// One TG's (swing, extension) at a phase (see the formula above).
void TrajectoryGeneratorPose(const PmtgOptions& options, double phase_rad, double intensity, double* swing,
                             double* extension);

// The 8 TG parameters from policy outputs u[8..15] (size 16 action), the
// frequencies after frequency_coupling.
TgParameters MapTgParameters(const PmtgOptions& options, const Eigen::Ref<const Vec16>& action);

PmtgBounds ComputePmtgBounds(const PmtgOptions& options);

// The four TGs: an immutable model (shareable across threads) whose state
// lives in PmtgState, one per rollout.
class Pmtg {
 public:
  // Throws InputError(source, 0, "pmtg.<field>", ...) if options are invalid.
  explicit Pmtg(const PmtgOptions& options, const std::string& source = "pmtg options");

  const PmtgOptions& options() const { return options_; }

  // The state at the start of an episode: phases at the gait's offsets.
  PmtgState InitialState() const;
  void Reset(PmtgState* state) const { *state = InitialState(); }

  // The low level's TG input: sin and cos of each leg's phase,
  // [sin phi0, cos phi0, sin phi1, cos phi1, ..., cos phi3] (8).
  void Observe(const PmtgState& state, Eigen::Ref<Eigen::VectorXd> out) const;

  // One low-level step (see the header comment): reads the 16 policy outputs,
  // advances the phases, returns the leg poses and motor angles.
  PmtgOutput Step(const Eigen::Ref<const Vec16>& action, PmtgState* state) const;

 private:
  PmtgOptions options_;
};

}  // namespace hrlq
