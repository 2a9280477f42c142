#pragma once
// Input files are read whole, only from regular files (a FIFO or device would block or
// never end) and only up to a size cap, so that no input can hang or exhaust the machine.
// Nesting is bounded before a recursive parser (XML, YAML) sees the text.
#include <cstddef>
#include <filesystem>
#include <string>

#include "core/error.hpp"

namespace YAML {
class Node;
}

namespace trotlab {

/// Caps of the readers [bytes].
inline constexpr std::size_t kMaxConfigBytes = std::size_t{4} << 20;  ///< YAML files
inline constexpr std::size_t kMaxUrdfBytes = std::size_t{16} << 20;   ///< URDF files
inline constexpr std::size_t kMaxTableBytes = std::size_t{256} << 20; ///< CSV tables
inline constexpr std::size_t kMaxQpFileBytes = std::size_t{64} << 20; ///< exported QPs (JSON)
/// Deepest element or flow-collection nesting accepted (URDF needs 4, configs 3).
inline constexpr int kMaxNesting = 64;

/// Reads the regular file `path` (symlinks followed) whole; InputError naming `what`, the
/// path and what is allowed if it is missing, not a regular file, or larger than max_bytes.
std::string readInputFile(const std::filesystem::path& path, const std::string& what,
                          std::size_t max_bytes);

/// InputError naming `what` if XML elements nest deeper than `max_depth`.
void checkXmlNesting(const std::string& text, const std::string& what, int max_depth = kMaxNesting);

/// Reads a YAML file holding one document (size capped, flow nesting bounded); InputError
/// naming `what` on anything else: unreadable, not YAML, several documents.
YAML::Node loadYamlFile(const std::filesystem::path& path, const std::string& what,
                        std::size_t max_bytes = kMaxConfigBytes);

}  // namespace trotlab
