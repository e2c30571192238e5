#pragma once
// SimOptions <-> YAML, through one field visitor. Sections: model, physics,
// motor, sensors, plus control_period_s and settle_s at the top level. A config
// may start from a preset (`preset: high_fidelity`) and override fields.
#include <yaml-cpp/yaml.h>

#include <string>

#include "io/yaml_fields.h"
#include "sim/sim_options.h"

namespace hrlq {

// Reads a simulation config (a mapping; null = defaults). Validates with
// IsValid(); errors name the file, line and field.
SimOptions SimOptionsFromYaml(const YAML::Node& node, const std::string& source);
SimOptions LoadSimOptions(const std::string& path);
YAML::Node SimOptionsToYaml(const SimOptions& o);

}  // namespace hrlq
