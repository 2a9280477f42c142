#include "models/model.hpp"

#include <atomic>
#include <cmath>

#include "core/error.hpp"
#include "models/multibody.hpp"

namespace trotlab {

namespace {

SimTK::Transform toTransform(const Eigen::Isometry3d& X) {
  const Mat3 R = X.linear();
  SimTK::Mat33 m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = R(r, c);
  return SimTK::Transform(SimTK::Rotation(m, true), toSimTK(Vec3(X.translation())));
}

SimTK::MassProperties toMassProperties(const MassProps& mp) {
  const Mat3 I = mp.inertiaAboutOrigin();
  const SimTK::Inertia inertia(SimTK::Vec3(I(0, 0), I(1, 1), I(2, 2)),
                               SimTK::Vec3(I(0, 1), I(0, 2), I(1, 2)));
  return SimTK::MassProperties(mp.mass, toSimTK(mp.com), inertia);
}

}  // namespace

RobotBodies addRobotBodies(const RobotDescription& desc, SimTK::SimbodyMatterSubsystem& matter) {
  RobotBodies b;
  b.trunk = SimTK::MobilizedBody::Free(matter.Ground(), SimTK::Transform(),
                                       SimTK::Body::Rigid(toMassProperties(desc.trunk)),
                                       SimTK::Transform());
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegDesc& ld = desc.legs[leg];
    SimTK::MobilizedBody parent = b.trunk;
    for (int k = 0; k < kJointsPerLeg; ++k) {
      const JointDesc& jd = ld.joints[k];
      // A Pin turns about the common z axis of its F and M frames: align z with the axis.
      const SimTK::Rotation R_JZ(SimTK::UnitVec3(toSimTK(jd.axis_J)), SimTK::ZAxis);
      const SimTK::Transform X_PF = toTransform(jd.X_PJ) * SimTK::Transform(R_JZ);
      const SimTK::Transform X_BM(R_JZ);
      SimTK::MobilizedBody::Pin pin(parent, X_PF, SimTK::Body::Rigid(toMassProperties(ld.bodies[k])),
                                    X_BM);
      b.links[3 * leg + k] = pin;
      parent = pin;
    }
    b.foot_bodies[leg] = parent.getMobilizedBodyIndex();
    b.p_LF[leg] = toSimTK(ld.p_LF);
  }
  return b;
}

void calcGravityBodyForces(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s,
                           double g, SimTK::Vector_<SimTK::SpatialVec>& F) {
  F.resize(matter.getNumBodies());
  F.setToZero();
  for (SimTK::MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
    const SimTK::MobilizedBody& mobod = matter.getMobilizedBody(b);
    const SimTK::MassProperties& mp = mobod.getBodyMassProperties(s);
    mobod.applyForceToBodyPoint(s, mp.getMassCenter(), SimTK::Vec3(0, 0, -g * mp.getMass()), F);
  }
}

void setSimbodyState(const RobotState& x, SimTK::State& state) {
  const Quat& qt = x.quat_WB;
  SimTK::Vector& q = state.updQ();
  // Free mobilizer q: quaternion (w, x, y, z), then position of the trunk origin.
  q[0] = qt.w();
  q[1] = qt.x();
  q[2] = qt.y();
  q[3] = qt.z();
  for (int i = 0; i < 3; ++i) q[4 + i] = x.p_WB[i];
  for (int j = 0; j < kNumJoints; ++j) q[7 + j] = x.q[j];
  SimTK::Vector& u = state.updU();
  for (int i = 0; i < kNumDofs; ++i) u[i] = x.u[i];
}

std::shared_ptr<const Model> Model::load(const std::string& name_or_path) {
  return std::make_shared<const Model>(loadRobotDescription(findRobotUrdf(name_or_path)));
}

Model::Model(RobotDescription desc) : desc_(std::move(desc)) {
  static std::atomic<std::uint64_t> next_id{1};
  instance_id_ = next_id++;
  for (int leg = 0; leg < kNumLegs; ++leg) legs_[leg] = LegKinematics(desc_.legs[leg]);
  total_mass_ = desc_.totalMass();

  if (!desc_.nominal_from_sidecar) {
    // No pose given: stand with each foot under its HFE joint at 75% of the leg's reach.
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const LegFrames f = legs_[leg].calcLegFrames(Vec3::Zero());
      const auto& o = f.o_B;
      const Vec3& p = f.p_BF;
      const double reach = (o[2] - o[1]).norm() + (p - o[2]).norm();
      const Vec3 target(o[1].x(), o[1].y(), o[1].z() - 0.75 * reach);
      const Vec3 mid = 0.5 * (legs_[leg].lower() + legs_[leg].upper());
      const IkResult ik = solveLegIk(legs_[leg], target, mid, mid);
      if (!ik.success) {
        throw InputError(desc_.urdf_path.string() + ": cannot find a standing pose for leg " +
                         std::string(kLegNames[leg]) +
                         " within its joint limits; give one in a sidecar '" +
                         desc_.urdf_path.stem().string() + ".yaml' (nominal_joint_angles)");
      }
      desc_.legs[leg].q_nominal = ik.q;
    }
  }
  double lowest = 0.0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    p_BF_nominal_[leg] = legs_[leg].calcFootPosition(desc_.legs[leg].q_nominal);
    lowest = std::min(lowest, p_BF_nominal_[leg].z() - desc_.legs[leg].foot_radius);
  }
  nominal_height_ = -lowest;

  impl_ = std::make_unique<Impl>(desc_);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    impl_->foot_index.push_back(impl_->bodies.foot_bodies[leg]);
    impl_->foot_station.push_back(impl_->bodies.p_LF[leg]);
  }
  const SimTK::State& s = impl_->system.getDefaultState();
  if (s.getNQ() != 7 + kNumJoints || s.getNU() != kNumDofs) {
    throw std::logic_error("unexpected Simbody coordinate count");
  }
  for (int j = 0; j < kNumJoints; ++j) {
    if (impl_->bodies.links[j].getFirstUIndex(s) != SimTK::UIndex(6 + j)) {
      throw std::logic_error("unexpected Simbody speed order");
    }
  }
}

Model::~Model() = default;

double Model::getLegsMass() const {
  double m = 0.0;
  for (int leg = 0; leg < kNumLegs; ++leg) m += getLegMass(leg);
  return m;
}

Vec12 Model::getNominalJointAngles() const {
  Vec12 q;
  for (int leg = 0; leg < kNumLegs; ++leg) q.segment<3>(3 * leg) = desc_.legs[leg].q_nominal;
  return q;
}

double Model::getHalfTrunkLength() const {
  const double front = 0.5 * (legs_[LF].getHipPosition().x() + legs_[RF].getHipPosition().x());
  const double hind = 0.5 * (legs_[LH].getHipPosition().x() + legs_[RH].getHipPosition().x());
  return 0.5 * (front - hind);
}

std::vector<std::string> Model::jointLabels() const {
  std::vector<std::string> v;
  for (int j = 0; j < kNumJoints; ++j) v.push_back(desc_.jointLabel(j));
  return v;
}

std::vector<std::string> Model::urdfJointNames() const {
  std::vector<std::string> v;
  for (const auto& leg : desc_.legs)
    for (const auto& j : leg.joints) v.push_back(j.name);
  return v;
}

namespace {
template <class F>
Vec12 perJoint(const RobotDescription& d, F f) {
  Vec12 v;
  for (int j = 0; j < kNumJoints; ++j) v[j] = f(d.legs[j / 3].joints[j % 3]);
  return v;
}
}  // namespace

Vec12 Model::getJointLowerLimits() const {
  return perJoint(desc_, [](const JointDesc& j) { return j.lower; });
}
Vec12 Model::getJointUpperLimits() const {
  return perJoint(desc_, [](const JointDesc& j) { return j.upper; });
}
Vec12 Model::getJointEffortLimits() const {
  return perJoint(desc_, [](const JointDesc& j) { return j.effort; });
}

// ---------------------------------------------------------------------------------------
// Data and the algorithms.

Data::Data(const Model& model) : impl(std::make_unique<Impl>()) {
  impl->state = model.impl().system.getDefaultState();
  p_WF.fill(Vec3::Zero());
}

Data::~Data() = default;

const SimTK::State& realizeSimbodyState(const Model& model, const Data& data) {
  SimTK::State& s = data.impl->state;  // a cache of the state set: realising changes no value
  model.impl().system.realize(s, SimTK::Stage::Velocity);
  return s;
}

void calcFootKinematics(const Model& model, Data& data) {
  // Analytic, from the leg kinematics and the trunk motion (checked against Simbody's
  // station Jacobian and bias in the tests): with r = R_WB p_BF(q),
  //   v_WF = v_WB + w x r + R_WB J q_dot,
  //   a_WF = [J_c udot] + w x (w x r) + 2 w x (R_WB J q_dot) + R_WB Jdot q_dot.
  const Mat3& R = data.bodies[0].R_WL;
  const Vec3 w = data.x.u.head<3>();
  data.J_c.setZero();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegKinematics& kin = model.legKinematics(leg);
    const Vec3 q_leg = data.x.q.segment<3>(3 * leg);
    const Vec3 qd_leg = data.x.u.segment<3>(kNumBaseDofs + 3 * leg);
    const LegFrames frames = kin.calcLegFrames(q_leg);
    const Vec3& p_BF = frames.p_BF;
    const Mat3 J = kin.calcFootJacobian(frames);
    const Vec3 r = R * p_BF;
    data.p_WF[leg] = data.p_WB + r;
    auto rows = data.J_c.middleRows<3>(3 * leg);
    rows.block<3, 3>(0, 0) << 0.0, r.z(), -r.y(), -r.z(), 0.0, r.x(), r.y(), -r.x(), 0.0;  // -[r]x
    rows.block<3, 3>(0, 3).setIdentity();
    rows.block<3, 3>(0, 6 + 3 * leg) = R * J;
    const Vec3 v_rel = R * (J * qd_leg);
    data.Jdot_u.segment<3>(3 * leg) = w.cross(w.cross(r)) + 2.0 * w.cross(v_rel) +
                                      R * kin.calcFootBiasAcceleration(frames, qd_leg);
  }
}

void calcDynamics(const Model& model, Data& data) {
  calcMassMatrix(model, data);
  calcBiasForces(model, data);
  calcFootKinematics(model, data);
}

Wrench calcLegInertiaWrench(const Model&, const Data& data, const Vec12& qdd) {
  // (5.26) w_l = M_ua qdd_d; M's base rows are [moment about the trunk origin B; force].
  const Vec6 w_B = M_ua(data) * qdd;
  Wrench w;
  w.force = w_B.tail<3>();
  w.moment = w_B.head<3>() - (data.p_WC - data.p_WB).cross(w.force);
  return w;
}

double calcKineticEnergy(const Model& model, const Data& data) {
  return model.impl().matter.calcKineticEnergy(realizeSimbodyState(model, data));
}

int findBodyHandleCount(const Model& model) {
  const RobotBodies& b = model.impl().bodies;
  int n = b.trunk.getImplHandleCount();
  for (const auto& link : b.links) n += link.getImplHandleCount();
  return n;
}

std::vector<BodyKinematics> calcBodyKinematics(const Model& model, const Data& data) {
  const RobotDescription& desc = model.description();
  std::vector<BodyKinematics> out;
  out.reserve(kNumBodies);
  for (int i = 0; i < kNumBodies; ++i) {
    const BodyState& b = data.bodies[i];
    BodyKinematics k;
    k.name = i == 0 ? desc.trunk_link : desc.legs[(i - 1) / 3].links[(i - 1) % 3];
    k.mass = b.mass;
    k.p_WBcm = b.p_WLcm;
    k.v_WBcm = b.v_WLcm;
    k.w_WB = b.w_WL;
    k.I_Bcm_W = b.I_Lcm_W;
    out.push_back(k);
  }
  return out;
}

Vec18 calcForwardDynamics(const Model& model, Data& data, const Vec12& tau, bool gravity) {
  const Model::Impl& mi = model.impl();
  SimTK::State& s = data.impl->state;
  mi.system.realize(s, SimTK::Stage::Dynamics);  // required by calcAcceleration...
  SimTK::Vector f(kNumDofs, 0.0);
  for (int j = 0; j < kNumJoints; ++j) f[6 + j] = tau[j];
  SimTK::Vector_<SimTK::SpatialVec> body_forces;
  calcGravityBodyForces(mi.matter, s, gravity ? kGravity : 0.0, body_forces);
  SimTK::Vector udot;
  SimTK::Vector_<SimTK::SpatialVec> A_GB;
  mi.matter.calcAccelerationIgnoringConstraints(s, f, body_forces, udot, A_GB);
  Vec18 out;
  for (int i = 0; i < kNumDofs; ++i) out[i] = udot[i];
  return out;
}

}  // namespace trotlab
