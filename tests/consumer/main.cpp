// Uses trotlab as a library: the batch runner on one rollout; prints its status and RMS
// velocity error.
#include <cstdio>

#include "analysis/batch.hpp"

int main() {
  trotlab::Settings s;
  s.robot = "hyq";
  s.controller = "C1";
  s.rollout.duration = 0.5;
  s.rollout.command.v_H.x() = 0.3;
  trotlab::RolloutJobBuilder builder;
  const trotlab::RolloutOutcome out = trotlab::runJob(builder.build(s, "consumer"));
  std::printf("status %s rms_verr %.6f\n", trotlab::toString(out.metrics.status), out.metrics.rms_verr);
  return out.metrics.fell() ? 1 : 0;
}
