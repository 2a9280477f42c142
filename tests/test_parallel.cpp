// Studies on several threads: many short parallel studies (one shared Model per robot, a
// Data and a Plant per rollout) give the serial study's outputs byte for byte. `make tsan`
// runs these under ThreadSanitizer, which fails on any data race (e.g. the shared Model's
// Simbody handles, whose reference counts are not atomic, copied on worker threads).
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "test_util.hpp"

#include "analysis/settings_tree.hpp"
#include "analysis/studies.hpp"
#include "control/locomotion_controller.hpp"
#include "models/model.hpp"
#include "sim/rollout.hpp"

namespace trotlab {
namespace {

using test::readFile;

namespace fs = std::filesystem;

TEST(ParallelStudies, ManyShortParallelStudiesEqualTheSerialOne) {
  const fs::path dir = fs::temp_directory_path() / ("trotlab_parallel_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  Settings st;
  st.rollout.command.v_H.x() = 0.5;
  st.rollout.duration = 0.3;
  st.study.segment = 0.3;
  st.study.transition = 0.1;
  st.study.jobs = 1;
  runCompensationStudy({"hyq"}, st, dir / "serial");
  const std::string serial = readFile(dir / "serial" / "compensation_summary.csv");
  ASSERT_FALSE(serial.empty());
  st.study.jobs = 2;
  for (int k = 0; k < 2; ++k) {
    const fs::path out = dir / ("parallel" + std::to_string(k));
    runCompensationStudy({"hyq"}, st, out);
    EXPECT_EQ(readFile(out / "compensation_summary.csv"), serial) << "parallel study " << k;
  }
  fs::remove_all(dir);
}

// Simbody's handle counts are updated out of line, inside the (uninstrumented) library, so
// ThreadSanitizer cannot see a race on them; instead two threads hammer what worker
// threads run on the shared Model, and the counts must neither drift nor change.
TEST(ParallelStudies, WorkerThreadsNeverCopyTheSharedModelsSimbodyHandles) {
  const auto model = Model::load("hyq");
  const int before = findBodyHandleCount(*model);
  auto work = [&] {
    Data data(*model);
    RobotState x = standingState(*model);
    for (int i = 0; i < 20000; ++i) {
      x.q[i % 12] += 1e-6;
      setState(*model, data, x);
      (void)calcBodyKinematics(*model, data);
    }
    for (int i = 0; i < 20; ++i) {
      LocomotionController c(model, findConfiguration(i % 2 ? "C5" : "C1"), ControllerSettings{},
                             findGaitSequence("trot"));
    }
  };
  std::thread a(work), b(work);
  a.join();
  b.join();
  EXPECT_EQ(findBodyHandleCount(*model), before);
}

}  // namespace
}  // namespace trotlab
