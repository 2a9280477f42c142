#include "models/robot_description.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "core/data_path.hpp"
#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/parse.hpp"



namespace trotlab {

namespace fs = std::filesystem;

Mat3 MassProps::inertiaAboutOrigin() const {
  return inertia_com + mass * (com.squaredNorm() * Mat3::Identity() - com * com.transpose());
}

MassProps MassProps::combinedWith(const MassProps& other, const Eigen::Isometry3d& X_AB) const {
  MassProps out;
  out.mass = mass + other.mass;
  if (out.mass <= 0.0) return out;
  const Vec3 c_other = X_AB * other.com;
  out.com = (mass * com + other.mass * c_other) / out.mass;
  const Mat3 R = X_AB.linear();
  auto shift = [](const Mat3& I, double m, const Vec3& d) {
    return I + m * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
  };
  out.inertia_com = shift(inertia_com, mass, com - out.com) +
                    shift(R * other.inertia_com * R.transpose(), other.mass, c_other - out.com);
  return out;
}

double RobotDescription::totalMass() const {
  double m = trunk.mass;
  for (int i = 0; i < kNumLegs; ++i) m += legMass(i);
  return m;
}

double RobotDescription::legMass(int leg) const {
  double m = 0.0;
  for (const auto& b : legs[leg].bodies) m += b.mass;
  return m;
}

std::string RobotDescription::jointLabel(int joint) const {
  return std::string(kLegNames[joint / 3]) + "_" + std::string(kJointNames[joint % 3]);
}

std::vector<std::string> shippedRobotNames() { return {"hyq", "hyqreal"}; }

fs::path findRobotUrdf(const std::string& name_or_path) {
  for (const auto& n : shippedRobotNames()) {
    if (name_or_path == n) return findDataPath("models/" + n + ".urdf");
  }
  const fs::path p(name_or_path);
  if (p.extension() == ".urdf" || name_or_path.find('/') != std::string::npos) return p;
  std::string names;
  for (const auto& n : shippedRobotNames()) names += (names.empty() ? "" : ", ") + n;
  throw InputError("--robot: unknown robot '" + name_or_path + "' (allowed: " + names +
                   ", or a path to a .urdf file)");
}

namespace {

Eigen::Isometry3d toIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  X.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  return X;
}

// Physical bounds of a robot description, far beyond any legged robot.
constexpr double kMaxRobotMass = 1e5;        // [kg]
constexpr double kMaxLinkInertia = 1e6;      // [kg m^2]
constexpr double kMinLinkMassShare = 1e-6;   // [-] of the total mass, per moving leg link
constexpr double kMaxLength = 100.0;         // [m, rad] origins and collision sizes
constexpr double kMaxAxis = 1e6;             // [-] joint axes (normalised after)
constexpr double kMaxUrdfNumber = 1e9;       // limits, efforts, masses (checked again), ...

/// Collects the URDF parser's error messages (it has no other way of saying why).
struct ParserMessages : console_bridge::OutputHandler {
  std::string first;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first.empty()) first = text;
  }
};

/// Numeric attributes must be numbers: the parser would read "abc" as 0 (a mass of 0 kg)
/// or reject the file without saying where.
void checkUrdfNumbers(const std::string& text, const std::string& where) {
  static const std::set<std::string> numeric_tags{"mass",     "origin", "inertia", "limit",
                                                   "axis",     "sphere", "box",     "cylinder",
                                                   "dynamics", "safety_controller"};
  const std::size_t n = text.size();
  int line = 1;
  std::size_t counted = 0;  // text[0, counted) has been scanned for line breaks
  for (std::size_t i = text.find('<'); i != std::string::npos && i < n; i = text.find('<', i + 1)) {
    std::size_t j = i + 1;
    while (j < n && std::isspace(static_cast<unsigned char>(text[j]))) ++j;
    std::size_t k = j;
    while (k < n && (std::isalnum(static_cast<unsigned char>(text[k])) || text[k] == '_')) ++k;
    const std::string tag = text.substr(j, k - j);
    if (!numeric_tags.count(tag)) continue;
    line += static_cast<int>(std::count(text.begin() + counted, text.begin() + i, '\n'));
    counted = i;
    // Attributes name="value" up to the closing '>'.
    while (k < n && text[k] != '>') {
      while (k < n && (std::isspace(static_cast<unsigned char>(text[k])) || text[k] == '/')) ++k;
      std::size_t name_end = k;
      while (name_end < n && (std::isalnum(static_cast<unsigned char>(text[name_end])) ||
                              text[name_end] == '_'))
        ++name_end;
      if (name_end == k) break;
      const std::string name = text.substr(k, name_end - k);
      std::size_t q = name_end;
      while (q < n && std::isspace(static_cast<unsigned char>(text[q]))) ++q;
      if (q >= n || text[q] != '=') break;
      ++q;
      while (q < n && std::isspace(static_cast<unsigned char>(text[q]))) ++q;
      if (q >= n || (text[q] != '"' && text[q] != '\'')) break;
      const std::size_t close = text.find(text[q], q + 1);
      if (close == std::string::npos) break;  // the XML parser reports it
      const std::string value = text.substr(q + 1, close - q - 1);
      k = close + 1;
      if (name == "name" || name == "filename") continue;
      const std::string what = where + ": line " + std::to_string(line) + ": <" + tag + " " + name + ">";
      // Bounds far beyond any legged robot, so that nothing computed from them overflows.
      const double bound = (tag == "origin" || tag == "sphere" || tag == "box" || tag == "cylinder")
                               ? kMaxLength
                               : (tag == "axis" ? kMaxAxis : kMaxUrdfNumber);
      std::istringstream words(value);
      std::string w;
      int count = 0;
      while (words >> w) {
        ++count;
        double x = 0.0;
        try {
          x = parseDouble(what, w);
        } catch (const InputError& err) {
          throw InputError(std::string(err.what()) + " (URDF numbers must be finite)");
        }
        if (std::abs(x) > bound) {
          throw InputError(what + " = " + w + " is outside the allowed range [-" + fmt(bound) +
                           ", " + fmt(bound) + "]");
        }
      }
      if (count == 0) throw InputError(what + " is empty (a number is needed)");
    }
  }
}

MassProps massPropsOf(const urdf::Link& link, const std::string& where) {
  MassProps mp;
  if (!link.inertial) return mp;
  const auto& in = *link.inertial;
  if (!(in.mass >= 0.0) || !std::isfinite(in.mass) || in.mass > kMaxRobotMass) {
    throw InputError(where + ": link '" + link.name + "' has mass " + fmt(in.mass) +
                     " kg (allowed: [0, " + fmt(kMaxRobotMass) + "])");
  }
  const Eigen::Isometry3d X = toIsometry(in.origin);
  Mat3 I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!I.allFinite() || I.cwiseAbs().maxCoeff() > kMaxLinkInertia) {
    throw InputError(where + ": link '" + link.name + "' has an inertia outside [-" +
                     fmt(kMaxLinkInertia) + ", " + fmt(kMaxLinkInertia) + "] kg m^2");
  }
  // Physicality is checked on the merged body (checkPhysical): a placeholder inertia on a
  // massless link (a KDL dummy root, a sensor frame) is not a body of its own.
  mp.mass = in.mass;
  mp.com = X.translation();
  mp.inertia_com = X.linear() * I * X.linear().transpose();
  return mp;
}

struct Merged {
  MassProps props;
  std::vector<std::string> links;  // the link and the links fixed to it
  std::vector<Vec3> link_origins;   // their frame origins in the body frame
  std::vector<std::pair<Vec3, double>> spheres;  // centre in the body frame, radius
  std::vector<std::string> sphere_links;           // the link each sphere belongs to
  std::vector<BoxShape> visual_boxes, collision_boxes;  // in the body frame
  std::vector<urdf::JointConstSharedPtr> moving_children;
  std::vector<Eigen::Isometry3d> X_BP;  // pose of each moving child's parent link in body
};

// Collects a mobile body: `link` and everything attached to it through fixed joints.
void mergeFixed(const urdf::LinkConstSharedPtr& link, const Eigen::Isometry3d& X_BL, Merged& m,
                const std::string& where) {
  m.props = m.props.combinedWith(massPropsOf(*link, where), X_BL);
  m.links.push_back(link->name);
  m.link_origins.push_back(X_BL.translation());
  for (const auto& c : link->collision_array) {
    if (!c || !c->geometry) continue;
    if (c->geometry->type == urdf::Geometry::SPHERE) {
      const auto* s = static_cast<const urdf::Sphere*>(c->geometry.get());
      m.spheres.emplace_back(X_BL * toIsometry(c->origin).translation(), s->radius);
      m.sphere_links.push_back(link->name);
    }
  }
  // Box primitives, for drawing (the replay); sizes checked like every length.
  auto addBox = [&](const urdf::GeometrySharedPtr& g, const urdf::Pose& origin,
                    std::vector<BoxShape>& boxes) {
    if (!g || g->type != urdf::Geometry::BOX) return;
    const auto* b = static_cast<const urdf::Box*>(g.get());
    const Vec3 size(b->dim.x, b->dim.y, b->dim.z);
    if (!size.allFinite() || size.minCoeff() <= 0.0 || size.maxCoeff() > kMaxLength) {
      throw InputError(where + ": link '" + link->name + "' has a box of size " + fmt(size.x()) +
                       " x " + fmt(size.y()) + " x " + fmt(size.z()) + " (each side in (0, " +
                       fmt(kMaxLength) + "] m)");
    }
    boxes.push_back({X_BL * toIsometry(origin), size});
  };
  for (const auto& v : link->visual_array)
    if (v) addBox(v->geometry, v->origin, m.visual_boxes);
  for (const auto& c : link->collision_array)
    if (c) addBox(c->geometry, c->origin, m.collision_boxes);
  for (const auto& j : link->child_joints) {
    const auto child = [&]() -> urdf::LinkConstSharedPtr {
      for (const auto& cl : link->child_links)
        if (cl->name == j->child_link_name) return cl;
      return nullptr;
    }();
    if (!child) continue;
    if (j->type == urdf::Joint::FIXED) {
      mergeFixed(child, X_BL * toIsometry(j->parent_to_joint_origin_transform), m, where);
    } else {
      m.moving_children.push_back(j);
      m.X_BP.push_back(X_BL);
    }
  }
}

// A mobile body's mass properties (its links merged): principal moments >= 0 and satisfying
// the triangle inequality, to a tolerance relative to the body's own largest moment (a
// placeholder 1e-6 on a folded-in massless link is rounding next to a real body).
void checkPhysical(const Merged& m, const std::string& where) {
  const Eigen::SelfAdjointEigenSolver<Mat3> es(m.props.inertia_com);
  const Vec3 ev = es.eigenvalues();
  const double tol = 1e-6 * ev.cwiseAbs().maxCoeff() + 1e-12;
  if (ev.minCoeff() < -tol || ev[0] + ev[1] < ev[2] - tol) {
    std::string names;
    for (const auto& n : m.links) names += (names.empty() ? "" : ", ") + n;
    throw InputError(where + ": the body of link '" + m.links.front() + "' (links " + names +
                     ") has an inertia that is not physical: principal moments " +
                     fmt(ev[0]) + ", " + fmt(ev[1]) + ", " + fmt(ev[2]) +
                     " kg m^2 (allowed: >= 0 and each at most the sum of the other two)");
  }
}

/// The sidecar YAML next to a URDF (same name, .yaml): nominal_joint_angles per leg, and for
/// URDFs whose feet are not sphere collisions the foot link (by name suffix) and radius.
struct Sidecar {
  std::string where;
  YAML::Node poses;            // nominal_joint_angles (if has_poses)
  bool has_poses = false;
  std::string foot_link_suffix;
  double foot_radius = 0.0;    // [m] 0: not given
};

constexpr double kDefaultFootRadius = 0.02;  // [m] a foot without a sphere or a sidecar radius

// The foot of a lower leg (its merged body): in this order, the one sphere collision on the
// lower leg or on a link fixed to it; the fixed link whose name ends in the sidecar's
// foot_link_suffix; the far end of the lower leg, i.e. the fixed link farthest from the knee,
// or (no fixed link) twice the lower leg's CoM from the knee, as for a uniform rod. The radius
// is the sphere's, else the sidecar's foot_radius, else kDefaultFootRadius. leg.foot_source
// says which.
void findFoot(const Merged& body, const std::string& lower_leg, const Sidecar& sc,
              const std::string& where, LegDesc& leg) {
  if (body.spheres.size() > 1) {
    throw InputError(where + ": the lower leg '" + lower_leg + "' and its fixed links have " +
                     std::to_string(body.spheres.size()) +
                     " sphere collisions; the foot must be exactly one");
  }
  if (body.spheres.size() == 1) {
    leg.p_LF = body.spheres[0].first;
    leg.foot_radius = body.spheres[0].second;
    leg.foot_link = body.sphere_links[0];
    leg.foot_source = "sphere collision";
    if (!(leg.foot_radius > 0.0)) {
      throw InputError(where + ": foot sphere of '" + lower_leg + "' has radius " +
                       fmt(leg.foot_radius));
    }
    return;
  }
  const double radius = sc.foot_radius > 0.0 ? sc.foot_radius : kDefaultFootRadius;
  const std::string radius_source =
      sc.foot_radius > 0.0 ? "sidecar foot_radius" : "default radius " + fmt(kDefaultFootRadius) + " m";
  if (!sc.foot_link_suffix.empty()) {
    const std::string& suf = sc.foot_link_suffix;
    for (std::size_t i = 1; i < body.links.size(); ++i) {
      const std::string& n = body.links[i];
      if (n.size() >= suf.size() && n.compare(n.size() - suf.size(), suf.size(), suf) == 0) {
        leg.p_LF = body.link_origins[i];
        leg.foot_radius = radius;
        leg.foot_link = n;
        leg.foot_source = "sidecar foot_link_suffix '" + suf + "', " + radius_source;
        return;
      }
    }
    throw InputError(sc.where + ": foot_link_suffix '" + suf + "': no link fixed to the lower "
                     "leg '" + lower_leg + "' ends with it");
  }
  std::size_t far = 0;
  for (std::size_t i = 1; i < body.links.size(); ++i) {
    if (body.link_origins[i].norm() > (far ? body.link_origins[far].norm() : 0.0)) far = i;
  }
  if (far && body.link_origins[far].norm() > 1e-3) {
    leg.p_LF = body.link_origins[far];
    leg.foot_link = body.links[far];
    leg.foot_source = "far end of the lower leg (fixed link " + body.links[far] + "), " + radius_source;
  } else if (body.props.mass > 0.0 && body.props.com.norm() > 1e-3) {
    leg.p_LF = 2.0 * body.props.com;
    leg.foot_link = lower_leg;
    leg.foot_source = "far end of the lower leg (twice its CoM from the knee), " + radius_source;
  } else {
    throw InputError(where + ": cannot find the foot of the lower leg '" + lower_leg +
                     "': no sphere collision, no fixed child link and no CoM away from the knee "
                     "(give it a sphere collision, or foot_link_suffix and foot_radius in the "
                     "sidecar YAML)");
  }
  leg.foot_radius = radius;
}

std::string jointTypeName(int t) {
  switch (t) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

urdf::LinkConstSharedPtr childLink(const urdf::ModelInterface& model, const urdf::Joint& j) {
  return model.getLink(j.child_link_name);
}

JointDesc jointDesc(const urdf::Joint& j, const Eigen::Isometry3d& X_BP, const std::string& where) {
  const bool continuous = j.type == urdf::Joint::CONTINUOUS;
  if (j.type != urdf::Joint::REVOLUTE && !continuous) {
    throw InputError(where + ": joint '" + j.name + "' is " + jointTypeName(j.type) +
                     "; a leg joint must be revolute or continuous");
  }
  if (!j.limits) {
    throw InputError(where + ": " + jointTypeName(j.type) + " joint '" + j.name +
                     "' has no <limit> (effort and velocity are needed)");
  }
  JointDesc d;
  d.name = j.name;
  d.X_PJ = X_BP * toIsometry(j.parent_to_joint_origin_transform);
  Vec3 a(j.axis.x, j.axis.y, j.axis.z);
  if (!(a.norm() > 1e-9)) throw InputError(where + ": joint '" + j.name + "' has a zero axis");
  d.axis_J = a.normalized();
  // A continuous joint has no position limits: one turn either way bounds the inverse
  // kinematics.
  d.lower = continuous ? -2.0 * M_PI : j.limits->lower;
  d.upper = continuous ? 2.0 * M_PI : j.limits->upper;
  d.effort = j.limits->effort;
  d.velocity = j.limits->velocity;
  if (!(d.lower < d.upper)) {
    throw InputError(where + ": joint '" + j.name + "' has limits [" + fmt(d.lower) + ", " +
                     fmt(d.upper) + "] (lower must be < upper)");
  }
  if (!(d.effort > 0.0) || !(d.velocity > 0.0)) {
    throw InputError(where + ": joint '" + j.name + "' needs effort > 0 and velocity > 0 (got " +
                     fmt(d.effort) + ", " + fmt(d.velocity) + ")");
  }
  return d;
}

Sidecar readSidecar(const fs::path& urdf_path) {
  fs::path yaml = urdf_path;
  yaml.replace_extension(".yaml");
  Sidecar sc;
  if (!fs::exists(yaml)) return sc;
  sc.where = yaml.string();
  const std::string& where = sc.where;
  const YAML::Node root = loadYamlFile(yaml, "robot sidecar");
  const char* allowed = "nominal_joint_angles, foot_link_suffix, foot_radius";
  if (!root.IsMap()) throw InputError(where + ": expected a map with the keys " + allowed);
  for (const auto& kv : root) {
    const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : "?";
    if (k != "nominal_joint_angles" && k != "foot_link_suffix" && k != "foot_radius") {
      throw InputError(where + ": unknown key '" + k + "' (allowed: " + allowed + ")");
    }
  }
  if (const YAML::Node poses = root["nominal_joint_angles"]) {
    sc.poses = poses;
    sc.has_poses = true;
  }
  if (sc.has_poses && !sc.poses.IsMap()) {
    throw InputError(where + ": nominal_joint_angles must be a map LF, RF, LH, RH -> 3 angles");
  }
  if (const YAML::Node n = root["foot_link_suffix"]) {
    if (!n.IsScalar() || n.Scalar().empty()) {
      throw InputError(where + ": foot_link_suffix must be a non-empty name suffix, e.g. _foot");
    }
    sc.foot_link_suffix = n.Scalar();
  }
  if (const YAML::Node n = root["foot_radius"]) {
    try {
      sc.foot_radius = n.as<double>();
    } catch (const YAML::Exception&) {
      throw InputError(where + ": foot_radius must be a number [m]");
    }
    if (!(sc.foot_radius > 0.0 && sc.foot_radius <= 0.2)) {
      throw InputError(where + ": foot_radius = " + fmt(sc.foot_radius) +
                       " m is outside (0, 0.2] m");
    }
  }
  return sc;
}

void applyNominalPoses(const Sidecar& sc, RobotDescription& desc) {
  if (!sc.has_poses) return;
  const std::string& where = sc.where;
  const YAML::Node& poses = sc.poses;
  for (const auto& kv : poses) {
    const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : "?";
    if (k != "LF" && k != "RF" && k != "LH" && k != "RH") {
      throw InputError(where + ": nominal_joint_angles: unknown leg '" + k + "' (LF, RF, LH, RH)");
    }
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const YAML::Node n = poses[std::string(kLegNames[leg])];
    if (!n || !n.IsSequence() || n.size() != 3) {
      throw InputError(where + ": nominal_joint_angles." + std::string(kLegNames[leg]) +
                       " must be a list of 3 angles [rad] (HAA, HFE, KFE)");
    }
    for (int j = 0; j < 3; ++j) {
      double v = 0.0;
      try {
        v = n[j].as<double>();
      } catch (const YAML::Exception&) {
        throw InputError(where + ": nominal_joint_angles." + std::string(kLegNames[leg]) +
                         " holds a non-number");
      }
      const JointDesc& jd = desc.legs[leg].joints[j];
      if (!(v >= jd.lower && v <= jd.upper)) {
        throw InputError(where + ": nominal angle " + fmt(v) + " of " + jd.name +
                         " is outside its limits [" + fmt(jd.lower) + ", " + fmt(jd.upper) + "]");
      }
      desc.legs[leg].q_nominal[j] = v;
    }
  }
  desc.nominal_from_sidecar = true;
}

}  // namespace

RobotDescription loadRobotDescription(const fs::path& urdf_path) {
  const std::string where = urdf_path.string();
  const std::string text = readInputFile(urdf_path, "URDF", kMaxUrdfBytes);
  checkXmlNesting(text, where);  // the XML parser recurses per level
  checkUrdfNumbers(text, where);
  urdf::ModelInterfaceSharedPtr model;
  {
    // The parser says why it rejects a file only through console_bridge: catch that.
    static std::mutex parser_mutex;
    std::lock_guard<std::mutex> lock(parser_mutex);
    ParserMessages messages;
    console_bridge::useOutputHandler(&messages);
    console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_ERROR);
    model = urdf::parseURDF(text);
    console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
    console_bridge::restorePreviousOutputHandler();
    if (!model) {
      throw InputError(where + ": not a valid URDF" +
                       (messages.first.empty() ? std::string(" (the URDF parser rejected it)")
                                               : ": " + messages.first));
    }
  }
  const urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root) throw InputError(where + ": URDF has no root link");

  const Sidecar sidecar = readSidecar(urdf_path);
  RobotDescription desc;
  desc.name = model->getName();
  desc.urdf_path = urdf_path;
  desc.trunk_link = root->name;
  Merged trunk;
  mergeFixed(root, Eigen::Isometry3d::Identity(), trunk, where);
  checkPhysical(trunk, where);
  desc.trunk = trunk.props;
  desc.trunk_links = trunk.links;
  desc.trunk_boxes = trunk.visual_boxes.empty() ? trunk.collision_boxes : trunk.visual_boxes;
  const std::string not_quadruped =
      ": not a 4-leg x 3-joint quadruped: ";
  if (trunk.moving_children.size() != kNumLegs) {
    throw InputError(where + not_quadruped + "the trunk '" + root->name + "' has " +
                     std::to_string(trunk.moving_children.size()) +
                     " moving child joints (need exactly 4 hip joints)");
  }
  if (!(desc.trunk.mass > 0.0)) {
    throw InputError(where + ": the trunk '" + root->name +
                     "' has no mass (give it an <inertial> with <mass value> > 0 kg)");
  }

  std::array<bool, kNumLegs> seen{};
  for (std::size_t c = 0; c < trunk.moving_children.size(); ++c) {
    LegDesc leg;
    urdf::JointConstSharedPtr joint = trunk.moving_children[c];
    Eigen::Isometry3d X_BP = trunk.X_BP[c];
    for (int k = 0; k < kJointsPerLeg; ++k) {
      leg.joints[k] = jointDesc(*joint, X_BP, where);
      const auto child = childLink(*model, *joint);
      Merged body;
      mergeFixed(child, Eigen::Isometry3d::Identity(), body, where);
      checkPhysical(body, where);
      leg.links[k] = child->name;
      leg.folded[k].assign(body.links.begin() + 1, body.links.end());
      leg.bodies[k] = body.props;
      if (k < kJointsPerLeg - 1) {
        if (body.moving_children.size() != 1) {
          throw InputError(where + not_quadruped + "link '" + child->name + "' has " +
                           std::to_string(body.moving_children.size()) +
                           " moving child joints (a leg is a chain of exactly 3 joints)");
        }
        joint = body.moving_children[0];
        X_BP = body.X_BP[0];
      } else {
        if (!body.moving_children.empty()) {
          throw InputError(where + not_quadruped + "the leg ending at '" + child->name +
                           "' has more than 3 moving joints");
        }
        findFoot(body, child->name, sidecar, where, leg);
      }
    }
    const Vec3 p_hip = leg.joints[0].X_PJ.translation();
    if (std::abs(p_hip.x()) < 1e-6 || std::abs(p_hip.y()) < 1e-6) {
      throw InputError(where + ": cannot tell which leg hip joint '" + leg.joints[0].name +
                       "' belongs to (its position must have x != 0 and y != 0 in the trunk "
                       "frame: x > 0 front, y > 0 left)");
    }
    const bool front = p_hip.x() > 0, left = p_hip.y() > 0;
    const int id = front ? (left ? LF : RF) : (left ? LH : RH);
    if (seen[id]) {
      throw InputError(where + not_quadruped + "two hips in the " + std::string(kLegNames[id]) +
                       " quadrant");
    }
    seen[id] = true;
    desc.legs[id] = leg;
  }
  // Every moving body needs mass: a massless leg link makes the mass matrix singular.
  const double total = desc.totalMass();
  if (!(total <= kMaxRobotMass)) {
    throw InputError(where + ": total mass " + fmt(total) + " kg is more than the " +
                     fmt(kMaxRobotMass) + " kg allowed");
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    for (int j = 0; j < 3; ++j) {
      const MassProps& b = desc.legs[leg].bodies[j];
      if (!(b.mass > kMinLinkMassShare * total)) {
        throw InputError(where + ": leg link '" + desc.legs[leg].links[j] + "' (with its fixed " +
                         "children) has mass " + fmt(b.mass) + " kg; each moving link needs more " +
                         "than " + fmt(kMinLinkMassShare) + " of the robot's mass (massless " +
                         "legs make the mass matrix singular)");
      }
    }
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    for (int j = 0; j < 3; ++j) {
      const auto& jd = desc.legs[leg].joints[j];
      desc.legs[leg].q_nominal[j] = std::clamp(0.0, jd.lower, jd.upper);
    }
  }
  applyNominalPoses(sidecar, desc);
  return desc;
}

}  // namespace trotlab
