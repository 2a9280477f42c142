// Sweep specs: the expansion of grid, zip, random and Latin-hypercube parameters, the run
// keys, and the canonical spec text (reading it back gives the same sweep).
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>

#include "analysis/sweep.hpp"

namespace trotlab {
namespace {

namespace fs = std::filesystem;

fs::path writeSpec(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("trotlab_sweep_" + std::to_string(::getpid()) +
                                                  "_" + name + ".yaml");
  std::ofstream(p) << text;
  return p;
}

TEST(SweepSpec, GridTimesZipTimesSeedsInCanonicalOrder) {
  const auto p = writeSpec("grid", R"(
robots: [hyq, hyqreal]
controllers: [C1]
seeds: [1, 2]
parameters:
  grid: {mpc.samples: [10, 20, 40]}
  zip: [{mpc.rate: [25, 50], control_rate: [250, 500]}]
)");
  const SweepSpec spec = loadSweepSpec(p);
  ASSERT_EQ(spec.keys, (std::vector<std::string>{"mpc.samples", "mpc.rate", "control_rate"}));
  ASSERT_EQ(spec.points.size(), 6u);  // 3 x 2: the zipped keys move together
  EXPECT_EQ(spec.points[1], (std::vector<std::string>{"10", "50", "500"}));
  EXPECT_EQ(spec.units[2], "Hz");
  const auto runs = expandSweep(spec);
  ASSERT_EQ(runs.size(), 6u * 2 * 2);
  // Point-major, then robot, then seed.
  EXPECT_EQ(runs[0].settings.robot, "hyq");
  EXPECT_EQ(runs[2].settings.robot, "hyqreal");
  EXPECT_EQ(runs[4].point, 1u);
  EXPECT_EQ(runs[5].settings.control.mpc.rate, 50.0);
  EXPECT_EQ(runs[5].settings.control.task_rate, 500.0);
  // Seeds offset the start pose (seed 1 and 2 differ), keys differ run to run.
  EXPECT_NE(runs[0].settings.rollout.start.y(), runs[1].settings.rollout.start.y());
  EXPECT_LE(std::abs(runs[0].settings.rollout.start.y()), spec.offset_y);
  std::set<std::string> keys;
  for (const auto& r : runs) keys.insert(r.key);
  EXPECT_EQ(keys.size(), runs.size());
  fs::remove(p);
}

// Latin hypercube: each key's range split into `count` strata (in the scale's own
// coordinate) holds exactly one sample; random and LHS points are reproducible by seed.
TEST(SweepSpec, LatinHypercubeFillsEveryStratumOnce) {
  const int n = 16;
  const std::string text = "parameters:\n  lhs: {count: " + std::to_string(n) +
                           ", seed: 5, ranges: {mpc.weight_input: {min: 1e-9, max: 1e-5, scale: "
                           "log}, gait.step_frequency: {min: 1.0, max: 2.0}, mpc.samples: {min: 5, "
                           "max: 80}}}\n";
  const auto p = writeSpec("lhs", text);
  const SweepSpec a = loadSweepSpec(p), b = loadSweepSpec(p);
  EXPECT_EQ(a.points, b.points);
  ASSERT_EQ(a.points.size(), static_cast<std::size_t>(n));
  std::set<int> log_strata, lin_strata;
  for (const auto& pt : a.points) {
    const double w = std::stod(pt[0]), f = std::stod(pt[1]);
    ASSERT_GE(w, 1e-9);
    ASSERT_LE(w, 1e-5);
    log_strata.insert(static_cast<int>(std::floor((std::log10(w) + 9.0) / 4.0 * n)));
    lin_strata.insert(static_cast<int>(std::floor((f - 1.0) * n)));
    const int samples = std::stoi(pt[2]);
    EXPECT_EQ(pt[2], std::to_string(samples)) << "an integer key gets whole numbers";
    EXPECT_GE(samples, 5);
    EXPECT_LE(samples, 80);
  }
  EXPECT_EQ(log_strata.size(), static_cast<std::size_t>(n));
  EXPECT_EQ(lin_strata.size(), static_cast<std::size_t>(n));
  const auto q = writeSpec("lhs2", text.substr(0, text.find("seed: 5")) + "seed: 6" +
                                       text.substr(text.find("seed: 5") + 7));
  EXPECT_NE(loadSweepSpec(q).points, a.points) << "another seed, other points";
  fs::remove(p);
  fs::remove(q);
}

// The canonical text (settings.yaml of the sweep) reads back as the same spec: the same
// points, runs, keys and hash.
TEST(SweepSpec, CanonicalTextReadsBackAsTheSameSweep) {
  const auto p = writeSpec("canon", R"(
settings:
  rollout: {duration: 2}
scenarios:
  - name: flat
  - name: push
    set: {pushes: ["700@1+0.1@world:0,1,0"], command.vf: 0.2}
controllers: [C5]
trials: 2
parameters:
  random: {count: 3, seed: 2, ranges: {mpc.weight_orientation: {min: 0.1, max: 100, scale: log}}}
)");
  const SweepSpec a = loadSweepSpec(p);
  const auto q = writeSpec("canon_back", a.text);
  const SweepSpec b = loadSweepSpec(q);
  EXPECT_EQ(b.text, a.text);
  EXPECT_EQ(b.hash, a.hash);
  const auto ra = expandSweep(a), rb = expandSweep(b);
  ASSERT_EQ(ra.size(), rb.size());
  for (std::size_t i = 0; i < ra.size(); ++i) EXPECT_EQ(ra[i].key, rb[i].key);
  EXPECT_EQ(ra[3].settings.pushes.size(), 1u);  // point 0, push scenario, seed 2
  EXPECT_EQ(ra[3].settings.rollout.command.v_H.x(), 0.2);
  fs::remove(p);
  fs::remove(q);
}

}  // namespace
}  // namespace trotlab
