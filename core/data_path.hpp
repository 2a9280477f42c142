#pragma once
// Where trotlab's shipped files (models/, plots/, examples/) are: never the current
// directory, so the tool runs from anywhere, from its build tree or an installed prefix.
#include <filesystem>
#include <string>

namespace trotlab {

/// The folder holding models/, plots/ and examples/: $TROTLAB_DATA_DIR if set; else
/// <the executable's folder>/../share/trotlab when it holds models/ (an installed prefix);
/// else the source tree the tool was built from.
const std::filesystem::path& findDataRoot();

/// findDataRoot() / relative.
std::filesystem::path findDataPath(const std::string& relative);

}  // namespace trotlab
