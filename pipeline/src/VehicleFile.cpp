#include "ridgeline/pipeline/VehicleFile.hpp"

#include "SceneYaml.hpp"

namespace ridgeline::pipeline {

Expected<terrain::TraversabilityParams> load_vehicle_file(const std::string& path, std::size_t max_yaml_bytes) {
  Expected<YAML::Node> root = load_yaml_file(path, "vehicle", max_yaml_bytes);
  if (!root) {
    return root.error();
  }
  terrain::TraversabilityParams p;
  try {
    yaml::Section s(*root, "", path);
    s.number("footprint_radius_m", p.footprint_radius_m);
    s.number("clearance_height_m", p.clearance_height_m);
    s.number("safety_margin_m", p.safety_margin_m);
    if (s.has("traversability")) {
      parse_traversability(s.section("traversability"), p);
    } else if (Status st = terrain::validate(p); !st) {
      return Error{ErrorCode::kParse, path + ": " + st.error().message};
    }
    // A simulator's vehicle keys (a scene's `vehicle.*`) may share the file; anything else is a
    // misspelling or the wrong file, refused as scene files refuse it.
    for (const char* key : {"name", "length_m", "width_m", "max_speed_mps", "max_accel_mps2", "max_turn_rate_degps",
                            "slope_slowdown_start_deg", "max_slope_deg", "min_slope_speed_factor"}) {
      s.get(key);
    }
    s.finish();
  } catch (const yaml::ParseFailure& e) {
    return e.error();
  } catch (const YAML::Exception& e) {
    return Error{ErrorCode::kParse, path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg};
  }
  return p;
}

}  // namespace ridgeline::pipeline
