#pragma once
// Exported MPC QPs (`trotlab rollout --export-qp`) read back: the problem in the form that
// was solved (condensed or sparse, as triplet matrices) and, when present, its stage
// structure (qp/stage_qp.hpp), so that any solver can be run on the same problem.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "qp/sparse_qp.hpp"
#include "qp/stage_qp.hpp"

namespace trotlab {

struct QpFile {
  std::string formulation;  ///< "condensed" | "sparse"
  SparseQpProblem flat;     ///< 1/2 x^T H x + g^T x, A_eq x = b_eq, A_in x >= b_in
  Eigen::VectorXd x;        ///< the exporting solver's solution (may be empty)
  bool has_stages = false;
  StageQp stages;
  /// Condensed: flat variable i is component var_map[i].second (leg * 3 + axis) of the
  /// forces of interval var_map[i].first.
  std::vector<std::pair<int, int>> var_map;
};

/// Reads `path` (JSON, at most kMaxQpFileBytes); InputError naming `what`, the file and the
/// key on anything malformed (sizes, indices, non-finite numbers).
QpFile readQpFile(const std::filesystem::path& path, const std::string& what);

/// The stage-form inputs and states of a flat solution x of `file` (sparse: split; condensed:
/// forces by var_map, states by the dynamics). InputError if the file has no stage form.
void splitFlatSolution(const QpFile& file, const Eigen::VectorXd& x,
                       std::vector<Eigen::VectorXd>& xs, std::vector<Eigen::VectorXd>& us);

}  // namespace trotlab
