#pragma once
// Policy files: JSON, one policy (both levels) per file.
//
// {
//   "format": "hrlq-policy", "format_version": 1,
//   "method": "latent",                 // flat | expert | latent
//   "high_level_input": "path",         // optional (added later): pose (the
//                                       // paper's o_h, also when absent; not
//                                       // written) or path (its path frame)
//   "dimensions": {                     // checked against method + command_dim
//     "command_dim": 4,                 // latent: k (1..16); expert: 1; flat: 0
//     "high_level_inputs": 4, "high_level_outputs": 5,   // 0, 0 for flat
//     "low_level_inputs": 16, "low_level_outputs": 16,
//     "parameters": 400                 // length of the flat parameter vector
//   },
//   "duration_steps": {"min": 100, "max": 700},
//   "pmtg": {"control_period_s": 0.006, "leg_phase_offsets": [0, 0.5, 0.5, 0],
//            "frequency_hz": {"min": 0, "default": 2.5, "max": 3},
//            "intensity": {"min": 0, "default": 0.5, "max": 1.5},
//            "swing_stance_ratio": 1, "walking_height": 0.3,
//            "swing_amplitude": 0.64, "lift_amplitude": 1.15,
//            "stance_amplitude": -0.025, "residual_range": 0.15,
//            "frequency_coupling": 1},  // optional (added later): absent = 0,
//                                       // and 0 is not written
//            // That is the per_leg TG (no "generator" key). The default TG
//            // writes "generator": "tg_simple" and its own fields
//            // (control/pmtg.h, VisitPmtgOptions): integrator_coupling,
//            // walking_height_coupling, time_scale_hz/intensity/
//            // walking_height/swing_stance_bounds {min, max},
//            // variable_swing_stance, swing_stance_ratio, the rate caps,
//            // filter_order, filter_cutoff_hz.
//   "high_level": {                     // absent for flat
//     "normaliser": {"mean": [4 values], "std": [4 values], "count": 0},
//     "weights": {"rows": 5, "cols": 4, "values": [20 values, row-major]},
//     "bias": null                      // or [rows values]
//   },
//   "low_level": { same; normaliser over its first 12 inputs (flat: 16) }
// }
//
// Every field is required (but pmtg.generator, pmtg.frequency_coupling and
// high_level_input). Loading checks each
// one and reports the first problem as one InputError line, "policy.json:
// low_level.weights: expected 16 x 20 = 320 values, found 319"; a JSON syntax
// error gives the line and byte ("policy.json:3: invalid JSON at byte 57:
// ..."). Numbers are written with 17 significant digits, so weights
// round-trip bit for bit. Saving is atomic
// (temporary file, then rename) and refuses non-finite numbers before writing
// anything.
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "control/hierarchical_policy.h"

namespace hrlq {

inline constexpr int kPolicyFormatVersion = 1;

// Parse or load a whole policy. `source` names the text in error messages.
HierarchicalPolicy ParsePolicy(const std::string& text, const std::string& source);
HierarchicalPolicy LoadPolicy(const std::filesystem::path& path);

// The JSON text of a policy. Throws std::invalid_argument naming the first
// non-finite weight or statistic.
std::string SerialisePolicy(const HierarchicalPolicy& policy);
// Writes atomically; on any error (non-finite value, I/O) nothing is written
// and an existing file is left as it was.
void SavePolicy(const HierarchicalPolicy& policy, const std::filesystem::path& path);

// A low level read out of a full policy file, for reuse under a freshly
// initialised high level (the paper's transfer). Only the header, the PMTG
// settings and "low_level" are read; the file's high level is ignored.
struct TransferableLowLevel {
  PolicySpec spec;  // method, command dim, durations, biases, PMTG of the file
  PolicyLevel level;
  std::string source;  // the file it came from
};
// Throws InputError for a flat policy (nothing to transfer) or a bad file.
TransferableLowLevel LoadLowLevel(const std::filesystem::path& path);
TransferableLowLevel ParseLowLevel(const std::string& text, const std::string& source);

// Every PMTG setting as (dotted name, shortest round-trip text), in the
// visitor's order (VisitPmtgOptions): what `hrl policy show` prints and what
// a transfer compares, whatever the trajectory generator's fields are.
std::vector<std::pair<std::string, std::string>> PmtgSettings(const PmtgOptions& options);

// A policy with `low` as its low level and a zero high level (mean 0, std 1).
// `spec` sets the new high level's settings (durations, bias, input: a low
// level does not see the pose, so a path-frame high level may reuse one
// trained under a pose high level and the other way round); its method,
// command dimension, low-level bias and PMTG settings must equal the low
// level's (InputError naming the first difference). Default: the file's spec.
// A trainer then freezes the low level: layout().FreeMask({"low_level"}), and
// keeps normalisation_layout()'s "low_level" entries fixed.
HierarchicalPolicy TransferLowLevel(const TransferableLowLevel& low,
                                    const std::optional<PolicySpec>& spec = std::nullopt);

}  // namespace hrlq
