#pragma once
// Metrics and output files of a rollout.
#include <filesystem>
#include <string>

#include "analysis/rollout_metrics.hpp"

namespace trotlab {

/// True if writeRolloutOutputs() writes <prefix>mpc.csv for `r` (the run logged its solves).
bool hasMpcLog(const RolloutResult& r);

/// Writes DIR/<prefix>rollout.csv, <prefix>touchdowns.csv, <prefix>summary.yaml (the run's
/// metrics `m`), <prefix>mpc.csv and <prefix>mpc_qp.json when logged, and
/// <prefix>rollout.png. Returns the summary text.
std::string writeRolloutOutputs(const std::filesystem::path& dir, const std::string& prefix,
                                const Model& model, const RolloutResult& r,
                                const RolloutMetrics& m, const RolloutSettings& s,
                                const std::string& controller);

}  // namespace trotlab
