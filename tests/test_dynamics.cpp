#include <gtest/gtest.h>
#include "models/model.hpp"
using namespace trotlab;
TEST(Smoke, Load) { auto m = Model::load("hyq"); EXPECT_NEAR(m->getTotalMass(), 84.756, 1e-3); }
