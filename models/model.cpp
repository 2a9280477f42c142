#include "models/model.hpp"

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
  for (int leg = 0; leg < kNumLegs; ++leg) legs_[leg] = LegKinematics(desc_.legs[leg]);
  total_mass_ = desc_.totalMass();

  if (!desc_.nominal_from_sidecar) {
    // No pose given: stand with each foot under its HFE joint at 75% of the leg's reach.
    for (int leg = 0; leg < kNumLegs; ++leg) {
      std::array<Vec3, 3> o, a;
      Vec3 p;
      legs_[leg].calcJointFrames(Vec3::Zero(), o, a, p);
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
  impl->zero_u = SimTK::Vector(kNumDofs, 0.0);
  impl->zero_forces_u = SimTK::Vector(kNumDofs, 0.0);
  p_WF.fill(Vec3::Zero());
}

Data::~Data() = default;

void setState(const Model& model, Data& data, const RobotState& x) {
  require(x.p_WB.allFinite() && x.q.allFinite() && x.u.allFinite() &&
              x.quat_WB.coeffs().allFinite(),
          "state has a non-finite value");
  const double n = x.quat_WB.norm();
  require(std::abs(n - 1.0) <= 1e-6,
          "base quaternion has norm " + fmt(n) + " (must be unit within 1e-6)");
  const Model::Impl& mi = model.impl();
  setSimbodyState(x, data.impl->state);
  mi.system.realize(data.impl->state, SimTK::Stage::Velocity);
  data.p_WC = toEigen(mi.matter.calcSystemMassCenterLocationInGround(data.impl->state));
  data.v_WC = toEigen(mi.matter.calcSystemMassCenterVelocityInGround(data.impl->state));
  data.p_WB = x.p_WB;
}

void calcMassMatrix(const Model& model, Data& data) {
  model.impl().matter.calcM(data.impl->state, data.impl->M);
  const SimTK::Matrix& M = data.impl->M;
  for (int c = 0; c < kNumDofs; ++c)
    for (int r = 0; r < kNumDofs; ++r) data.M(r, c) = M(r, c);
}

void calcBiasForces(const Model& model, Data& data) {
  const Model::Impl& mi = model.impl();
  const SimTK::State& s = data.impl->state;
  // Inverse dynamics at udot = 0 with gravity as the only applied force: M*0 + h - 0.
  calcGravityBodyForces(mi.matter, s, kGravity, data.impl->gravity_forces);
  mi.matter.calcResidualForceIgnoringConstraints(s, data.impl->zero_forces_u,
                                                 data.impl->gravity_forces, data.impl->zero_u,
                                                 data.impl->residual);
  for (int i = 0; i < kNumDofs; ++i) data.h[i] = data.impl->residual[i];
}

void calcFootKinematics(const Model& model, Data& data) {
  // Analytic, from the leg kinematics and the trunk motion (checked against Simbody's
  // station Jacobian and bias in the tests): with r = R_WB p_BF(q),
  //   v_WF = v_WB + w x r + R_WB J q_dot,
  //   a_WF = [J_c udot] + w x (w x r) + 2 w x (R_WB J q_dot) + R_WB Jdot q_dot.
  const SimTK::State& s = data.impl->state;
  const SimTK::Vector& q = s.getQ();
  const SimTK::Vector& u = s.getU();
  const Mat3 R = Quat(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  const Vec3 w(u[0], u[1], u[2]);
  data.J_c.setZero();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegKinematics& kin = model.legKinematics(leg);
    const Vec3 q_leg(q[7 + 3 * leg], q[8 + 3 * leg], q[9 + 3 * leg]);
    const Vec3 qd_leg(u[6 + 3 * leg], u[7 + 3 * leg], u[8 + 3 * leg]);
    std::array<Vec3, 3> o, a;
    Vec3 p_BF;
    kin.calcJointFrames(q_leg, o, a, p_BF);
    Mat3 J;
    for (int k = 0; k < 3; ++k) J.col(k) = a[k].cross(p_BF - o[k]);
    const Vec3 r = R * p_BF;
    data.p_WF[leg] = data.p_WB + r;
    auto rows = data.J_c.middleRows<3>(3 * leg);
    rows.block<3, 3>(0, 0) << 0.0, r.z(), -r.y(), -r.z(), 0.0, r.x(), r.y(), -r.x(), 0.0;  // -[r]x
    rows.block<3, 3>(0, 3).setIdentity();
    rows.block<3, 3>(0, 6 + 3 * leg) = R * J;
    const Vec3 v_rel = R * (J * qd_leg);
    data.Jdot_u.segment<3>(3 * leg) = w.cross(w.cross(r)) + 2.0 * w.cross(v_rel) +
                                      R * kin.calcFootBiasAcceleration(q_leg, qd_leg);
  }
}

void calcDynamics(const Model& model, Data& data) {
  calcMassMatrix(model, data);
  calcBiasForces(model, data);
  calcFootKinematics(model, data);
}

Wrench calcLegInertiaWrench(const Model&, const Data& data, const Vec12& qdd) {
  // (5.26) w_l = M_ua qdd_d; Simbody's base rows are [moment about B origin; force].
  const Vec6 w_B = M_ua(data) * qdd;
  Wrench w;
  w.force = w_B.tail<3>();
  w.moment = w_B.head<3>() - (data.p_WC - data.p_WB).cross(w.force);
  return w;
}

double calcKineticEnergy(const Model& model, const Data& data) {
  return model.impl().matter.calcKineticEnergy(data.impl->state);
}

int findBodyHandleCount(const Model& model) {
  const RobotBodies& b = model.impl().bodies;
  int n = b.trunk.getImplHandleCount();
  for (const auto& link : b.links) n += link.getImplHandleCount();
  return n;
}

std::vector<BodyKinematics> calcBodyKinematics(const Model& model, const Data& data) {
  const Model::Impl& mi = model.impl();
  const SimTK::State& s = data.impl->state;
  std::vector<BodyKinematics> out;
  // Pointers, not copies: MobilizedBody handles are reference-counted without atomics and
  // belong to the Model that every worker thread shares.
  std::vector<const SimTK::MobilizedBody*> mobods{&mi.bodies.trunk};
  std::vector<std::string> names{model.description().trunk_link};
  for (int j = 0; j < kNumJoints; ++j) {
    mobods.push_back(&mi.bodies.links[j]);
    names.push_back(model.description().legs[j / 3].links[j % 3]);
  }
  for (std::size_t i = 0; i < mobods.size(); ++i) {
    const SimTK::MobilizedBody& b = *mobods[i];
    const SimTK::MassProperties& mp = b.getBodyMassProperties(s);
    BodyKinematics k;
    k.name = names[i];
    k.mass = mp.getMass();
    const SimTK::Vec3 com_B = mp.getMassCenter();
    k.p_WBcm = toEigen(b.findStationLocationInGround(s, com_B));
    k.v_WBcm = toEigen(b.findStationVelocityInGround(s, com_B));
    k.w_WB = toEigen(b.getBodyAngularVelocity(s));
    const SimTK::Mat33 I_B = mp.calcCentralInertia().toMat33();
    const SimTK::Mat33 R = b.getBodyRotation(s).asMat33();
    const SimTK::Mat33 I_W = R * I_B * ~R;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) k.I_Bcm_W(r, c) = I_W(r, c);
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
