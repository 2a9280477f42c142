#include "sim/simbody_plant.hpp"

#include <cmath>

#include "core/error.hpp"
#include "models/multibody.hpp"

namespace trotlab {


struct SimbodyPlant::Impl : RobotSystem {
  using RobotSystem::RobotSystem;
  SimTK::State state;
  SimTK::Vector mobility_forces;
  SimTK::Vector_<SimTK::SpatialVec> body_forces;
  SimTK::Vector udot;
  SimTK::Vector_<SimTK::SpatialVec> A_GB;
  std::array<bool, kNumLegs> has_anchor{};
};

SimbodyPlant::SimbodyPlant(std::shared_ptr<const Model> model,
                           std::shared_ptr<const Terrain> terrain, PlantSettings settings)
    : Plant(std::move(model), std::move(terrain)),
      settings_(settings),
      impl_(std::make_unique<Impl>(model_->description())) {
  checkSettings(settings_, "plant.");
  resolvePlantDefaults(*model_, settings_);
  if (const std::string error = findPlantSettingsError(*model_, settings_); !error.empty()) {
    throw InputError(error);
  }
  impl_->state = impl_->system.getDefaultState();
  impl_->mobility_forces = SimTK::Vector(kNumDofs, 0.0);
  anchor_.fill(Vec3::Zero());
  RobotState x0;
  x0.p_WB.z() = model_->getNominalTrunkHeight();
  x0.q = model_->getNominalJointAngles();
  reset(x0);
}

SimbodyPlant::~SimbodyPlant() = default;

void SimbodyPlant::reset(const RobotState& x0) {
  require(x0.p_WB.allFinite() && x0.q.allFinite() && x0.u.allFinite(),
          "initial state is not finite");
  setSimbodyState(x0, impl_->state);
  impl_->state.updTime() = 0.0;
  impl_->system.realize(impl_->state, SimTK::Stage::Velocity);
  time_ = 0.0;
  impl_->has_anchor.fill(false);
  contacts_ = {};
}

int SimbodyPlant::setJointTorques(const Vec12& tau) {
  const Vec12 limit = model_->getJointEffortLimits();
  int clipped = 0;
  for (int j = 0; j < kNumJoints; ++j) {
    double t = std::isfinite(tau[j]) ? tau[j] : 0.0;
    if (std::abs(t) > limit[j]) {
      t = std::copysign(limit[j], t);
      ++clipped;
    }
    tau_[j] = t;
  }
  return clipped;
}

void SimbodyPlant::setGravity(bool on) {
  gravity_ = on ? kGravity : 0.0;
  impl_->gravity.setMagnitude(impl_->state, gravity_);
  impl_->system.realize(impl_->state, SimTK::Stage::Velocity);
}

void SimbodyPlant::advance(double duration) {
  const double h = settings_.time_step;
  const long n = std::max<long>(1, std::lround(std::ceil(duration / h - 1e-9)));
  const double hh = duration / n;
  for (long i = 0; i < n; ++i) step(hh);
}

void SimbodyPlant::step(double h) {
  Impl& m = *impl_;
  SimTK::State& s = m.state;
  m.system.realize(s, SimTK::Stage::Dynamics);  // required by the forward dynamics below
  const ContactSettings& cs = settings_.contact;
  calcGravityBodyForces(m.matter, s, gravity_, m.body_forces);
  for (int j = 0; j < kNumJoints; ++j) m.mobility_forces[6 + j] = tau_[j];
  if (f_ext_.squaredNorm() > 0.0) {
    const SimTK::Vec3 com = m.bodies.trunk.getBodyMassCenterStation(s);
    m.bodies.trunk.applyForceToBodyPoint(s, com, toSimTK(f_ext_), m.body_forces);
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    FootContact& fc = contacts_[leg];
    const SimTK::MobilizedBody& foot = m.matter.getMobilizedBody(m.bodies.foot_bodies[leg]);
    const Vec3 c = toEigen(foot.findStationLocationInGround(s, m.bodies.p_LF[leg]));
    const Vec3 v = toEigen(foot.findStationVelocityInGround(s, m.bodies.p_LF[leg]));
    const double r = model_->description().legs[leg].foot_radius;
    const ContactPoint cp = findContactPoint(*terrain_, c, r);
    if (!cp.hit) {
      fc = {};
      m.has_anchor[leg] = false;
      continue;
    }
    if (!m.has_anchor[leg]) {
      anchor_[leg] = cp.p_ground;
      m.has_anchor[leg] = true;
    }
    const ContactForce f = calcContactForce(cs, cp, v, anchor_[leg]);
    fc.sliding = f.sliding;
    const Vec3& n = cp.normal;
    fc.active = true;
    fc.force_W = f.force_W;
    fc.point_W = c - r * n;
    // Applied at the sphere centre, where the spring-dampers measure position and velocity,
    // so that the contact does no work it does not store or dissipate (a ball foot that
    // rolls freely; applying it at the contact point would add the unaccounted moment
    // (-r n) x F).
    foot.applyForceToBodyPoint(s, m.bodies.p_LF[leg], toSimTK(fc.force_W), m.body_forces);
  }
  m.matter.calcAccelerationIgnoringConstraints(s, m.mobility_forces, m.body_forces, m.udot,
                                               m.A_GB);
  // Semi-implicit (symplectic) Euler: speeds first, then positions with the new speeds.
  SimTK::Vector& u = s.updU();
  u += h * m.udot;
  SimTK::Vector& q = s.updQ();
  const Vec3 w(u[0], u[1], u[2]);
  const double angle = w.norm() * h;
  Quat Q(q[0], q[1], q[2], q[3]);
  if (angle > 0.0) Q = Quat(Eigen::AngleAxisd(angle, w.normalized())) * Q;  // w in World axes
  Q.normalize();
  q[0] = Q.w();
  q[1] = Q.x();
  q[2] = Q.y();
  q[3] = Q.z();
  for (int i = 0; i < 3; ++i) q[4 + i] += h * u[3 + i];
  for (int j = 0; j < kNumJoints; ++j) q[7 + j] += h * u[6 + j];
  time_ += h;
  s.updTime() = time_;
  m.system.realize(s, SimTK::Stage::Velocity);
}

RobotState SimbodyPlant::getState() const {
  const SimTK::State& s = impl_->state;
  const SimTK::Vector& q = s.getQ();
  const SimTK::Vector& u = s.getU();
  RobotState x;
  x.quat_WB = Quat(q[0], q[1], q[2], q[3]);
  x.p_WB = Vec3(q[4], q[5], q[6]);
  for (int j = 0; j < kNumJoints; ++j) x.q[j] = q[7 + j];
  for (int i = 0; i < kNumDofs; ++i) x.u[i] = u[i];
  return x;
}

bool SimbodyPlant::isFinite() const {
  const RobotState x = getState();
  return x.p_WB.allFinite() && x.q.allFinite() && x.u.allFinite() &&
         x.quat_WB.coeffs().allFinite();
}

double SimbodyPlant::calcMechanicalEnergy() const {
  const SimTK::State& s = impl_->state;
  impl_->system.realize(s, SimTK::Stage::Dynamics);
  return impl_->matter.calcKineticEnergy(s) + impl_->gravity.getPotentialEnergy(s);
}

double SimbodyPlant::calcContactEnergy() const {
  double e = 0.0;
  const SimTK::State& s = impl_->state;
  const ContactSettings& cs = settings_.contact;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const SimTK::MobilizedBody& foot =
        impl_->matter.getMobilizedBody(impl_->bodies.foot_bodies[leg]);
    const Vec3 c = toEigen(foot.findStationLocationInGround(s, impl_->bodies.p_LF[leg]));
    const double r = model_->description().legs[leg].foot_radius;
    const ContactPoint cp = findContactPoint(*terrain_, c, r);
    if (!cp.hit) continue;
    const Vec3& n = cp.normal;
    e += 0.5 * cs.stiffness * cp.penetration * cp.penetration;
    if (impl_->has_anchor[leg]) {
      Vec3 d = cp.p_ground - anchor_[leg];
      d -= n.dot(d) * n;
      e += 0.5 * cs.tangential_stiffness * d.squaredNorm();
    }
  }
  return e;
}

Vec6 SimbodyPlant::calcMomentum() const {
  const SimTK::SpatialVec hm = impl_->matter.calcSystemCentralMomentum(impl_->state);
  Vec6 out;
  out << toEigen(hm[1]), toEigen(hm[0]);  // [linear; angular about the CoM]
  return out;
}

Vec3 SimbodyPlant::calcCenterOfMass() const {
  return toEigen(impl_->matter.calcSystemMassCenterLocationInGround(impl_->state));
}

}  // namespace trotlab
