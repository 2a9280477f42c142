// trotlab replay: a rollout's 3D replay as one self-contained HTML file.
#include <iostream>

#include "analysis/batch.hpp"
#include "analysis/replay.hpp"
#include "analysis/settings_file.hpp"
#include "cli/common.hpp"
#include "cli/settings_cli.hpp"
#include "core/error.hpp"
#include "models/model.hpp"

namespace trotlab::cli {

namespace {

namespace fs = std::filesystem;

/// The runs a study folder holds: the labels of its <label>_rollout.csv files.
std::string listRuns(const fs::path& dir) {
  std::vector<std::string> labels;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    const std::string tail = "_rollout.csv";
    if (n.size() > tail.size() && n.compare(n.size() - tail.size(), tail.size(), tail) == 0)
      labels.push_back(n.substr(0, n.size() - tail.size()));
  }
  std::sort(labels.begin(), labels.end());
  std::string out;
  for (const auto& l : labels) out += (out.empty() ? "" : ", ") + l;
  return out;
}

void runReplayCommand(const Settings& st, const fs::path& dir, const std::string& label,
                      const fs::path& out_given) {
  std::error_code ec;
  require(fs::is_directory(dir, ec),
          "replay: '" + dir.string() + "' is not a folder (a rollout's --out folder)");
  ReplayRun run{dir, label.empty() ? "" : label + "_"};
  if (!fs::exists(dir / (run.prefix + "rollout.csv"), ec)) {
    const std::string runs = listRuns(dir);
    if (label.empty() && !runs.empty()) {
      throw InputError("replay: '" + dir.string() +
                       "' holds several runs: give --run with one of " + runs);
    }
    throw InputError("replay: '" + (dir / (run.prefix + "rollout.csv")).string() +
                     "' does not exist" + (runs.empty() ? "" : " (--run takes: " + runs + ")"));
  }
  Settings r;
  readSettingsFile(dir / (run.prefix + "settings.yaml"), "replay", kRolloutSections, "rollout", r);
  RolloutJobBuilder builder;
  const RolloutJob job = builder.build(r, "replay");
  const fs::path out = out_given.empty() ? dir / (run.prefix + "replay.html") : out_given;
  writeReplay(run, *job.model, *job.terrain, st.replay, out);
  std::cout << "replay: " << out.string() << "\n";
}

}  // namespace

void addReplayCommand(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "replay",
      "3D replay of a rollout in the browser: one self-contained HTML file (three.js "
      "embedded, no network needed) with the robot, terrain, contact forces, predicted and "
      "actual footholds, CoM path and MPC prediction, a timeline with pushes and switches, "
      "the run's status and settings. DIR is a rollout's --out folder, or a study's with "
      "--run LABEL.");
  auto opts = std::make_shared<SettingsOptions>(*sub, Settings{}, std::vector<std::string>{"replay"});
  opts->shorthand("--frame-rate", "replay.frame_rate", "frames per simulated second");
  auto dir = std::make_shared<std::string>();
  auto label = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  sub->add_option("DIR", *dir, "the run's output folder")->required();
  sub->add_option("--run", *label,
                  "a study's run: its file label (DIR/LABEL_rollout.csv), e.g. hyq_C1");
  sub->add_option("--out", *out, "the HTML file (default DIR/[LABEL_]replay.html)");
  sub->callback([opts, dir, label, out, sub] {
    require(!(given(*sub, "--out") && out->empty()), "--out: empty path (give a file)");
    require(!(given(*sub, "--run") && label->empty()), "--run: empty label");
    runReplayCommand(opts->resolve(), *dir, *label, *out);
  });
}

}  // namespace trotlab::cli
