#pragma once

#include <cstddef>
#include <string>

#include "ridgeline/grid/Expected.hpp"

namespace ridgeline {

//! Default input limits. Every limit fails with ErrorCode::kLimitExceeded and Error::limit naming
//! the parameter, so the CLI can name the option that raises it (see docs/limits.md).
//! Points read from one cloud or mesh [points].
inline constexpr std::size_t kDefaultMaxPoints = std::size_t{1} << 30;
//! Cells of one grid or raster [cells].
inline constexpr std::size_t kDefaultMaxCells = std::size_t{1} << 28;
//! Pixels of one image (map_server images, PNG/PGM) [pixels].
inline constexpr std::size_t kDefaultMaxImagePixels = std::size_t{1} << 28;
//! Size of one text input file (XYZ, ESRI ASCII, map YAML, Moving AI, scene) [bytes].
inline constexpr std::size_t kDefaultMaxFileBytes = std::size_t{8} << 30;
//! Size of one YAML settings file (scene, suite, vehicle file, map_server YAML) [bytes].
inline constexpr std::size_t kDefaultMaxYamlBytes = std::size_t{64} << 20;

/**
 * Ok when the file at `path` is at most `max_bytes` long (or cannot be inspected: the loader that
 * opens it reports that); else kLimitExceeded naming the file, its size and the limit, with
 * Error::limit = "max_file_bytes".
 */
Status check_file_size(const std::string& path, std::size_t max_bytes);

/**
 * The whole file at `path`, read in chunks and never more than `max_bytes` + 1 bytes, so that a
 * FIFO, /dev/zero or a file that grows cannot exhaust memory: kLimitExceeded naming the file and
 * the limit (Error::limit = `limit`) past it, kIo naming the file when it cannot be read.
 */
Expected<std::string> read_text_file(const std::string& path, std::size_t max_bytes,
                                     const char* limit = "max_file_bytes");

}  // namespace ridgeline
