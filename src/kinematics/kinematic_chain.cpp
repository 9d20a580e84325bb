#include "binpick/kinematics/kinematic_chain.h"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <set>
#include <sstream>

#include "binpick/core/error.h"
#include "core/input_file.h"
#include "kinematics/link_geometry.h"
#include "kinematics/xml_text.h"

namespace binpick {
namespace {

// urdfdom reports parse errors through console_bridge (to stderr by default). This
// handler collects them so that they end up in the InputError instead. console_bridge's
// handler is process-global, so parsing is serialised.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (!errors.empty()) errors += "; ";
      errors += text;
    }
  }
  std::string errors;
};

std::mutex& parse_mutex() {
  static std::mutex m;
  return m;
}

bool finite(const urdf::Vector3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// urdfdom keeps rotations as quaternions; a non-finite rpy or quaternion shows up here.
Pose to_pose(const urdf::Pose& p, const std::string& file, const std::string& where) {
  const urdf::Rotation& r = p.rotation;
  if (!finite(p.position) || !std::isfinite(r.w) || !std::isfinite(r.x) || !std::isfinite(r.y) ||
      !std::isfinite(r.z)) {
    throw InputError(file, where, "origin has a non-finite value");
  }
  Eigen::Quaterniond q(r.w, r.x, r.y, r.z);
  const double n = q.norm();
  if (std::abs(n - 1.0) > 1e-6) throw InputError(file, where, "origin rotation is not a rotation");
  return make_pose(Eigen::Vector3d(p.position.x, p.position.y, p.position.z), q);
}

void check_finite(double v, const std::string& file, const std::string& where, const char* what) {
  if (!std::isfinite(v)) throw InputError(file, where, std::string(what) + " is not finite");
}

// Range checks that catch unit mistakes: URDF lengths are metres, angles radians and
// speeds rad/s (m/s). No single joint offset of a serial arm spans 50 m; no revolute
// range spans more than five turns each way (KUKA's +-358 deg is 6.25 rad); no joint turns
// at 50 rad/s. Millimetres, degrees and deg/s all land far outside.
constexpr double kMaxOffset = 50.0;             // m
constexpr double kMaxRevoluteLimit = 10 * M_PI;  // rad
constexpr double kMaxVelocity = 50.0;            // rad/s or m/s

void check_units(const Pose& parent_from_joint, const JointInfo& info, const std::string& file,
                 const std::string& where) {
  char buf[200];
  const double d = parent_from_joint.translation().norm();
  if (d > kMaxOffset) {
    std::snprintf(buf, sizeof buf, "origin is %.6g m from its parent, more than %.0f m (millimetres instead of metres?)",
                  d, kMaxOffset);
    throw InputError(file, where + " origin", buf);
  }
  if (info.type == JointType::kRevolute &&
      (std::abs(info.lower) > kMaxRevoluteLimit || std::abs(info.upper) > kMaxRevoluteLimit)) {
    std::snprintf(buf, sizeof buf, "limits [%.6g, %.6g] rad exceed +-%.4g rad (degrees instead of radians?)", info.lower,
                  info.upper, kMaxRevoluteLimit);
    throw InputError(file, where + " limit", buf);
  }
  if (info.max_velocity > kMaxVelocity) {
    std::snprintf(buf, sizeof buf, "velocity %.6g exceeds %.0f rad/s or m/s (degrees per second instead of radians?)",
                  info.max_velocity, kMaxVelocity);
    throw InputError(file, where + " limit", buf);
  }
}

// TinyXML and urdfdom recurse once per nesting level: 120,000 nested elements overflow
// the stack and 30,000 take seconds. A robot description is a flat list of links and
// joints a few levels deep, so deeper nesting or more elements than any robot has are
// refused before either parser sees the text.
constexpr int kMaxXmlDepth = 32;
constexpr long kMaxXmlElements = 200000;

void check_xml_shape(const std::string& path, const std::string& text) {
  int depth = 0, line = 1;
  long elements = 0;
  size_t i = 0;
  auto skip_to = [&](const char* end) {
    const size_t e = text.find(end, i);
    const size_t stop = e == std::string::npos ? text.size() : e + std::strlen(end);
    line += static_cast<int>(std::count(text.begin() + static_cast<long>(i), text.begin() + static_cast<long>(stop), '\n'));
    i = stop;
  };
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') ++line;
    if (c != '<') {
      ++i;
      continue;
    }
    if (text.compare(i, 4, "<!--") == 0) {
      skip_to("-->");
    } else if (text.compare(i, 9, "<![CDATA[") == 0) {
      skip_to("]]>");
    } else if (text.compare(i, 2, "<?") == 0 || text.compare(i, 2, "<!") == 0) {
      skip_to(">");
    } else if (text.compare(i, 2, "</") == 0) {
      --depth;
      skip_to(">");
    } else {
      // A start tag: find its end outside quoted attribute values.
      char quote = 0;
      size_t j = i + 1;
      for (; j < text.size(); ++j) {
        if (text[j] == '\n') ++line;
        if (quote != 0) {
          if (text[j] == quote) quote = 0;
        } else if (text[j] == '"' || text[j] == '\'') {
          quote = text[j];
        } else if (text[j] == '>') {
          break;
        }
      }
      const bool self_closing = j < text.size() && j > i + 1 && text[j - 1] == '/';
      if (!self_closing) ++depth;
      if (++elements > kMaxXmlElements) {
        throw InputError(path, "line " + std::to_string(line), "more than " + std::to_string(kMaxXmlElements) +
                                                                   " XML elements; no robot description has that many");
      }
      if (depth > kMaxXmlDepth) {
        throw InputError(path, "line " + std::to_string(line), "XML nested more than " + std::to_string(kMaxXmlDepth) +
                                                                   " levels deep; a URDF is a few levels deep");
      }
      i = j + 1;
    }
  }
}


// Every link must hang below the root: urdfdom finds the root as the one link without a
// parent, so a cycle of joints elsewhere (a link that is its own ancestor) passes it.
void check_tree(const urdf::ModelInterface& model, const std::string& path) {
  std::set<std::string> reached;
  std::vector<urdf::LinkConstSharedPtr> stack{model.getRoot()};
  while (!stack.empty()) {
    const urdf::LinkConstSharedPtr l = stack.back();
    stack.pop_back();
    if (!reached.insert(l->name).second) {
      throw InputError(path, "link '" + l->name + "'", "reached twice from the root: the joints do not form a tree");
    }
    for (const auto& c : l->child_links) stack.push_back(c);
  }
  for (const auto& kv : model.links_) {
    if (reached.count(kv.first) != 0) continue;
    // Walk up to name the cycle.
    std::vector<std::string> up{kv.first};
    urdf::LinkConstSharedPtr l = kv.second;
    while (l->getParent() && std::find(up.begin(), up.end(), l->getParent()->name) == up.end() && up.size() < 12) {
      l = l->getParent();
      up.push_back(l->name);
    }
    std::string chain;
    for (const auto& n : up) chain += (chain.empty() ? "" : " <- ") + n;
    throw InputError(path, "link '" + kv.first + "'",
                     "not connected to the root link '" + model.getRoot()->name + "' (its parents: " + chain +
                         (l->getParent() ? " <- " + l->getParent()->name + ": a link that is its own ancestor)" : ")"));
  }
}

urdf::ModelInterfaceSharedPtr parse(const std::string& path) {
  // Read first: urdfdom cannot tell a missing file from a bad one.
  const std::string text = kinematics_internal::read_xml_text(path);
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw InputError(path, "", "URDF file is empty");
  std::lock_guard<std::mutex> lock(parse_mutex());
  CollectingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(text);
  } catch (const std::exception& e) {
    console_bridge::restorePreviousOutputHandler();
    throw InputError(path, "", std::string("not a valid URDF: ") + e.what());
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model) {
    // urdfdom drops TinyXML's error position; parse once more to name the line.
    TiXmlDocument doc;
    doc.Parse(text.c_str());
    if (doc.Error()) {
      throw InputError(path, "line " + std::to_string(doc.ErrorRow()), std::string("malformed XML: ") + doc.ErrorDesc());
    }
    throw InputError(path, "", "not a valid URDF: " + (handler.errors.empty() ? std::string("parse failed") : handler.errors));
  }
  return model;
}

std::string list_names(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size() && i < 12; ++i) s += (i ? ", " : "") + names[i];
  if (names.size() > 12) s += ", ...";
  return s;
}

std::vector<std::string> link_names(const urdf::ModelInterface& model) {
  std::vector<std::string> names;
  for (const auto& kv : model.links_) names.push_back(kv.first);
  return names;
}

PlacedShape to_shape(const urdf::Collision& c, const std::string& file, const std::string& where, bool* is_mesh) {
  PlacedShape s;
  s.name = c.name;
  s.parent_from_shape = to_pose(c.origin, file, where + " collision origin");
  *is_mesh = false;
  if (s.parent_from_shape.translation().norm() > kMaxOffset) {
    throw InputError(file, where, "collision origin is more than 50 m from the link (millimetres instead of metres?)");
  }
  const auto& g = c.geometry;
  switch (g->type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(*g);
      if (!finite(b.dim) || b.dim.x < 0 || b.dim.y < 0 || b.dim.z < 0 ||
          std::max({b.dim.x, b.dim.y, b.dim.z}) > kMaxOffset) {
        throw InputError(file, where, "collision box size must be in [0, 50] m");
      }
      s.shape = Box{Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z)};
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& y = static_cast<const urdf::Cylinder&>(*g);
      if (!(y.radius >= 0 && y.radius <= kMaxOffset && y.length >= 0 && y.length <= kMaxOffset)) {
        throw InputError(file, where, "collision cylinder radius and length must be in [0, 50] m");
      }
      s.shape = Cylinder{y.radius, y.length};
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& p = static_cast<const urdf::Sphere&>(*g);
      if (!(p.radius >= 0 && p.radius <= kMaxOffset)) {
        throw InputError(file, where, "collision sphere radius must be in [0, 50] m");
      }
      s.shape = Sphere{p.radius};
      break;
    }
    case urdf::Geometry::MESH:
      *is_mesh = true;
      break;
  }
  return s;
}

Eigen::Matrix3d axis_rotation(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

// The motion of joint j at value v, applied on the right of the joint frame. Most URDF
// axes are a coordinate axis (x, y or z, either sign): then the rotation mixes only two
// columns of R, which is what keeps FK near 0.2 us for six joints.
inline void apply_joint(const ChainJoint& j, double v, Eigen::Matrix3d* R, Eigen::Vector3d* t) {
  if (j.type == JointType::kPrismatic) {
    *t += *R * (j.axis * v);
    return;
  }
  const Eigen::Vector3d& a = j.axis;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(a[k]) == 1.0) {
      const double angle = a[k] * v;
      const double c = std::cos(angle), s = std::sin(angle);
      // Rotation about axis k: columns (k+1, k+2) turn in their plane.
      const int u = (k + 1) % 3, w = (k + 2) % 3;
      const Eigen::Vector3d cu = R->col(u), cw = R->col(w);
      R->col(u) = c * cu + s * cw;
      R->col(w) = c * cw - s * cu;
      return;
    }
  }
  *R = *R * axis_rotation(a, v);
}

}  // namespace

namespace kinematics_internal {
std::string read_xml_text(const std::string& path) {
  std::string text = read_input_file(path, kMaxTextBytes);
  check_xml_shape(path, text);
  return text;
}
}  // namespace kinematics_internal

const char* to_string(LinkCollision c) { return c == LinkCollision::kMesh ? "mesh" : "convex"; }

std::vector<std::string> ros_package_path() {
  std::vector<std::string> dirs;
  const char* env = std::getenv("ROS_PACKAGE_PATH");
  if (!env) return dirs;
  std::string s(env);
  size_t start = 0;
  while (start <= s.size()) {
    const size_t colon = s.find(':', start);
    const std::string d = s.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
    if (!d.empty()) dirs.push_back(d);
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  return dirs;
}

KinematicChain KinematicChain::from_urdf(const std::string& urdf_path, const std::string& base_link,
                                         const std::string& tip_link) {
  UrdfOptions options;
  options.base_link = base_link;
  options.tip_link = tip_link;
  return from_urdf(urdf_path, options);
}

KinematicChain KinematicChain::from_urdf(const std::string& urdf_path, const UrdfOptions& options) {
  const std::string& base_link = options.base_link;
  const std::string& tip_link = options.tip_link;
  const urdf::ModelInterfaceSharedPtr model = parse(urdf_path);
  // urdfdom's links hold their children by shared_ptr, so a URDF whose joints form a
  // cycle (refused by check_tree below) leaves links keeping each other alive. Dropping
  // the child lists when this function ends breaks any cycle; the chain keeps copies.
  struct BreakCycles {
    const urdf::ModelInterfaceSharedPtr& model;
    ~BreakCycles() {
      for (auto& kv : model->links_) {
        kv.second->child_links.clear();
        kv.second->child_joints.clear();
      }
    }
  } const break_cycles{model};
  const std::string& file = urdf_path;
  if (!model->getRoot()) throw InputError(file, "", "URDF has no root link");
  check_tree(*model, file);

  KinematicChain chain;
  chain.source_ = urdf_path;
  chain.robot_name_ = model->getName();
  chain.urdf_links_ = link_names(*model);
  chain.collision_mode_ = options.collision;
  kinematics_internal::ResourceResolver resolver;
  resolver.urdf_dir = std::filesystem::path(urdf_path).parent_path().string();
  resolver.package_path = options.package_path;
  chain.base_link_ = base_link.empty() ? model->getRoot()->name : base_link;
  if (!model->getLink(chain.base_link_)) {
    throw InputError(file, "base link '" + chain.base_link_ + "'",
                     "no such link (links: " + list_names(link_names(*model)) + ")");
  }
  if (tip_link.empty()) {
    // The single leaf below the base link.
    std::vector<std::string> leaves;
    std::vector<urdf::LinkConstSharedPtr> stack{model->getLink(chain.base_link_)};
    while (!stack.empty()) {
      const urdf::LinkConstSharedPtr l = stack.back();
      stack.pop_back();
      if (l->child_links.empty()) leaves.push_back(l->name);
      for (const auto& c : l->child_links) stack.push_back(c);
    }
    std::sort(leaves.begin(), leaves.end());
    if (leaves.size() != 1 || leaves[0] == chain.base_link_) {
      throw InputError(file, "tip link",
                       leaves.size() > 1 ? "the tree below '" + chain.base_link_ + "' has several leaves (" +
                                               list_names(leaves) + "); choose one as the tip link"
                                         : "link '" + chain.base_link_ + "' has no links below it");
    }
    chain.tip_link_ = leaves[0];
  } else {
    chain.tip_link_ = tip_link;
  }
  urdf::LinkConstSharedPtr tip = model->getLink(chain.tip_link_);
  if (!tip) {
    throw InputError(file, "tip link '" + chain.tip_link_ + "'",
                     "no such link (links: " + list_names(link_names(*model)) + ")");
  }

  // Walk up from the tip to the base.
  std::vector<urdf::LinkConstSharedPtr> path{tip};
  while (path.back()->name != chain.base_link_) {
    const urdf::LinkConstSharedPtr parent = path.back()->getParent();
    if (!parent) {
      throw InputError(file, "tip link '" + chain.tip_link_ + "'",
                       "is not below base link '" + chain.base_link_ + "': no chain between them");
    }
    path.push_back(parent);
  }
  std::reverse(path.begin(), path.end());

  // Base link first; then for each step the joint into the next link.
  Pose acc = Pose::Identity();  // from the last movable joint's frame (or base) to the current link
  int last_joint = -1;
  auto add_link = [&](const urdf::LinkConstSharedPtr& l) {
    LinkInfo info;
    info.name = l->name;
    for (size_t k = 0; k < l->collision_array.size(); ++k) {
      const auto& c = l->collision_array[k];
      if (!c || !c->geometry) continue;
      bool is_mesh = false;
      const std::string where = "link '" + l->name + "'";
      PlacedShape s = to_shape(*c, file, where, &is_mesh);
      if (s.name.empty()) s.name = l->name + "/" + std::to_string(k);
      if (is_mesh) {
        if (!options.load_meshes) continue;
        const auto& m = static_cast<const urdf::Mesh&>(*c->geometry);
        std::string why;
        const std::string path = resolver.resolve(m.filename, &why);
        if (!path.empty()) {
          try {
            const Eigen::Vector3d scale(m.scale.x, m.scale.y, m.scale.z);
            kinematics_internal::LinkMesh lm = kinematics_internal::load_link_mesh(path, scale, options.collision);
            if (!lm.note.empty()) chain.warnings_.push_back(path + ": " + where + ": " + lm.note);
            s.shape = lm.mesh;
            ++chain.meshes_loaded_;
            info.collision.push_back(std::move(s));
            continue;
          } catch (const InputError& e) {
            why = std::string("'") + m.filename + "': " + e.what();
          }
        }
        if (!options.allow_missing_meshes) throw InputError(file, where + " collision mesh", why);
        chain.missing_meshes_.push_back({l->name, m.filename, why});
        chain.warnings_.push_back(file + ": " + where + ": collision mesh not loaded: " + why);
        continue;
      }
      info.collision.push_back(std::move(s));
    }
    info.moving = last_joint >= 0;
    info.frame_only = l->collision_array.empty() && !l->collision && l->visual_array.empty() && !l->visual;
    chain.links_.push_back(std::move(info));
    chain.link_joint_.push_back(last_joint);
    chain.joint_from_link_.push_back(acc);
  };
  add_link(path[0]);
  for (size_t i = 1; i < path.size(); ++i) {
    const urdf::JointConstSharedPtr j = path[i]->parent_joint;
    const std::string where = "joint '" + j->name + "'";
    const Pose parent_from_joint = to_pose(j->parent_to_joint_origin_transform, file, where + " origin");
    acc = acc * parent_from_joint;
    switch (j->type) {
      case urdf::Joint::FIXED:
        if (parent_from_joint.translation().norm() > kMaxOffset) {
          throw InputError(file, where + " origin", "origin is more than 50 m from its parent (millimetres instead of metres?)");
        }
        break;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
      case urdf::Joint::PRISMATIC: {
        if (j->mimic) throw InputError(file, where, "mimic joints are not supported on a serial chain");
        if (static_cast<int>(chain.joints_.size()) >= kMaxDof) {
          throw InputError(file, where, "the chain has more than " + std::to_string(kMaxDof) + " movable joints");
        }
        if (!finite(j->axis)) throw InputError(file, where + " axis", "axis has a non-finite value");
        Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
        // Scaled first: the norm of (1e308, 1e308, 0) overflows, and normalising by an
        // infinite norm would give a zero axis.
        const double largest = axis.cwiseAbs().maxCoeff();
        if (!(largest > 0)) throw InputError(file, where + " axis", "axis must not be zero");
        axis /= largest;
        ChainJoint cj;
        cj.prev_from_joint = acc;
        cj.axis = axis.normalized();
        JointInfo info;
        info.name = j->name;
        if (j->type == urdf::Joint::CONTINUOUS) {
          cj.type = info.type = JointType::kContinuous;
          info.lower = -std::numeric_limits<double>::infinity();
          info.upper = std::numeric_limits<double>::infinity();
          if (j->limits) {
            check_finite(j->limits->velocity, file, where + " limit", "velocity");
            info.max_velocity = j->limits->velocity;
          }
        } else {
          cj.type = info.type = j->type == urdf::Joint::PRISMATIC ? JointType::kPrismatic : JointType::kRevolute;
          if (!j->limits) throw InputError(file, where, "a revolute or prismatic joint needs a <limit>");
          check_finite(j->limits->lower, file, where + " limit", "lower");
          check_finite(j->limits->upper, file, where + " limit", "upper");
          check_finite(j->limits->velocity, file, where + " limit", "velocity");
          if (j->limits->lower > j->limits->upper) {
            throw InputError(file, where + " limit", "lower limit is above the upper limit");
          }
          info.lower = j->limits->lower;
          info.upper = j->limits->upper;
          info.max_velocity = j->limits->velocity;
        }
        if (info.max_velocity < 0) throw InputError(file, where + " limit", "velocity must not be negative");
        check_units(parent_from_joint, info, file, where);
        chain.chain_joints_.push_back(cj);
        chain.joints_.push_back(info);
        last_joint = static_cast<int>(chain.joints_.size()) - 1;
        acc = Pose::Identity();
        break;
      }
      default:
        throw InputError(file, where, "floating and planar joints are not supported on a serial chain");
    }
    add_link(path[i]);
  }
  chain.last_joint_from_tip_ = acc;
  return chain;
}

Pose KinematicChain::fk(const JointVector& q) const {
  assert(q.size() == dof());
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < chain_joints_.size(); ++i) {
    const ChainJoint& j = chain_joints_[i];
    t += R * j.prev_from_joint.translation();
    R = R * j.prev_from_joint.linear();
    apply_joint(j, q[static_cast<int>(i)], &R, &t);
  }
  Pose out = Pose::Identity();
  out.linear() = R * last_joint_from_tip_.linear();
  out.translation() = t + R * last_joint_from_tip_.translation();
  return out;
}

void KinematicChain::joint_frames(const JointVector& q, std::vector<Pose>* base_from_joint,
                                  Pose* base_from_tip) const {
  assert(q.size() == dof());
  base_from_joint->resize(chain_joints_.size());
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < chain_joints_.size(); ++i) {
    const ChainJoint& j = chain_joints_[i];
    t += R * j.prev_from_joint.translation();
    R = R * j.prev_from_joint.linear();
    apply_joint(j, q[static_cast<int>(i)], &R, &t);
    Pose& p = (*base_from_joint)[i];
    p.setIdentity();
    p.linear() = R;
    p.translation() = t;
  }
  if (base_from_tip != nullptr) {
    base_from_tip->setIdentity();
    base_from_tip->linear() = R * last_joint_from_tip_.linear();
    base_from_tip->translation() = t + R * last_joint_from_tip_.translation();
  }
}

void KinematicChain::link_poses(const JointVector& q, std::vector<Pose>* base_from_link) const {
  std::vector<Pose> frames;
  joint_frames(q, &frames, nullptr);
  base_from_link->resize(links_.size());
  for (size_t i = 0; i < links_.size(); ++i) {
    const int j = link_joint_[i];
    (*base_from_link)[i] = j < 0 ? joint_from_link_[i] : frames[static_cast<size_t>(j)] * joint_from_link_[i];
  }
}

Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxDof> KinematicChain::jacobian(const JointVector& q) const {
  std::vector<Pose> frames;
  Pose base_from_tip;
  joint_frames(q, &frames, &base_from_tip);
  Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxDof> J(6, dof());
  const Eigen::Vector3d p_tip = base_from_tip.translation();
  for (int i = 0; i < dof(); ++i) {
    const Pose& f = frames[static_cast<size_t>(i)];
    const Eigen::Vector3d axis = f.linear() * chain_joints_[static_cast<size_t>(i)].axis;
    if (chain_joints_[static_cast<size_t>(i)].type == JointType::kPrismatic) {
      J.col(i) << axis, Eigen::Vector3d::Zero();
    } else {
      J.col(i) << axis.cross(p_tip - f.translation()), axis;
    }
  }
  return J;
}

bool KinematicChain::within_limits(const JointVector& q, double tol) const {
  if (q.size() != dof()) return false;
  for (int i = 0; i < dof(); ++i) {
    const JointInfo& j = joints_[static_cast<size_t>(i)];
    if (!std::isfinite(q[i]) || q[i] < j.lower - tol || q[i] > j.upper + tol) return false;
  }
  return true;
}

JointVector random_configuration(const KinematicChain& chain, std::mt19937_64& rng) {
  JointVector q(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const JointInfo& j = chain.joints()[static_cast<size_t>(i)];
    const double lo = std::isfinite(j.lower) ? j.lower : -M_PI;
    const double hi = std::isfinite(j.upper) ? j.upper : M_PI;
    // uniform_real_distribution's output is implementation-defined; derive the value from
    // the raw 64-bit draw so the same seed gives the same configuration everywhere.
    const double u = static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
    q[i] = lo + (hi - lo) * u;
  }
  return q;
}

}  // namespace binpick
