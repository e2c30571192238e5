#pragma once
// Policies Modulating Trajectory Generators (PMTG; Iscen et al. 2018): the
// policy's 16 outputs u are 8 residuals (swing, extension per leg, leg order
// front-left, back-left, front-right, back-right) and up to 8 parameters of
// trajectory generators (TGs) that produce a (swing, extension) pair per leg
// in the units of sim/leg_model.h; TG output plus residuals go through
// LegToMotorAngles to 8 motor angles. Two generators (PmtgOptions::generator):
//
// tg_simple (the default): the trajectory generator the paper's authors
// published (bulletphysics/bullet3, pybullet_envs/minitaur/agents/
// trajectory_generator/tg_simple.py, driven by envs_v2/env_wrappers/
// pmtg_wrapper_env.py), re-implemented from its description:
//   - phase integrators, one per group of coupled legs
//     (integrator_coupling: all_coupled 1, front_back 2, left_right 2,
//     diagonal 2, decoupled 4 integrators); a coupled leg keeps its phase
//     offset to its integrator;
//   - the TG parameters, in this order after the 8 residuals: one time scale
//     per integrator (Hz: cycles per second, [0, 3]), ONE intensity
//     ([0, 1.5]), one walking height per walking-height group
//     (walking_height_coupling, same modes; [-0.5, 1.0] rad in the public leg
//     model), and the swing/stance ratio ([0.2, 5]) when
//     variable_swing_stance is on. Each output u, clipped to [-1, 1], maps
//     linearly onto its bounds: lo + (u + 1) / 2 (hi - lo) (the public
//     agents' denormalisation). The count must not exceed 8; with fewer,
//     the trailing outputs are unused (ParameterCount() says how many act);
//   - the rate limits of the public leg controller: intensity rises by at
//     most intensity_rate_cap per step (falls freely), the swing/stance
//     ratio by at most swing_stance_rate_cap, the walking height (public
//     sense: taller) by at most walking_height_rate_cap;
//   - the public wrapper's low-pass filter on all 16 outputs (Butterworth,
//     order filter_order in {1, 2}, cut-off filter_cutoff_hz, sampled at the
//     control rate; 0 = off), applied before mapping. Its history starts at
//     zero outputs, i.e. at the parameters' midpoints (the wrapper starts at
//     zero in physical units, which for the swing/stance ratio lies outside
//     its bounds);
//   - residuals: u[2l], u[2l+1] clipped to [-1, 1] times residual_range
//     (the wrapper's 0.15 rad = 0.191 in our units).
//   Defaults: the configuration the paper's counts (an 8-D TG state, 8 TG
//   parameters) allow: 4 decoupled integrators, 1 intensity, 2
//   walking-height groups, a modulated swing/stance ratio.
//
// per_leg (the project's first TG, kept so that every earlier result reads
// and reruns; a policy file or config whose pmtg section has no `generator`
// is this one):
//   1. TG parameters (8): u[8..11] -> frequency_hz of legs 0..3,
//      u[12..15] -> intensity (amplitude) of legs 0..3; each u is clipped to
//      [-1, 1] and mapped piecewise linearly onto its ParameterRange so that
//      u = -1, 0, 1 give min, default, max (MapUnitToRange); then the
//      frequencies are pulled towards their mean by frequency_coupling.
//      Walking height and swing/stance ratio are fixed settings; no filter.
//
// Both, per step:
//   2. Each leg's phase advances by frequency * control_period_s cycles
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
//
// Units: tg_simple's leg model is in radians around motors at pi/2 with
// extension positive for a longer leg; ours is in units of pi/4 with the
// reset pose at extension 0.5 and extension growing as the leg shortens:
// ours = (4/pi) swing_pub, 0.5 - (4/pi) extension_pub. So its amplitudes
// 0.5, 0.9, -0.02 rad are 0.64, 1.15, -0.025 here, and its walking heights
// [-0.5, 1.0] rad are [-0.773, 1.137] here (PublicWalkingHeight converts).
//
// With all outputs zero the per-leg TGs run at the default frequency and
// intensity in the default gait; tg_simple runs at its parameters' midpoints.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <utility>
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

// Which trajectory generator (see the header comment).
enum class TgGenerator { kTgSimple, kPerLeg };
const std::vector<std::pair<std::string, TgGenerator>>& TgGeneratorNames();

// How legs share a phase integrator or a walking height (tg_simple's coupling
// modes; the group of each leg in leg order FL, BL, FR, BR).
enum class LegCoupling { kAllCoupled, kFrontBack, kLeftRight, kDiagonal, kDecoupled };
const std::vector<std::pair<std::string, LegCoupling>>& LegCouplingNames();
const char* LegCouplingName(LegCoupling c);
// Group index of each leg: all_coupled 0000, front_back 0101, left_right
// 0011, diagonal 0110, decoupled 0123.
std::array<int, 4> LegGroups(LegCoupling c);
int GroupCount(LegCoupling c);

// Bounds of a tg_simple parameter: u in [-1, 1] maps linearly onto [min, max].
struct ParameterBounds {
  double min = 0;
  double max = 0;
};
double MapUnitToBounds(double u, const ParameterBounds& b);

// The public walking height (rad, positive = a longer leg) of our leg-model
// extension, and back.
double PublicWalkingHeight(double extension);
double ExtensionOfPublicWalkingHeight(double height_rad);

struct PmtgOptions {
  // Which TG; the fields below apply to both unless marked.
  TgGenerator generator = TgGenerator::kTgSimple;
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
  // ---- per_leg only ----
  // Per-leg gait frequency, Hz (the public wrapper's time-scale range [0, 3]).
  // The default is what the zero-output policy walks at.
  ParameterRange frequency_hz{0.0, 2.5, 3.0};
  // Per-leg intensity: scales the whole TG motion (tg_simple's range [0, 1.5]).
  ParameterRange intensity{0.0, 0.5, 1.5};
  // Time in stance over time in swing (phase speed in swing over phase speed
  // in stance), [0.2, 5]; 1 is a symmetric sine. per_leg: fixed; tg_simple:
  // the fixed value, or the starting value when variable_swing_stance.
  double swing_stance_ratio = 1.0;
  // per_leg: leg-model extension at the centre of the motion; 0.5 is the
  // reset pose, smaller is a longer leg (a taller stance).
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
  // and to extension. Default: the public wrapper's 0.15 rad (0.191 here);
  // per_leg used 0.15 in our units (PerLegDefaults()).
  double residual_range = 0.6 / 3.14159265358979323846;
  // How far the four legs' frequencies are pulled to their mean, in [0, 1]:
  // leg l runs at (1 - c) f_l + c mean(f). 0 (the default): each leg at its
  // own mapped frequency, so unequal frequency outputs change the legs' phase
  // offsets, i.e. the gait, for as long as they last (a fixed latent command
  // whose frequency outputs differ by 0.1 Hz turns the trot into another gait
  // within 5 s). 1: one frequency for all legs, the gait stays at
  // leg_phase_offsets (as the public wrapper's shared time scale); the four
  // frequency outputs then act only through their mean.
  double frequency_coupling = 0.0;

  // ---- tg_simple only ----
  LegCoupling integrator_coupling = LegCoupling::kDecoupled;
  LegCoupling walking_height_coupling = LegCoupling::kFrontBack;
  // Time scale per integrator, Hz (the wrapper's delta-time multiplier).
  ParameterBounds time_scale_hz{0.0, 3.0};
  ParameterBounds tg_intensity{0.0, 1.5};
  // Walking height as leg-model extension (ours): the public [-0.5, 1.0] rad.
  ParameterBounds tg_walking_height{0.5 - 4.0 / 3.14159265358979323846, 0.5 + 2.0 / 3.14159265358979323846};
  bool variable_swing_stance = true;
  ParameterBounds swing_stance_bounds{0.2, 5.0};
  // Rate limits of the public leg controller, per control step (rises only).
  double intensity_rate_cap = 0.1;
  double swing_stance_rate_cap = 0.4;
  double walking_height_rate_cap = 4.0 / 3.14159265358979323846;  // 1 rad, in extension units
  // The wrapper's action filter: Butterworth low-pass order (0 = off, 1, 2)
  // and cut-off (Hz), at the control rate.
  int filter_order = 1;
  double filter_cutoff_hz = 3.0;
  // The defaults of each generator: PmtgOptions{} is TgSimpleDefaults();
  // PerLegDefaults() is the per_leg TG as every result before tg_simple used
  // it (residual_range 0.15). A pmtg section read from a file starts from the
  // defaults of the generator it names (none: per_leg).
  static PmtgOptions TgSimpleDefaults() { return PmtgOptions{}; }
  static PmtgOptions PerLegDefaults();

  // tg_simple: the number of TG parameters the outputs drive (<= 8).
  int ParameterCount() const;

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
void VisitParameterBounds(Fields& f, ParameterBounds* b) {
  f.Field("min", &b->min);
  f.Field("max", &b->max);
}

// `generator` is written only for tg_simple; a pmtg section without it is
// per_leg (every file written before tg_simple existed), so earlier policy
// files and configs keep their bytes and meaning. Visitors also need
// EnumWithDefault(key, E*, names, default), Enum, Field(key, int*) and
// Field(key, bool*).
template <class Fields>
void VisitPmtgOptions(Fields& f, PmtgOptions* o) {
  f.EnumWithDefault("generator", &o->generator, TgGeneratorNames(), TgGenerator::kPerLeg);
  f.Field("control_period_s", &o->control_period_s);
  f.Field("leg_phase_offsets", &o->leg_phase_offsets);
  if (o->generator == TgGenerator::kPerLeg) {
    f.Section("frequency_hz", [&](Fields& r) { VisitParameterRange(r, &o->frequency_hz); });
    f.Section("intensity", [&](Fields& r) { VisitParameterRange(r, &o->intensity); });
    f.Field("swing_stance_ratio", &o->swing_stance_ratio);
    f.Field("walking_height", &o->walking_height);
  } else {
    f.Enum("integrator_coupling", &o->integrator_coupling, LegCouplingNames());
    f.Enum("walking_height_coupling", &o->walking_height_coupling, LegCouplingNames());
    f.Section("time_scale_hz", [&](Fields& r) { VisitParameterBounds(r, &o->time_scale_hz); });
    f.Section("intensity", [&](Fields& r) { VisitParameterBounds(r, &o->tg_intensity); });
    f.Section("walking_height", [&](Fields& r) { VisitParameterBounds(r, &o->tg_walking_height); });
    f.Field("variable_swing_stance", &o->variable_swing_stance);
    f.Field("swing_stance_ratio", &o->swing_stance_ratio);
    f.Section("swing_stance_bounds", [&](Fields& r) { VisitParameterBounds(r, &o->swing_stance_bounds); });
    f.Field("intensity_rate_cap", &o->intensity_rate_cap);
    f.Field("swing_stance_rate_cap", &o->swing_stance_rate_cap);
    f.Field("walking_height_rate_cap", &o->walking_height_rate_cap);
    f.Field("filter_order", &o->filter_order);
    f.Field("filter_cutoff_hz", &o->filter_cutoff_hz);
  }
  f.Field("swing_amplitude", &o->swing_amplitude);
  f.Field("lift_amplitude", &o->lift_amplitude);
  f.Field("stance_amplitude", &o->stance_amplitude);
  f.Field("residual_range", &o->residual_range);
  if (o->generator == TgGenerator::kPerLeg) {
    // Added after format 1's first files: absent means the default (and the
    // default is not written, so policies that do not use it keep their bytes).
    f.FieldWithDefault("frequency_coupling", &o->frequency_coupling, 0.0);
  }
}

// Per-rollout state of the four TGs.
struct PmtgState {
  Eigen::Vector4d phase_rad = Eigen::Vector4d::Zero();  // per leg, [0, 2 pi)
  // sin and cos of phase_rad, kept in step with it (the policy's TG input).
  Eigen::Vector4d sin_phase = Eigen::Vector4d::Zero();
  Eigen::Vector4d cos_phase = Eigen::Vector4d::Ones();
  // tg_simple only: each integrator's phase (groups of integrator_coupling),
  // the rate-limited parameters in force, and the filter's history.
  Eigen::Vector4d integrator_phase_rad = Eigen::Vector4d::Zero();
  Eigen::Vector4d walking_height = Eigen::Vector4d::Zero();  // per leg, extension
  double intensity = 1.0;
  double swing_stance_ratio = 1.0;
  Vec16 filter_in1 = Vec16::Zero(), filter_in2 = Vec16::Zero();
  Vec16 filter_out1 = Vec16::Zero(), filter_out2 = Vec16::Zero();
};

// The 8 TG parameters after mapping.
struct TgParameters {
  Eigen::Vector4d frequency_hz = Eigen::Vector4d::Zero();  // per leg
  Eigen::Vector4d intensity = Eigen::Vector4d::Zero();     // per leg
  // Per leg, leg-model extension; and the ratio (per_leg: the fixed settings).
  Eigen::Vector4d walking_height = Eigen::Vector4d::Zero();
  double swing_stance_ratio = 1.0;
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

// per_leg: the 8 TG parameters from policy outputs u[8..15] (size 16
// action), the frequencies after frequency_coupling. tg_simple: the mapped
// targets (before filter state and rate limits), per leg.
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

  // The mirror image (left and right legs swapped) of a policy output vector:
  // residuals of legs 0 <-> 2, 1 <-> 3, and the TG parameters of the groups
  // the swap maps onto each other. Throws InternalError when the options'
  // groups are not mirror-closed (they always are for the named modes).
  void MirrorAction(Eigen::Ref<Eigen::VectorXd> u) const;

  // Names of the 16 outputs, e.g. "residual.swing[0]", "time_scale[2]",
  // "intensity", "walking_height[1]", "swing_stance", "unused".
  std::vector<std::string> OutputNames() const;

 private:
  // The filtered outputs (tg_simple with a filter) and the new filter history.
  Vec16 Filter(const Vec16& u, PmtgState* s) const;
  PmtgOutput StepTgSimple(const Eigen::Ref<const Vec16>& action, PmtgState* state) const;
  double filter_b_[3] = {1, 0, 0}, filter_a_[3] = {1, 0, 0};

  PmtgOptions options_;
};

}  // namespace hrlq
