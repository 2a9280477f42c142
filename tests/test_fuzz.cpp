// Seeded random-mutation fuzzing of the readers (URDF, YAML config, scenario, heightmap
// CSV), bounded in count and time: a reader must accept a mutated input or reject it with an
// InputError; any other exception fails the test, a crash or hang fails the suite.
#include <unistd.h>

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "test_util.hpp"

#include "control/locomotion_controller.hpp"
#include "core/input_file.hpp"
#include "models/model.hpp"
#include "models/robot_description.hpp"
#include "sim/simbody_plant.hpp"
#include "sim/rollout.hpp"
#include "terrain/scenario.hpp"

namespace trotlab {
namespace {

using test::readFile;

namespace fs = std::filesystem;

/// One random edit of `text`: flip, insert, delete, duplicate, truncate, or splice in a
/// token that readers must handle (numbers at the edge, brackets, markup, separators).
std::string mutate(std::string text, std::mt19937& rng) {
  static const std::vector<std::string> tokens{
      "nan", "inf", "-1e308", "1e308", "1e-320", "-0", "2147483648", "abc", "[", "]", "{",
      "}", ":", "- ", ",", ",,", "\n", "\"", "'", "<a>", "</robot>", "<joint", "/>", "&amp;",
      "---\n", "&anchor", "*anchor", "!!binary", "\t", "\r\n", "#", "%", "\x00", "\xff"};
  auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n)(rng); };
  const int edits = 1 + static_cast<int>(pick(3));
  for (int e = 0; e < edits; ++e) {
    const std::size_t at = text.empty() ? 0 : pick(text.size() - 1);
    switch (pick(6)) {
      case 0:
        if (!text.empty()) text[at] = static_cast<char>(text[at] ^ (1 << pick(7)));
        break;
      case 1:
        text.insert(at, 1, static_cast<char>(pick(255)));
        break;
      case 2:
        text.erase(at, pick(40));
        break;
      case 3: {
        const std::string chunk = text.substr(at, pick(200));
        text.insert(pick(text.size()), chunk);
        break;
      }
      case 4:
        text.resize(pick(text.size()));
        break;
      default:
        text.insert(at, tokens[pick(tokens.size() - 1)]);
        break;
    }
  }
  return text;
}

struct FuzzStats {
  int accepted = 0, rejected = 0;
};

/// Runs `read` on `iterations` mutations of `seed` (or until `budget` passes).
FuzzStats fuzz(const std::string& name, const std::string& seed, const fs::path& file,
               int iterations, std::chrono::seconds budget,
               const std::function<void(const fs::path&)>& read) {
  std::mt19937 rng(20261216u);
  FuzzStats st;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < iterations && std::chrono::steady_clock::now() - t0 < budget; ++i) {
    const std::string input = mutate(seed, rng);
    std::ofstream(file, std::ios::binary | std::ios::trunc) << input;
    try {
      read(file);
      ++st.accepted;
    } catch (const InputError&) {
      ++st.rejected;
    } catch (const std::exception& e) {
      const fs::path keep = file.string() + ".failing";
      std::ofstream(keep, std::ios::binary) << input;
      ADD_FAILURE() << name << " mutation " << i << ": not an InputError: " << e.what()
                    << " (input kept in " << keep << ")";
      return st;
    }
  }
  std::printf("fuzz %s: %d accepted, %d rejected (InputError)\n", name.c_str(), st.accepted,
              st.rejected);
  return st;
}

class Fuzz : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("trotlab_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(Fuzz, UrdfReader) {
  const std::string seed = readFile(findRobotUrdf("hyq"));
  ASSERT_FALSE(seed.empty());
  const FuzzStats st = fuzz("URDF", seed, dir_ / "robot.urdf", 3000, std::chrono::seconds(20),
                            [](const fs::path& p) { Model::load(p.string()); });
  EXPECT_GT(st.rejected, 0);
  EXPECT_GT(st.accepted + st.rejected, 50);
}

TEST_F(Fuzz, YamlConfigReader) {
  const std::string seed =
      "robot: hyqreal\ncontroller: C5\nrollout:\n  vf: 0.5\n  duration: 10.0\n"
      "mpc:\n  samples: 20\n  rate: 25\n  weight_input: 1.0e-9\n"
      "legs:\n  stance_kp: 60\ntrunk: {kp_z: 400, kd_z: 40}\npushes: [700@2.0+0.1]\n";
  const FuzzStats st = fuzz("YAML config", seed, dir_ / "config.yaml", 20000,
                            std::chrono::seconds(10), [](const fs::path& p) {
                              const YAML::Node cfg = loadYamlFile(p, "--config");
                              if (!cfg || cfg.IsNull()) return;
                              require(cfg.IsMap(), "not a map");
                              ControllerSettings cs;
                              RolloutSettings rs;
                              readSettings(cfg["rollout"], "rollout", rs);
                              readSettings(cfg["mpc"], "mpc", cs.mpc);
                              readSettings(cfg["legs"], "legs", cs.legs);
                              readSettings(cfg["trunk"], "trunk", cs.trunk);
                              if (cfg["pushes"] && cfg["pushes"].IsSequence()) {
                                for (const auto& n : cfg["pushes"]) {
                                  if (n.IsScalar()) parsePush(n.Scalar());
                                }
                              }
                            });
  EXPECT_GT(st.rejected, 0);
  EXPECT_GT(st.accepted, 0);
}

TEST_F(Fuzz, ScenarioReader) {
  const std::string seed = readFile(fs::path(TROTLAB_SOURCE_DIR) / "examples" / "scenario_beams.yaml");
  ASSERT_FALSE(seed.empty());
  const FuzzStats st = fuzz("scenario", seed, dir_ / "scenario.yaml", 5000,
                            std::chrono::seconds(15),
                            [](const fs::path& p) { loadScenario(p); });
  EXPECT_GT(st.rejected, 0);
}

TEST_F(Fuzz, HeightmapCsvReader) {
  std::string seed;
  for (int i = 0; i < 12; ++i) {
    for (int j = 0; j < 12; ++j) seed += (j ? "," : "") + std::to_string(0.01 * ((i * j) % 7));
    seed += "\n";
  }
  const FuzzStats st = fuzz("heightmap CSV", seed, dir_ / "map.csv", 10000,
                            std::chrono::seconds(10),
                            [](const fs::path& p) { loadHeightmapCsv(p, 0.02); });
  EXPECT_GT(st.rejected, 0);
  EXPECT_GT(st.accepted, 0);
}

}  // namespace
}  // namespace trotlab
