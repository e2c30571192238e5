#include "io/sim_config.h"

#include <map>
#include <mutex>

#include "sim/robot_description.h"

namespace hrlq {
namespace {
// A config's urdf_file is read when the config is, so that an error names
// the config and its field as well as the URDF. Each file is parsed once per
// process (an experiment reads one config per setting).
void CheckUrdfFile(const YAML::Node& node, const SimOptions& o, const std::string& source) {
  if (o.model.urdf_file.empty()) return;
  static std::mutex mutex;
  static std::map<std::pair<std::string, int>, std::string> checked;  // file, inertia -> error
  std::string error;
  {
    std::lock_guard<std::mutex> lock(mutex);
    const auto key = std::make_pair(o.model.urdf_file, static_cast<int>(o.model.inertia));
    auto it = checked.find(key);
    if (it == checked.end()) {
      try {
        LoadMinitaurDescription(o.model.urdf_file, o.model.inertia);
      } catch (const InputError& e) {
        error = e.what();
      }
      it = checked.emplace(key, error).first;
    }
    error = it->second;
  }
  if (error.empty()) return;
  int line = 0;
  if (node && node.IsMap() && node["model"] && node["model"].IsMap() && node["model"]["urdf_file"])
    line = node["model"]["urdf_file"].Mark().line + 1;
  throw InputError(source, line, "model.urdf_file", "URDF " + error);
}
}  // namespace

void VisitSimOptions(YamlFields& f, SimOptions* o) {
  f.Section("model", [&](YamlFields& m) {
    m.Field("merge_fixed_links", &o->model.merge_fixed_links);
    m.Enum("inertia", &o->model.inertia,
           {{"collision_shapes", InertiaSource::kCollisionShapes}, {"file", InertiaSource::kFile}});
    m.Enum("ground_contact", &o->model.ground_contact,
           {{"all", GroundContact::kAll}, {"legs_and_body", GroundContact::kLegsAndBody},
            {"lower_legs", GroundContact::kLowerLegs}});
    m.Field("urdf_file", &o->model.urdf_file);
  });
  f.Section("physics", [&](YamlFields& p) {
    PhysicsOptions& x = o->physics;
    p.Field("time_step_s", &x.time_step_s);
    p.Field("solver_iterations", &x.solver_iterations);
    p.Field("residual_threshold", &x.residual_threshold);
    p.Field("erp2", &x.erp2);
    p.Field("friction_erp", &x.friction_erp);
    p.Field("linear_slop", &x.linear_slop);
    p.Field("warmstarting_factor", &x.warmstarting_factor);
    p.Field("warmstarting", &x.warmstarting);
    p.Field("articulated_warmstarting_factor", &x.articulated_warmstarting_factor);
    p.Field("friction_anchors", &x.friction_anchors);
    p.Field("loop_erp", &x.loop_erp);
    p.Field("loop_inner_iterations", &x.loop_inner_iterations);
    p.Field("gravity_mps2", &x.gravity_mps2);
    p.Field("body_damping", &x.body_damping);
    p.Field("planar_loops", &x.planar_loops);
    p.Field("loop_max_impulse", &x.loop_max_impulse);
    p.Field("ground_friction", &x.ground_friction);
    p.Field("ground_restitution", &x.ground_restitution);
    p.Field("soft_contact", &x.soft_contact);
  });
  f.Section("motor", [&](YamlFields& m) {
    MotorOptions& x = o->motor;
    m.Field("kp", &x.kp);
    m.Field("kd", &x.kd);
    m.Field("voltage_v", &x.voltage_v);
    m.Field("resistance_ohm", &x.resistance_ohm);
    m.Field("torque_constant_nm_per_a", &x.torque_constant_nm_per_a);
    m.Field("viscous_damping", &x.viscous_damping);
    m.Field("voltage_clip_v", &x.voltage_clip_v);
    m.Field("observed_torque_limit_nm", &x.observed_torque_limit_nm);
    m.Field("current_table_a", &x.current_table_a);
    m.Field("torque_table_nm", &x.torque_table_nm);
    m.Field("strength_ratio", &x.strength_ratio);
  });
  f.Section("sensors", [&](YamlFields& s) {
    SensorOptions& x = o->sensors;
    s.Field("pd_latency_s", &x.pd_latency_s);
    s.Field("control_latency_s", &x.control_latency_s);
    s.Field("noise_motor_angle_rad", &x.noise_motor_angle_rad);
    s.Field("noise_motor_velocity_radps", &x.noise_motor_velocity_radps);
    s.Field("noise_rpy_rad", &x.noise_rpy_rad);
    s.Field("noise_rate_radps", &x.noise_rate_radps);
  });
  f.Field("control_period_s", &o->control_period_s);
  f.Field("settle_s", &o->settle_s);
}

SimOptions SimOptionsFromYaml(const YAML::Node& node, const std::string& source) {
  SimOptions o;
  if (node && node.IsMap() && node["preset"]) {
    const YAML::Node p = node["preset"];
    if (!p.IsScalar()) throw InputError(source, p.Mark().line + 1, "preset", "expected a preset name");
    try {
      o = SimOptions::Preset(p.Scalar());
    } catch (const InputError& e) {
      throw InputError(source, p.Mark().line + 1, "preset", e.problem());
    }
  }
  YamlFields f(node, source, "");
  std::string preset;
  f.Field("preset", &preset);
  VisitSimOptions(f, &o);
  f.Finish();
  std::string err;
  if (!o.IsValid(&err)) {
    throw InputError(source, 0, "", err);
  }
  CheckUrdfFile(node, o, source);
  return o;
}

SimOptions LoadSimOptions(const std::string& path) { return SimOptionsFromYaml(LoadYamlFile(path), path); }

YAML::Node SimOptionsToYaml(const SimOptions& o) {
  YAML::Node out(YAML::NodeType::Map);
  YamlFields f(&out);
  SimOptions copy = o;
  VisitSimOptions(f, &copy);
  return out;
}

}  // namespace hrlq
