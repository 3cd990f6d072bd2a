#include "cli/VehicleConfig.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <map>

#include "cli/Cli.hpp"

namespace ridgeline::cli {
namespace {

double number_of(const YAML::Node& node, const std::string& path, const std::string& key) {
  try {
    const double v = node.as<double>();
    if (!std::isfinite(v)) {
      throw CliError(kExitBadInput, path + ": '" + key + "' must be a finite number");
    }
    return v;
  } catch (const YAML::Exception&) {
    throw CliError(kExitBadInput, path + ": '" + key + "' must be a number");
  }
}

}  // namespace

terrain::TraversabilityParams load_vehicle_config(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw CliError(kExitBadInput, path + ": cannot open the vehicle file");
  } catch (const YAML::Exception& e) {
    throw CliError(kExitBadInput, path + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) {
    throw CliError(kExitBadInput, path + ": the vehicle file must be a YAML map");
  }
  terrain::TraversabilityParams p;
  std::map<std::string, double*> fields = {{"safe_slope_deg", &p.safe_slope_deg},
                                           {"max_slope_deg", &p.max_slope_deg},
                                           {"slope_weight", &p.slope_weight},
                                           {"safe_rise_m", &p.safe_rise_m},
                                           {"max_rise_m", &p.max_rise_m},
                                           {"safe_drop_m", &p.safe_drop_m},
                                           {"max_drop_m", &p.max_drop_m},
                                           {"step_weight", &p.step_weight},
                                           {"safe_roughness_m", &p.safe_roughness_m},
                                           {"max_roughness_m", &p.max_roughness_m},
                                           {"roughness_weight", &p.roughness_weight},
                                           {"safe_gully_depth_m", &p.safe_gully_depth_m},
                                           {"max_gully_depth_m", &p.max_gully_depth_m},
                                           {"gully_weight", &p.gully_weight},
                                           {"footprint_radius_m", &p.footprint_radius_m},
                                           {"clearance_height_m", &p.clearance_height_m},
                                           {"safety_margin_m", &p.safety_margin_m},
                                           {"roughness_radius_m", &p.roughness_radius_m},
                                           {"step_radius_m", &p.step_radius_m},
                                           {"gully_max_width_m", &p.gully_max_width_m},
                                           {"gully_min_depth_m", &p.gully_min_depth_m},
                                           {"hole_fill_radius_m", &p.hole_fill_radius_m},
                                           {"unknown_cost", &p.unknown_cost}};
  for (const char* key : {"footprint_radius_m", "clearance_height_m", "safety_margin_m"}) {
    if (root[key]) {
      *fields.at(key) = number_of(root[key], path, key);
    }
  }
  if (const YAML::Node t = root["traversability"]) {
    if (!t.IsMap()) {
      throw CliError(kExitBadInput, path + ": 'traversability' must be a map");
    }
    for (const auto& kv : t) {
      const std::string key = kv.first.as<std::string>();
      if (key == "unknown_policy") {
        const std::string v = kv.second.as<std::string>();
        if (v == "unknown") {
          p.unknown_policy = terrain::UnknownPolicy::kUnknown;
        } else if (v == "lethal") {
          p.unknown_policy = terrain::UnknownPolicy::kLethal;
        } else if (v == "cost") {
          p.unknown_policy = terrain::UnknownPolicy::kCost;
        } else {
          throw CliError(kExitBadInput, path + ": unknown_policy must be unknown, lethal or cost, not '" + v + "'");
        }
        continue;
      }
      const auto it = fields.find(key);
      if (it == fields.end()) {
        throw CliError(kExitBadInput, path + ": unknown key 'traversability." + key + "'");
      }
      *it->second = number_of(kv.second, path, "traversability." + key);
    }
  }
  if (Status s = terrain::validate(p); !s) {
    throw CliError(kExitBadInput, path + ": " + s.error().message);
  }
  return p;
}

}  // namespace ridgeline::cli
