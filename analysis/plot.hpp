#pragma once
// PNG plots: runs a gnuplot script from plots/ with variables, writing atomically.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace trotlab {

/// Runs `gnuplot -e "k='v';..." plots/<script>` with `out` set to a temporary PNG, renamed
/// onto `png` on success. Returns false (with a note on stderr) if gnuplot is missing or fails.
bool renderPlot(const std::string& script,
                const std::vector<std::pair<std::string, std::string>>& variables,
                const std::filesystem::path& png);

/// The plots/ directory: $TROTLAB_PLOTS_DIR, else findDataPath("plots").
std::filesystem::path plotsDirectory();

}  // namespace trotlab
