#pragma once
// The 3D replay of a rollout: one self-contained HTML file (three.js embedded) that plays
// the run from its output files: the robot as simple shapes, the terrain as a mesh, contact
// forces, predicted and actual footholds, the CoM path and the MPC's predicted trajectory,
// with the pushes and configuration switches on the timeline.
#include <filesystem>
#include <string>

#include "core/settings.hpp"

namespace trotlab {

class Model;
class Terrain;

struct ReplaySettings {
  double frame_rate = 50.0;  ///< [Hz] frames kept from the run's samples
  std::string three_js = "/usr/share/javascript/three/three.min.js";
  template <class V>
  void visit(V& v) {
    v.field("frame_rate", frame_rate, "Hz", Range::closed(1.0, 1000.0),
            "frames per simulated second kept in the replay (at most the control rate)");
    v.text("three_js", three_js,
           "three.js (r111 UMD build, Debian's libjs-three) embedded in the file; "
           "examples/js/controls/OrbitControls.js is read from beside it");
  }
};

/// The files of one run in `dir`, named `<prefix>NAME`: settings.yaml, rollout.csv,
/// touchdowns.csv, summary.yaml and (when logged) mpc.csv.
struct ReplayRun {
  std::filesystem::path dir;
  std::string prefix;
  /// Read mpc.csv: the command that wrote the run passes whether it wrote one (an older
  /// run's file may still lie there until the command commits); `trotlab replay` reads it
  /// when present.
  bool read_mpc = true;
};

/// The replay page of a run whose model and terrain are given (those its settings name).
/// InputError naming the file on a missing or malformed input.
std::string formatReplayHtml(const ReplayRun& run, const Model& model, const Terrain& terrain,
                             const ReplaySettings& settings);

/// formatReplayHtml() written to `out` (atomically).
void writeReplay(const ReplayRun& run, const Model& model, const Terrain& terrain,
                 const ReplaySettings& settings, const std::filesystem::path& out);

}  // namespace trotlab
