#include "cli/VehicleConfig.hpp"

#include "cli/Cli.hpp"
#include "ridgeline/pipeline/VehicleFile.hpp"

namespace ridgeline::cli {

terrain::TraversabilityParams load_vehicle_config(const std::string& path) {
  Expected<terrain::TraversabilityParams> p = pipeline::load_vehicle_file(path);
  if (!p) {
    throw CliError(kExitBadInput, p.error().message);  // a bad vehicle file is bad input, not usage
  }
  return *p;
}

}  // namespace ridgeline::cli
