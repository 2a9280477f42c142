// The URDF loader (models/robot_description.hpp) on good and bad input, the shipped models'
// masses and poses, and the strict number parsing of core/parse.hpp.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "core/parse.hpp"
#include "models/model.hpp"
#include "models/robot_description.hpp"
#include "test_util.hpp"

namespace trotlab {
namespace {

using test::readFile;

namespace fs = std::filesystem;

/// A scratch directory for one test, removed afterwards.
class Loader : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::random_device rd;
    dir_ = fs::temp_directory_path() /
           ("trotlab_test_" + std::string(info->name()) + "_" + std::to_string(rd()));
    fs::create_directories(dir_);
    hyq_ = readFile(findRobotUrdf("hyq"));
    ASSERT_FALSE(hyq_.empty());
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  /// hyq.urdf with the first occurrence of `from` replaced (the edit must apply).
  std::string edited(const std::string& from, const std::string& to) {
    std::string s = hyq_;
    const auto pos = s.find(from);
    EXPECT_NE(pos, std::string::npos) << "edit target not found: " << from;
    if (pos != std::string::npos) s.replace(pos, from.size(), to);
    return s;
  }

  fs::path dir_;
  std::string hyq_;
};

TEST_F(Loader, UnmodifiedCopyLoads) {
  // Control for the edits below: the copy itself is fine (no sidecar next to it, so the
  // nominal pose is derived by IK instead of read).
  const fs::path p = write("copy.urdf", hyq_);
  RobotDescription d;
  ASSERT_NO_THROW(d = loadRobotDescription(p));
  EXPECT_FALSE(d.nominal_from_sidecar);
  EXPECT_NEAR(d.totalMass(), 84.756, 1e-3);
  ASSERT_NO_THROW(Model::load(p.string()));
}

TEST_F(Loader, MissingFile) {
  EXPECT_THROW(loadRobotDescription(dir_ / "does_not_exist.urdf"), InputError);
  EXPECT_THROW(Model::load((dir_ / "does_not_exist.urdf").string()), InputError);
}

TEST_F(Loader, MalformedXml) {
  EXPECT_THROW(loadRobotDescription(write("cut.urdf", hyq_.substr(0, hyq_.size() / 2))),
               InputError);
  EXPECT_THROW(loadRobotDescription(write("junk.urdf", "this is not <xml")), InputError);
  EXPECT_THROW(loadRobotDescription(write("empty.urdf", "")), InputError);
}

TEST_F(Loader, ThreeLegs) {
  const auto begin = hyq_.find("  <!-- RH leg -->");
  const auto end = hyq_.find("</robot>");
  ASSERT_NE(begin, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  std::string s = hyq_;
  s.erase(begin, end - begin);
  ASSERT_EQ(s.find("rh_"), std::string::npos);
  EXPECT_THROW(loadRobotDescription(write("three.urdf", s)), InputError);
}

TEST_F(Loader, PrismaticLegJoint) {
  const std::string s = edited(R"(name="lf_kfe_joint" type="revolute")",
                               R"(name="lf_kfe_joint" type="prismatic")");
  EXPECT_THROW(loadRobotDescription(write("prismatic.urdf", s)), InputError);
}

TEST_F(Loader, LegWithTwoJoints) {
  // The knee becomes fixed: the lower leg merges into the upper leg, leaving 2 joints.
  const std::string s =
      edited(R"(name="rh_kfe_joint" type="revolute")", R"(name="rh_kfe_joint" type="fixed")");
  EXPECT_THROW(loadRobotDescription(write("two.urdf", s)), InputError);
}

// Feet that are not a sphere collision, as published (a box or mesh on a foot link, or no
// collision at all): the foot is the far end of the lower leg, the fixed foot link's origin
// (where HyQ's sphere sits), with the default radius, and says so; a sidecar's
// foot_link_suffix and foot_radius take precedence; without any fixed link, twice the lower
// leg's CoM from the knee. Two spheres are refused.
TEST_F(Loader, FeetWithoutSpheres) {
  const RobotDescription ref = loadRobotDescription(write("ref.urdf", hyq_));
  std::string box = hyq_;
  for (std::size_t pos; (pos = box.find(R"(<sphere radius="0.02175"/>)")) != std::string::npos;)
    box.replace(pos, std::string(R"(<sphere radius="0.02175"/>)").size(), R"(<box size="0.04 0.04 0.04"/>)");
  RobotDescription d;
  ASSERT_NO_THROW(d = loadRobotDescription(write("box.urdf", box)));
  for (int leg = 0; leg < kNumLegs; ++leg) {
    EXPECT_LE((d.legs[leg].p_LF - ref.legs[leg].p_LF).norm(), 1e-12) << "leg " << leg;
    EXPECT_DOUBLE_EQ(d.legs[leg].foot_radius, 0.02);
    EXPECT_NE(d.legs[leg].foot_source.find("far end"), std::string::npos) << d.legs[leg].foot_source;
  }
  // The sidecar names the foot link and its radius.
  write("box.yaml", "foot_link_suffix: _foot\nfoot_radius: 0.03\n");
  ASSERT_NO_THROW(d = loadRobotDescription(dir_ / "box.urdf"));
  EXPECT_DOUBLE_EQ(d.legs[LF].foot_radius, 0.03);
  EXPECT_EQ(d.legs[LF].foot_link, "lf_foot");
  EXPECT_NE(d.legs[LF].foot_source.find("foot_link_suffix"), std::string::npos);
  write("box.yaml", "foot_link_suffix: _toe\n");
  EXPECT_THROW(loadRobotDescription(dir_ / "box.urdf"), InputError);
  write("box.yaml", "foot_radius: -1\n");
  EXPECT_THROW(loadRobotDescription(dir_ / "box.urdf"), InputError);
  // Two spheres on one lower leg.
  const std::string two = edited(R"(<sphere radius="0.02175"/></geometry>)",
                                 R"(<sphere radius="0.02175"/></geometry></collision>)"
                                 R"(<collision><geometry><sphere radius="0.01"/></geometry>)");
  EXPECT_THROW(loadRobotDescription(write("two_spheres.urdf", two)), InputError);
}

// URDFs as published: a massless dummy root link (a KDL workaround) and a sensor link, both
// with the placeholder inertia "1e-6 everywhere" (not positive definite on its own), fixed to
// the trunk; a continuous knee. They load: physicality is checked on the merged bodies, with a
// tolerance relative to each body's own scale. The robot is HyQ to the placeholders' 2e-6 kg.
TEST_F(Loader, PublishedConventionsLoad) {
  const std::string placeholder =
      R"(<inertial><mass value="1e-6"/><inertia ixx="1e-6" ixy="1e-6" ixz="1e-6" iyy="1e-6" )"
      R"(iyz="1e-6" izz="1e-6"/></inertial>)";
  std::string s = edited(R"(<robot name="hyq">)",
                         R"(<robot name="hyq_published">)"
                         R"(<link name="base">)" + placeholder + R"(</link>)"
                         R"(<joint name="base_to_trunk" type="fixed"><parent link="base"/>)"
                         R"(<child link="trunk"/><origin xyz="0 0 0"/></joint>)"
                         R"(<link name="imu_link">)" + placeholder + R"(</link>)"
                         R"(<joint name="imu_joint" type="fixed"><parent link="trunk"/>)"
                         R"(<child link="imu_link"/><origin xyz="0.1 0 0.05"/></joint>)");
  const auto knee = s.find(R"(name="lf_kfe_joint" type="revolute")");
  ASSERT_NE(knee, std::string::npos);
  s.replace(knee, std::string(R"(name="lf_kfe_joint" type="revolute")").size(),
            R"(name="lf_kfe_joint" type="continuous")");
  RobotDescription d;
  ASSERT_NO_THROW(d = loadRobotDescription(write("published.urdf", s)));
  EXPECT_EQ(d.trunk_link, "base");
  EXPECT_NEAR(d.totalMass(), 84.756 + 2e-6, 1e-9);
  EXPECT_NEAR(d.legs[LF].joints[2].lower, -2.0 * M_PI, 1e-12);
  EXPECT_NEAR(d.legs[LF].joints[2].upper, 2.0 * M_PI, 1e-12);
  const auto published = Model::load(write("published2.urdf", s).string());
  const auto hyq = Model::load("hyq");
  Data a(*published), b(*hyq);
  RobotState x;
  x.q = hyq->getNominalJointAngles();
  setState(*published, a, x);
  setState(*hyq, b, x);
  calcMassMatrix(*published, a);
  calcMassMatrix(*hyq, b);
  // The placeholders add ~1e-6 kg and ~1e-6 kg m^2: 1e-5 relative to |M| ~ 100.
  EXPECT_LE((a.M - b.M).norm(), 1e-5 * b.M.norm());
}

// A body whose own inertia is not physical is still refused, with the body named.
TEST_F(Loader, NonPhysicalBodyIsRefused) {
  const auto b = hyq_.find("<inertia ");
  ASSERT_NE(b, std::string::npos);
  const auto e = hyq_.find("/>", b);
  std::string s = hyq_;
  s.replace(b, e + 2 - b, R"(<inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="5"/>)");
  try {
    loadRobotDescription(write("nonphysical.urdf", s));
    FAIL() << "a trunk with principal moments 0.1, 0.1, 5 loaded";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("not physical"), std::string::npos) << err.what();
    EXPECT_NE(std::string(err.what()).find("trunk"), std::string::npos) << err.what();
  }
}

TEST(Models, UnknownRobotName) {
  EXPECT_THROW(findRobotUrdf("nosuchrobot"), InputError);
  EXPECT_THROW(Model::load("nosuchrobot"), InputError);
  EXPECT_NO_THROW(findRobotUrdf("hyq"));
}

TEST(Models, MassTotalsAndLegShares) {
  const auto hyq = test::robot("hyq");
  const auto real = test::robot("hyqreal");
  // models/README.md mass tables. HyQ's numbers are given to 1 g; HyQReal's trunk is
  // defined as 130 - legs, so its total is exact up to decimal rounding of the URDF.
  EXPECT_NEAR(hyq->getTotalMass(), 84.756, 1e-3);
  EXPECT_NEAR(real->getTotalMass(), 130.0, 1e-6);
  EXPECT_NEAR(hyq->getLegsMass(), 25.796, 1e-3);
  EXPECT_NEAR(real->getLegsMass(), 48.572, 1e-3);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    EXPECT_NEAR(hyq->getLegMass(leg), 6.449, 1e-3);
    EXPECT_NEAR(real->getLegMass(leg), 12.143, 1e-3);
  }
  // Legs / total: 0.304 and 0.374 (README; the robot reference: 0.30 and 0.37); HyQReal's legs are
  // the larger share, the thesis' point.
  const double r_hyq = hyq->getLegsMass() / hyq->getTotalMass();
  const double r_real = real->getLegsMass() / real->getTotalMass();
  EXPECT_NEAR(r_hyq, 0.304, 1e-3);
  EXPECT_NEAR(r_real, 0.374, 1e-3);
  EXPECT_GT(r_real, r_hyq);
  // The sum of the body masses Simbody sees is the same total.
  for (const auto& m : {hyq, real}) {
    Data d(*m);
    setState(*m, d, RobotState{});
    double sum = 0.0;
    for (const auto& b : calcBodyKinematics(*m, d)) sum += b.mass;
    EXPECT_NEAR(sum, m->getTotalMass(), 1e-9);
  }
}

TEST(Models, SidecarNominalPoseAndHeight) {
  const auto hyq = test::robot("hyq");
  const auto real = test::robot("hyqreal");
  EXPECT_TRUE(hyq->description().nominal_from_sidecar);
  EXPECT_TRUE(real->description().nominal_from_sidecar);
  const Vec12 qh = hyq->getNominalJointAngles();
  EXPECT_EQ(Vec3(qh.segment<3>(3 * LF)), Vec3(-0.2, 0.75, -1.5));
  EXPECT_EQ(Vec3(qh.segment<3>(3 * LH)), Vec3(-0.2, -0.75, 1.5));
  EXPECT_EQ(Vec3(real->getNominalJointAngles().segment<3>(3 * RH)), Vec3(0.0, 0.9, -1.8));
  // Standing heights (README: 0.5957 m and 0.4920 m; the robot reference ~0.60 and ~0.50).
  EXPECT_GE(hyq->getNominalTrunkHeight(), 0.57);
  EXPECT_LE(hyq->getNominalTrunkHeight(), 0.62);
  EXPECT_GE(real->getNominalTrunkHeight(), 0.47);
  EXPECT_LE(real->getNominalTrunkHeight(), 0.52);
  // Independent of the model's bookkeeping: trunk height = foot radius - lowest foot-centre
  // z from the leg FK at the nominal pose (all feet on the ground when the trunk is level).
  for (const auto& m : {hyq, real}) {
    double lowest = 0.0;
    const Vec12 q = m->getNominalJointAngles();
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const Vec3 p = m->legKinematics(leg).calcFootPosition(q.segment<3>(3 * leg));
      lowest = std::min(lowest, p.z() - m->description().legs[leg].foot_radius);
      EXPECT_LE((p - m->getNominalFootPositions()[leg]).norm(), 1e-12);
    }
    EXPECT_NEAR(m->getNominalTrunkHeight(), -lowest, 1e-12);
  }
}

// 15. Strict number parsing.
TEST(Parse, Doubles) {
  EXPECT_DOUBLE_EQ(parseDouble("--x", "1.5"), 1.5);
  EXPECT_DOUBLE_EQ(parseDouble("--x", " -2e-3 "), -2e-3);
  EXPECT_DOUBLE_EQ(parseDouble("--x", "+4"), 4.0);
  for (const std::string bad : {"abc", "1.5x", "", " ", "nan", "NaN", "inf", "-inf", "1e400",
                                "1,5", "--1", "0x10"}) {
    EXPECT_THROW(parseDouble("--x", bad), InputError) << "'" << bad << "'";
  }
}

TEST(Parse, DoubleLists) {
  const std::vector<double> v = parseDoubleList("--v", " 1, 2 ,3");
  ASSERT_EQ(v.size(), 3u);
  EXPECT_DOUBLE_EQ(v[0], 1.0);
  EXPECT_DOUBLE_EQ(v[1], 2.0);
  EXPECT_DOUBLE_EQ(v[2], 3.0);
  EXPECT_NO_THROW(parseDoubleList("--v", "1,2,3", 3));
  EXPECT_THROW(parseDoubleList("--v", "1,2", 3), InputError);
  EXPECT_THROW(parseDoubleList("--v", "1,2,3,4", 3), InputError);
  EXPECT_THROW(parseDoubleList("--v", "1,,3"), InputError);
  EXPECT_THROW(parseDoubleList("--v", "1,2,"), InputError);
  EXPECT_THROW(parseDoubleList("--v", "1,x,3"), InputError);
  EXPECT_THROW(parseDoubleList("--v", "1,nan,3"), InputError);
}

}  // namespace
}  // namespace trotlab
