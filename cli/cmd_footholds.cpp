// trotlab footholds: the exact foothold evaluation of one heightmap (thesis 4.2.2, Fig. 4.7);
// trotlab heightmaps generate: labelled examples (heightmap, feasible mask, optimal cell).
#include <cmath>
#include <cstdio>
#include <iostream>

#include "analysis/margin_study.hpp"
#include "analysis/plot.hpp"
#include "cli/common.hpp"
#include "cli/settings_cli.hpp"
#include "core/atomic_file.hpp"
#include "core/csv_writer.hpp"
#include "core/error.hpp"
#include "core/json_writer.hpp"
#include "core/parse.hpp"
#include "core/progress.hpp"
#include "terrain/scenario.hpp"

namespace trotlab::cli {

namespace {

struct FootholdArgs {
  std::string robot = "hyq", leg = "LF";
  std::string scenario, heightmap, at, out;
  double yaw = 0.0;
  std::string ground = "terrain";
  FootholdEvaluationSettings settings;
};

char reasonLetter(std::uint8_t r) {
  if (r & kRoughness) return 'R';
  if (r & kKinematics) return 'K';
  if (r & kFootCollision) return 'F';
  if (r & kLegCollision) return 'L';
  return '.';
}

const std::vector<std::string> kFootholdsSections{"robot", "leg", "scenario", "gait", "footholds",
                                                   "query"};
const std::vector<std::string> kDatasetSections{"robot", "leg", "gait", "footholds", "dataset"};

void runFootholds(const CLI::App& app, FootholdArgs a, const Settings& st) {
  const std::string started = nowUtc();
  require(!(given(app, "--out") && a.out.empty()), "--out: empty path (give a folder)");
  a.robot = st.robot;
  a.leg = st.leg;
  a.scenario = st.scenario;
  a.heightmap = st.query.heightmap;
  a.at = st.query.at;
  a.yaw = st.query.yaw;
  a.ground = st.query.ground;
  FootholdEvaluationSettings s = st.footholds;
  s.step_height = st.control.gait.step_height;
  const int leg = findLegIndex(a.leg);
  require(a.scenario.empty() != a.heightmap.empty(),
          "give exactly one of --scenario FILE.yaml (with --at x,y) and --heightmap FILE.csv");
  const auto model = Model::load(a.robot);
  const FootholdEvaluator ev(*model, leg, s);  // checks the settings (margin vs map)

  std::shared_ptr<HeightMap> terrain;
  Vec2 at = Vec2::Zero();
  bool have_at = !a.at.empty();
  if (have_at) {
    const auto v = parseDoubleList("--at", a.at, 2, 1e4);
    at = Vec2(v[0], v[1]);
  }
  if (!a.scenario.empty()) {
    require(have_at, "--scenario needs --at x,y (the nominal foothold in World)");
    terrain = loadScenario(a.scenario);
  } else {
    terrain = loadHeightmapCsv(a.heightmap, s.resolution);
    if (!have_at) {
      require(terrain->rows() == s.cells && terrain->cols() == s.cells,
              "--heightmap: '" + a.heightmap + "' has " + std::to_string(terrain->rows()) +
                  " x " + std::to_string(terrain->cols()) + " cells; without --at it must be " +
                  std::to_string(s.cells) + " x " + std::to_string(s.cells) +
                  " (the nominal foothold is its centre cell)");
      at = Vec2(terrain->cellX((s.cells - 1) / 2), terrain->cellY((s.cells - 1) / 2));
      require(a.yaw == 0.0, "--yaw needs --at with --heightmap");
    }
  }
  const double ground =
      a.ground == "terrain" ? terrain->findHeight(at.x(), at.y()) : std::stod(a.ground);
  const FootholdMap map = footholdMapAt(*model, leg, *terrain, at, a.yaw, ground, s);
  const FootholdEvaluation e = ev.evaluate(map);

  const int n = s.cells, c = (n - 1) / 2;
  int count[4] = {0, 0, 0, 0};
  for (auto r : e.reasons)
    for (int b = 0; b < 4; ++b) count[b] += (r >> b) & 1;
  std::printf("footholds: %s leg %s, nominal (%.4f, %.4f) m, yaw %.4g rad, %d x %d cells of "
              "%.3g m, margin %d, step height %.3g m\n",
              model->name().c_str(), a.leg.c_str(), at.x(), at.y(), a.yaw, n, n, s.resolution,
              s.margin, s.step_height);
  std::printf("hip (%.4f, %.4f, %.4f) m; roughness threshold %.4g (mean + std of the edge "
              "slopes)\n\n", map.p_W_hip.x(), map.p_W_hip.y(), map.p_W_hip.z(),
              ev.getRoughnessThreshold());
  std::printf("  x ->  (rows: +y up; . feasible, R roughness, K kinematics, F foot collision, "
              "L leg collision, O optimal, N nominal)\n");
  for (int i = n - 1; i >= 0; --i) {
    std::printf("  ");
    for (int j = 0; j < n; ++j) {
      char ch = reasonLetter(e.reason(i, j));
      if (i == c && j == c && !(e.found && e.optimal_row == c && e.optimal_col == c)) ch = 'N';
      if (e.found && i == e.optimal_row && j == e.optimal_col) ch = 'O';
      std::printf("%c ", ch);
    }
    std::printf("\n");
  }
  std::printf("\nfeasible %d of %d; discarded for roughness %d, kinematics %d, foot collision "
              "%d, leg collision %d%s\n", e.feasibleCount(), n * n, count[0], count[1], count[2],
              count[3], s.all_reasons ? "" : " (early outs: collisions only on cells left)");
  if (e.found) {
    std::printf("optimal cell (%d, %d) at (%.4f, %.4f, %.4f) m, %.3f m from the nominal\n",
                e.optimal_row, e.optimal_col, e.p_W_optimal.x(), e.p_W_optimal.y(),
                e.p_W_optimal.z(),
                s.resolution * std::hypot(e.optimal_row - c, e.optimal_col - c));
  } else {
    std::printf("no feasible foothold: the nominal one is kept\n");
  }

  if (!a.out.empty()) {
    ensureOutputDirectory(a.out);
    const std::filesystem::path dir(a.out);
    CsvWriter csv(dir / "footholds.csv",
                  {"row[-]", "col[-]", "x[m]", "y[m]", "height[m]", "feasible[-]", "reasons[-]",
                   "roughness[-]", "optimal[-]", "nominal[-]"});
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const Vec3 p = map.toWorld(map.cellPoint(i, j));
        csv.row({double(i), double(j), p.x(), p.y(), p.z(), double(e.isFeasible(i, j)),
                 double(e.reason(i, j)), e.roughness[i * n + j],
                 double(e.found && i == e.optimal_row && j == e.optimal_col),
                 double(i == c && j == c)});
      }
    }
    csv.commit();
    renderPlot("footholds.gp",
               {{"csv", (dir / "footholds.csv").string()},
                {"title", model->name() + " " + a.leg + ", margin " + std::to_string(s.margin) +
                              ": " + std::to_string(e.feasibleCount()) + " feasible"}},
               dir / "footholds.png");
    writeSettingsFile(dir, st, kFootholdsSections, started, {st.robot});
  }
}

struct GenerateArgs {
  std::string robot = "hyq", leg = "LF", out;
  int n = 1000, seed = 1;
  double noise = 0.03;
  FootholdEvaluationSettings settings;  ///< footholds section (margin of the labels)
};

void runGenerate(const GenerateArgs& a, const Settings& st) {
  const std::string started = nowUtc();
  const int leg = findLegIndex(a.leg);
  FootholdEvaluationSettings s = a.settings;
  const auto model = Model::load(a.robot);
  const FootholdEvaluator ev(*model, leg, s);
  const int n = s.cells, N = n * n;
  ensureOutputDirectory(a.out);
  std::vector<std::string> header{"id[-]", "label", "found[-]", "optimal[-]"};
  for (int k = 0; k < N; ++k)
    header.push_back("h_" + std::to_string(k / n) + "_" + std::to_string(k % n) + "[m]");
  for (int k = 0; k < N; ++k)
    header.push_back("f_" + std::to_string(k / n) + "_" + std::to_string(k % n) + "[-]");
  CsvWriter csv(std::filesystem::path(a.out) / "heightmaps.csv", header);
  MapRng rng(static_cast<std::uint64_t>(a.seed));
  MapRng noise(static_cast<std::uint64_t>(a.seed) ^ 0x5DEECE66Dull);
  Progress progress("heightmaps", a.n);
  FootholdEvaluation e;
  int none = 0;
  long feasible = 0;
  for (int id = 0; id < a.n; ++id) {
    std::string label;
    const auto terrain = generateObstacleTerrain(rng, s.resolution, &label);
    const FootholdMap map = footholdMapAt(*model, leg, *terrain, Vec2::Zero(), 0.0, 0.0, s);
    ev.evaluate(map, {}, e);  // labels from the clean map
    none += !e.found;
    feasible += e.feasibleCount();
    std::vector<std::string> row{std::to_string(id), label, e.found ? "1" : "0",
                                 std::to_string(e.optimal_row * n + e.optimal_col)};
    for (int k = 0; k < N; ++k) row.push_back(formatNumber(map.heights[k] + a.noise * noise.normal(), 6));
    for (int k = 0; k < N; ++k) row.push_back(e.feasible[k] ? "1" : "0");
    csv.rowCells(row);
    progress.update(id + 1);
  }
  progress.finish();
  csv.commit();
  writeSettingsFile(a.out, st, kDatasetSections, started, {st.robot});
  std::printf("heightmaps: %d examples (%s leg %s, margin %d, noise %.3g m, seed %d) -> %s; "
              "%.1f feasible cells per map, %d without a feasible foothold\n",
              a.n, model->name().c_str(), a.leg.c_str(), s.margin, a.noise, a.seed,
              (std::filesystem::path(a.out) / "heightmaps.csv").c_str(),
              double(feasible) / a.n, none);
}

}  // namespace

void addFootholdsCommand(CLI::App& app) {
  auto a = std::make_shared<FootholdArgs>();
  CLI::App* sub = app.add_subcommand(
      "footholds",
      "Exact foothold evaluation of one heightmap (thesis 4.2.2, Fig. 4.7): 15 x 15 cells of "
      "2 cm around the nominal foothold in the leg's hip frame; roughness within the "
      "uncertainty margin (R), kinematic limits (K), foot frontal collision along the swing "
      "from the lift-off point 14 cm behind (F), shin collision at stance and along the swing "
      "(L); the optimal foothold is the feasible cell nearest the nominal. Prints the grid; "
      "--out writes footholds.csv and footholds.png.");
  sub->add_option("--out", a->out, "directory for footholds.csv and footholds.png (optional)");
  Settings d;
  d.robot = "hyq";
  d.footholds.all_reasons = 1;  // a map is for reading: every reason of every cell
  auto o = std::make_shared<SettingsOptions>(*sub, d, kFootholdsSections);
  o->shorthand("--heightmap", "query.heightmap", "heightmap CSV");
  o->shorthand("--at", "query.at", "nominal foothold x,y in World");
  o->shorthand("--yaw", "query.yaw", "robot heading (map x axis)");
  o->shorthand("--ground", "query.ground", "ground height under the nominal geometry");
  o->switchShorthand("--early-outs", "footholds.all_reasons",
                     "skip collision checks on cells already discarded (same feasible mask)",
                     "0");
  o->shorthand("--robot", "robot", "hyq, hyqreal or a URDF path");
  o->shorthand("--leg", "leg", "LF, RF, LH or RH");
  o->shorthand("--scenario", "scenario", "scenario YAML; needs --at");
  o->shorthand("--margin", "footholds.margin", "uncertainty margin");
  o->shorthand("--step-height", "gait.step_height", "swing apex above the chord h_s");
  sub->callback([a, sub, o] { runFootholds(*sub, *a, o->resolve()); });

  auto g = std::make_shared<GenerateArgs>();
  CLI::App* hm = app.add_subcommand("heightmaps", "Foothold heightmap datasets (thesis 4.2)");
  hm->require_subcommand(1);
  CLI::App* gen = hm->add_subcommand(
      "generate",
      "Labelled examples for a foothold classifier: random obstacle maps (bars, gaps, steps, "
      "pallets at any yaw, ~10% flat; deterministic per --seed), evaluated exactly on the "
      "clean map; the heights written carry zero-mean Gaussian noise of --noise (thesis "
      "4.2.3). Writes DIR/heightmaps.csv, one line per example: id, label (obstacles), found "
      "(1 if a feasible foothold exists), optimal (row * 15 + col of the optimal cell; the "
      "centre 112 if none), h_i_j[m] for the 225 cells (row i along y, column j along x, "
      "row-major; height relative to the hip of the leg standing at its nominal geometry on "
      "ground 0, the nominal foothold at the centre cell, x forward), then f_i_j[-] the 225 "
      "feasible-mask bits in the same order.");
  gen->add_option("--out", g->out, "output directory")->required();
  Settings gd;
  gd.robot = "hyq";
  auto go = std::make_shared<SettingsOptions>(*gen, gd, kDatasetSections);
  go->shorthand("--n", "dataset.count", "examples");
  go->shorthand("--noise", "dataset.noise", "std of the Gaussian noise on the written heights");
  go->shorthand("--seed", "dataset.seed", "RNG seed");
  go->shorthand("--robot", "robot", "hyq, hyqreal or a URDF path");
  go->shorthand("--leg", "leg", "LF, RF, LH or RH");
  go->shorthand("--margin", "footholds.margin", "uncertainty margin of the labels");
  gen->callback([g, go] {
    const Settings st = go->resolve();
    GenerateArgs a = *g;
    a.robot = st.robot;
    a.leg = st.leg;
    a.settings = st.footholds;
    a.settings.step_height = st.control.gait.step_height;
    a.n = st.dataset.count;
    a.noise = st.dataset.noise;
    a.seed = st.dataset.seed;
    runGenerate(a, st);
  });
}

}  // namespace trotlab::cli
