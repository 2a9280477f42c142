#pragma once
// SHA-256 (FIPS 180-4), for the provenance of input files (robot URDFs).
#include <filesystem>
#include <string>

namespace trotlab {

/// Hex digest of `data`.
std::string calcSha256(const std::string& data);

}  // namespace trotlab
