#include "cli/VehicleConfig.hpp"

#include "cli/Cli.hpp"
#include "ridgeline/pipeline/VehicleFile.hpp"

namespace ridgeline::cli {

terrain::TraversabilityParams load_vehicle_config(const std::string& path, std::size_t max_yaml_bytes) {
  Expected<terrain::TraversabilityParams> p = pipeline::load_vehicle_file(path, max_yaml_bytes);
  if (!p) {
    // A bad vehicle file is bad input (exit 3), not usage, whatever its error code.
    Error e = p.error();
    e.code = e.code == ErrorCode::kLimitExceeded ? e.code : ErrorCode::kParse;
    throw_error(e);
  }
  return *p;
}

}  // namespace ridgeline::cli
