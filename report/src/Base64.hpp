#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace ridgeline::report {

//! Standard base64 (RFC 4648, alphabet A-Z a-z 0-9 + /, '=' padding, no line breaks).
std::string base64_encode(const std::uint8_t* data, std::size_t size);
inline std::string base64_encode(const std::string& bytes) {
  return base64_encode(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
}

}  // namespace ridgeline::report
