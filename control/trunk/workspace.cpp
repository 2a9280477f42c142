#include "control/trunk/workspace.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <tuple>

namespace trotlab {

Vec2 calcVerticalReach(const LegKinematics& kin, const Vec3& p_BF_nominal, const Vec3& q_nominal,
                       double stride, const IkSettings& ik, const FootLoad* load) {
  const std::array<double, 3> dx{-0.5 * stride, 0.0, 0.5 * stride};
  auto reachable = [&](double dz) {
    for (double x : dx) {
      const IkResult r = solveLegIk(kin, p_BF_nominal + Vec3(x, 0.0, dz), q_nominal, q_nominal, ik);
      if (!r.success) return false;
      if (load) {
        const Vec3 tau = kin.calcFootJacobian(r.q).transpose() * Vec3(0.0, 0.0, load->f_z);
        if ((tau.cwiseAbs().array() > load->tau_max.array()).any()) return false;
      }
    }
    return true;
  };
  if (!reachable(0.0)) return Vec2::Zero();
  Vec2 out;
  for (int dir = 0; dir < 2; ++dir) {
    const double sign = dir == 0 ? 1.0 : -1.0;
    double lo = 0.0, hi = 1.0;  // [m] reachable, unreachable
    if (reachable(sign * hi)) {
      out[dir] = hi;
      continue;
    }
    for (int it = 0; it < 30 && hi - lo > 1e-4; ++it) {
      const double mid = 0.5 * (lo + hi);
      (reachable(sign * mid) ? lo : hi) = mid;
    }
    out[dir] = lo;
  }
  return out;
}

Vec2 findVerticalReach(const Model& model, int leg, double stride, const IkSettings& ik,
                       const FootLoad* load) {
  using Key = std::tuple<std::uint64_t, int, double, double, int, bool, double, double, double,
                         double>;
  const Vec3 tau = load ? load->tau_max : Vec3::Zero();
  auto compute = [&] {
    return calcVerticalReach(model.legKinematics(leg), model.getNominalFootPositions()[leg],
                             model.getNominalJointAngles().segment<3>(3 * leg), stride, ik, load);
  };
  // A NaN would break the key's ordering: such arguments are computed, never memoised.
  if (!std::isfinite(stride) || !std::isfinite(ik.tolerance) || !tau.allFinite() ||
      (load && !std::isfinite(load->f_z))) {
    return compute();
  }
  const Key key(model.getInstanceId(), leg, stride, ik.tolerance, ik.max_iterations,
                load != nullptr, load ? load->f_z : 0.0, tau.x(), tau.y(), tau.z());
  static std::mutex mutex;
  static std::map<Key, Vec2> memo;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto it = memo.find(key);
    if (it != memo.end()) return it->second;
  }
  // Computed outside the lock (two threads may both compute it: the same value).
  const Vec2 reach = compute();
  const std::lock_guard<std::mutex> lock(mutex);
  memo.emplace(key, reach);
  return reach;
}

void findHeightBounds(const std::array<double, kNumLegs>& z_feet,
                      const std::array<Vec2, kNumLegs>& com_above_foot, double& lo, double& hi) {
  lo = -1e300;
  hi = 1e300;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    lo = std::max(lo, z_feet[leg] + com_above_foot[leg].x());
    hi = std::min(hi, z_feet[leg] + com_above_foot[leg].y());
  }
}

double clampToBounds(double z, double lo, double hi) {
  if (lo > hi) return 0.5 * (lo + hi);  // no height reaches every foot: split the shortfall
  return std::clamp(z, lo, hi);
}

}  // namespace trotlab
