// trotlab gait: lift-off/touchdown table (thesis Table 5.1) and stance changes (Table 5.2).
#include <cstdio>
#include <iostream>

#include "cli/common.hpp"
#include "cli/settings_cli.hpp"
#include "control/gait/gait.hpp"
#include "core/atomic_file.hpp"
#include "core/csv_writer.hpp"
#include "core/error.hpp"
#include "core/json_writer.hpp"

namespace trotlab::cli {

namespace {

struct GaitArgs {
  GaitSettings gait;
  std::string sequence = "trot";
  int cycles = 2;
  std::string out;
};

std::string cell(double t) { return formatNumber(t, 6); }

void runGait(const GaitArgs& a, const Settings& st) {
  const std::string started = nowUtc();
  checkRange("--fs", a.gait.step_frequency, "Hz", kStepFrequencyRange);
  checkRange("--df", a.gait.duty_factor, "", kDutyFactorRange);
  checkRange("--cycles", a.cycles, "", Range::closed(1, 1000));
  const GaitSchedule gait(findGaitSequence(a.sequence), a.gait.step_frequency,
                          a.gait.duty_factor);
  const auto changes = gait.calcStanceChanges(0.0, a.cycles);

  // Table 5.1: row c holds the lift-offs of cycle c and the touchdowns ending cycle c-1.
  std::vector<std::string> h1{"cycle[-]"};
  for (auto leg : kLegNames) h1.push_back("T_" + std::string(leg) + "[s]");
  for (auto leg : kLegNames) h1.push_back("L_" + std::string(leg) + "[s]");
  std::vector<std::vector<std::string>> events;
  for (int c = 0; c <= a.cycles; ++c) {
    std::vector<std::string> row{std::to_string(c)};
    for (int leg = 0; leg < kNumLegs; ++leg)
      row.push_back(c == 0 ? "-" : cell(gait.findLiftoffTime(leg, c - 1) +
                                        gait.getSwingDuration()));
    for (int leg = 0; leg < kNumLegs; ++leg)
      row.push_back(c == a.cycles ? "-" : cell(gait.findLiftoffTime(leg, c)));
    events.push_back(row);
  }

  std::printf("gait %s: f_s = %g Hz, D_f = %g, period %.4f s, swing %.4f s, stance %.4f s\n\n",
              a.sequence.c_str(), a.gait.step_frequency, a.gait.duty_factor, gait.getPeriod(),
              gait.getSwingDuration(), gait.getStanceDuration());
  std::printf("Touchdown (T) and lift-off (L) times [s] (cf. thesis Table 5.1)\n");
  for (const auto& h : h1) std::printf("%-10s", h.c_str());
  std::printf("\n");
  for (const auto& r : events) {
    for (const auto& c : r) std::printf("%-10s", c.c_str());
    std::printf("\n");
  }
  std::printf("\nStance changes k with Delta t[k] [s] (cf. thesis Table 5.2)\n");
  std::printf("%-4s %-8s %-6s %-10s %s\n", "k", "event", "leg", "type", "dt[s]");
  for (std::size_t k = 0; k < changes.size(); ++k) {
    std::printf("%-4zu %-8s %-6s %-10s %.4f\n", k, changes[k].label().c_str(),
                std::string(kLegNames[changes[k].leg]).c_str(),
                changes[k].liftoff ? "lift-off" : "touchdown", changes[k].dt);
  }

  if (!a.out.empty()) {
    ensureOutputDirectory(a.out);
    CsvWriter e(std::filesystem::path(a.out) / "gait_events.csv", h1);
    for (const auto& r : events) e.rowCells(r);
    CsvWriter s(std::filesystem::path(a.out) / "stance_changes.csv",
                {"k[-]", "event", "leg", "type", "t[s]", "dt[s]"});
    for (std::size_t k = 0; k < changes.size(); ++k) {
      s.rowCells({std::to_string(k), changes[k].label(), std::string(kLegNames[changes[k].leg]),
                  changes[k].liftoff ? "liftoff" : "touchdown", cell(changes[k].t),
                  cell(changes[k].dt)});
    }
    e.commit();
    s.commit();
    writeSettingsFile(a.out, st, {"robot", "gait", "gait_table"}, started, {});
  }
}

}  // namespace

void addGaitCommand(CLI::App& app) {
  auto args = std::make_shared<GaitArgs>();
  CLI::App* sub = app.add_subcommand(
      "gait", "Gait timings: every lift-off/touchdown per leg (Table 5.1) and the ordered "
              "stance changes k with Delta t[k] (Table 5.2). LF and RH lift off at t = 0.");
  sub->add_option("--out", args->out,
                  "directory for gait_events.csv and stance_changes.csv (optional)");
  auto o = std::make_shared<SettingsOptions>(
      *sub, Settings{}, std::vector<std::string>{"robot", "gait", "gait_table"});
  o->shorthand("--robot", "robot",
               "hyq, hyqreal or a URDF path: the robot whose scaled defaults an auto "
               "gait.step_frequency takes");
  o->shorthand("--cycles", "gait_table.cycles", "gait cycles to list");
  o->shorthand("--fs", "gait.step_frequency", "step frequency f_s");
  o->shorthand("--df", "gait.duty_factor", "duty factor D_f");
  o->shorthand("--gait", "gait.sequence", "gait sequence G");
  sub->callback([args, sub, o] {
    require(!(given(*sub, "--out") && args->out.empty()), "--out: empty path (give a folder)");
    const Settings st = o->resolve();
    GaitArgs a = *args;
    a.gait = st.control.gait;
    a.sequence = st.control.gait.sequence;
    a.cycles = st.gait_table.cycles;
    runGait(a, st);
  });
}

}  // namespace trotlab::cli
