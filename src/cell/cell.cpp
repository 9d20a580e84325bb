#include "binpick/cell/cell.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "binpick/core/error.h"
#include "core/yaml_reader.h"

namespace binpick {
namespace fs = std::filesystem;

const char* to_string(GripperType type) { return type == GripperType::Parallel ? "parallel" : "suction"; }

const TcpInfo* ToolInfo::find_tcp(const std::string& name) const {
  for (const TcpInfo& t : tcps) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

const TcpInfo& ToolInfo::tcp(const std::string& name) const {
  if (const TcpInfo* t = find_tcp(name)) return *t;
  std::string known;
  for (const auto& n : tcp_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("tool '" + this->name + "'", "", "no TCP named '" + name + "' (has: " + known + ")");
}

std::vector<std::string> ToolInfo::tcp_names() const {
  std::vector<std::string> names;
  for (const TcpInfo& t : tcps) names.push_back(t.name);
  return names;
}

Pose Cell::base_from_sensor(const JointVector& q) const {
  if (sensor.calibration.mount == SensorMount::Fixed) return sensor.calibration.sensor_pose;
  return robot->fk(q) * sensor.calibration.sensor_pose;
}

namespace {

// Shapes are small things on a robot cell: anything above 10 m is a unit mistake.
constexpr double kMaxShapeSize = 10.0;

PlacedShape read_shape(const yaml::Node& n, std::vector<std::string>* warnings) {
  PlacedShape s;
  s.name = n["name"].str();
  int kinds = 0;
  if (auto b = n.optional("box")) {
    const auto v = b->numbers(3);
    for (size_t i = 0; i < 3; ++i) b->at(i).num_in(1e-5, kMaxShapeSize, "m");
    s.shape = Box{Eigen::Vector3d(v[0], v[1], v[2])};
    ++kinds;
  }
  if (auto c = n.optional("cylinder")) {
    s.shape = Cylinder{(*c)["radius"].num_in(1e-5, kMaxShapeSize, "m"), (*c)["length"].num_in(1e-5, kMaxShapeSize, "m")};
    ++kinds;
  }
  if (auto c = n.optional("capsule")) {
    s.shape = Capsule{(*c)["radius"].num_in(1e-5, kMaxShapeSize, "m"), (*c)["length"].num_in(0, kMaxShapeSize, "m")};
    ++kinds;
  }
  if (auto c = n.optional("sphere")) {
    s.shape = Sphere{(*c)["radius"].num_in(1e-5, kMaxShapeSize, "m")};
    ++kinds;
  }
  if (kinds != 1) n.fail("a shape needs exactly one of box, cylinder, capsule, sphere");
  if (auto p = n.optional("pose")) s.parent_from_shape = p->pose(warnings, kMaxShapeSize);
  return s;
}

std::vector<PlacedShape> read_shapes(const yaml::Node& list, std::vector<std::string>* warnings) {
  std::vector<PlacedShape> shapes;
  for (size_t i = 0; i < list.size(); ++i) shapes.push_back(read_shape(list.at(i), warnings));
  return shapes;
}

// The two jaws of a parallel gripper at full opening, in the TCP frame.
std::vector<PlacedShape> jaw_shapes(const TcpInfo& t) {
  std::vector<PlacedShape> jaws;
  for (double side : {-1.0, 1.0}) {
    PlacedShape s{t.name + (side < 0 ? "_jaw_neg" : "_jaw_pos"), Box{{t.jaw_thickness, t.jaw_width, t.jaw_length}},
                  Pose::Identity()};
    s.parent_from_shape.translation() =
        Eigen::Vector3d(side * (t.max_opening + t.jaw_thickness) / 2, 0, t.jaw_tip_depth - t.jaw_length / 2);
    jaws.push_back(s);
  }
  return jaws;
}

TcpInfo read_tcp(const yaml::Node& n, std::vector<std::string>* warnings) {
  TcpInfo t;
  t.name = n["name"].str();
  t.flange_from_tcp = n["flange_from_tcp"].pose(warnings, 2.0);
  const yaml::Node type = n["type"];
  const std::string ty = type.str();
  if (ty == "parallel") {
    t.type = GripperType::Parallel;
    t.stroke = n["stroke"].num_in(1e-4, 0.5, "m");
    t.max_opening = n["max_opening"].num_in(1e-4, 0.5, "m");
    if (t.stroke > t.max_opening) n["stroke"].fail("stroke must not exceed max_opening");
    const yaml::Node jaw = n["jaw"];
    t.jaw_thickness = jaw["thickness"].num_in(1e-4, 0.2, "m");
    t.jaw_width = jaw["width"].num_in(1e-4, 0.2, "m");
    t.jaw_length = jaw["length"].num_in(1e-4, 0.5, "m");
    t.jaw_tip_depth = jaw["tip_depth"].num_in(0, 0.5, "m");
    if (auto f = n.optional("grip_force")) t.grip_force_n = f->num_in(0.1, 1e5, "N");
    t.variants = 2;
    t.collision = jaw_shapes(t);
  } else if (ty == "suction") {
    t.type = GripperType::Suction;
    const yaml::Node cup = n["cup"];
    t.cup_diameter = cup["diameter"].num_in(1e-3, 0.5, "m");
    t.cup_height = cup["height"].num_in(1e-3, 0.5, "m");
    if (auto v = n.optional("vacuum")) t.vacuum_kpa = v->num_in(1, 101.325, "kPa");
    t.variants = 12;
    PlacedShape c{t.name + "_cup", Cylinder{t.cup_diameter / 2, t.cup_height}, Pose::Identity()};
    c.parent_from_shape.translation() = Eigen::Vector3d(0, 0, -t.cup_height / 2);
    t.collision.push_back(c);
  } else {
    type.fail("gripper type must be 'parallel' or 'suction', got '" + ty + "'");
  }
  if (auto v = n.optional("variants")) t.variants = static_cast<int>(v->integer_in(1, 360));
  if (auto v = n.optional("straight_approach")) t.straight_approach_m = v->num_in(0.001, 0.5, "m");
  if (auto body = n.optional("body")) {
    for (PlacedShape& s : read_shapes(*body, warnings)) t.collision.push_back(s);
  }
  return t;
}

JointVector read_joints(const yaml::Node& n, const KinematicChain& robot) {
  const auto v = n.numbers(static_cast<size_t>(robot.dof()));
  JointVector q(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) q[i] = v[static_cast<size_t>(i)];
  for (int i = 0; i < robot.dof(); ++i) {
    const JointInfo& j = robot.joints()[static_cast<size_t>(i)];
    if (q[i] < j.lower - 1e-9 || q[i] > j.upper + 1e-9) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "joint %s = %g rad is outside its limits [%g, %g] (values are radians)",
                    j.name.c_str(), q[i], j.lower, j.upper);
      n.at(static_cast<size_t>(i)).fail(buf);
    }
  }
  return q;
}

std::vector<double> read_per_joint(const yaml::Node& n, int dof, double lo, double hi, const char* unit) {
  const size_t count = n.size();
  if (count != static_cast<size_t>(dof)) {
    n.fail("expected " + std::to_string(dof) + " values (one per joint), got " + std::to_string(count));
  }
  std::vector<double> v;
  for (size_t i = 0; i < count; ++i) v.push_back(n.at(i).num_in(lo, hi, unit));
  return v;
}

}  // namespace

Cell load_cell(const std::string& path, std::vector<std::string>* warnings, const CellLoadOptions& options) {
  const yaml::Node root = yaml::Node::load_file(path);
  const fs::path dir = fs::path(path).parent_path();
  Cell cell;
  cell.source = path;
  cell.name = root["name"].str();
  if (root.has("description")) cell.description = root["description"].str();

  // Robot.
  const yaml::Node robot = root["robot"];
  const yaml::Node urdf = robot["urdf"];
  const std::string urdf_path = (dir / urdf.str()).string();
  UrdfOptions urdf_options;
  if (robot.has("base_link")) urdf_options.base_link = robot["base_link"].str();
  if (robot.has("tip_link")) urdf_options.tip_link = robot["tip_link"].str();
  // Package roots: the caller's first, then the cell file's, then ROS_PACKAGE_PATH.
  urdf_options.package_path = options.package_path;
  if (auto pp = robot.optional("package_path")) {
    const auto add = [&](const yaml::Node& n) { urdf_options.package_path.push_back((dir / n.str()).lexically_normal().string()); };
    if (pp->is_sequence()) {
      for (size_t i = 0; i < pp->size(); ++i) add(pp->at(i));
    } else {
      add(*pp);
    }
  }
  if (options.use_ros_package_path) {
    for (const std::string& d : ros_package_path()) urdf_options.package_path.push_back(d);
  }
  if (auto c = robot.optional("collision")) {
    const std::string mode = c->str();
    if (mode != "convex" && mode != "mesh") c->fail("must be 'convex' or 'mesh', got '" + mode + "'");
    urdf_options.collision = mode == "mesh" ? LinkCollision::kMesh : LinkCollision::kConvexHull;
  }
  if (options.collision) urdf_options.collision = *options.collision;
  urdf_options.allow_missing_meshes = options.allow_missing_meshes;
  try {
    cell.robot = std::make_shared<const KinematicChain>(KinematicChain::from_urdf(urdf_path, urdf_options));
  } catch (const InputError& e) {
    urdf.fail(e.what());
  }
  if (warnings) {
    for (const std::string& w : cell.robot->warnings()) warnings->push_back(w);
  }
  if (auto srdf = robot.optional("srdf")) {
    try {
      cell.srdf = read_srdf((dir / srdf->str()).string(), *cell.robot);
    } catch (const InputError& e) {
      srdf->fail(e.what());
    }
  }
  if (auto bare = robot.optional("links_without_geometry")) {
    for (size_t i = 0; i < bare->size(); ++i) {
      const std::string name = bare->at(i).str();
      const auto& links = cell.robot->links();
      if (std::none_of(links.begin(), links.end(), [&](const LinkInfo& l) { return l.name == name; })) {
        bare->at(i).fail("'" + name + "' is not a link of the chain " + cell.robot->base_link() + " -> " +
                         cell.robot->tip_link());
      }
      cell.links_without_geometry.push_back(name);
    }
  }
  cell.ik = make_ik_solver(*cell.robot);
  const int dof = cell.robot->dof();
  cell.home = read_joints(robot["home"], *cell.robot);
  for (const JointInfo& j : cell.robot->joints()) cell.max_velocity.push_back(j.max_velocity);
  if (auto v = robot.optional("max_velocity")) cell.max_velocity = read_per_joint(*v, dof, 1e-3, 50.0, "rad/s");
  cell.max_acceleration = read_per_joint(robot["max_acceleration"], dof, 1e-3, 500.0, "rad/s^2");
  for (int i = 0; i < dof; ++i) {
    if (!(cell.max_velocity[static_cast<size_t>(i)] > 0)) {
      robot.fail("joint " + cell.robot->joints()[static_cast<size_t>(i)].name +
                 " has no velocity limit in the URDF; give robot.max_velocity");
    }
  }

  // Tool and its TCPs.
  const yaml::Node tool = root["tool"];
  cell.tool.name = tool["name"].str();
  if (auto c = tool.optional("collision")) cell.tool.collision = read_shapes(*c, warnings);
  const yaml::Node tcps = tool["tcps"];
  if (tcps.size() == 0) tcps.fail("a tool needs at least one TCP");
  std::set<std::string> names;
  for (size_t i = 0; i < tcps.size(); ++i) {
    TcpInfo t = read_tcp(tcps.at(i), warnings);
    if (!names.insert(t.name).second) tcps.at(i)["name"].fail("duplicate TCP name '" + t.name + "'");
    cell.tool.tcps.push_back(std::move(t));
  }

  // Sensor.
  const yaml::Node sensor = root["sensor"];
  const yaml::Node calib = sensor["calibration"];
  cell.sensor.calibration_path = (dir / calib.str()).string();
  try {
    cell.sensor.calibration = load_sensor_calibration(cell.sensor.calibration_path, warnings);
  } catch (const InputError& e) {
    calib.fail(e.what());
  }
  const yaml::Node res = sensor["resolution"];
  cell.sensor.width = static_cast<int>(res.at(0).integer_in(1, 100000));
  cell.sensor.height = static_cast<int>(res.at(1).integer_in(1, 100000));
  const yaml::Node fov = sensor["fov_deg"];
  cell.sensor.fov_x_deg = fov.at(0).num_in(1, 179, "deg");
  cell.sensor.fov_y_deg = fov.at(1).num_in(1, 179, "deg");
  const yaml::Node range = sensor["range"];
  cell.sensor.min_range = range.at(0).num_in(0.01, 20, "m");
  cell.sensor.max_range = range.at(1).num_in(0.01, 20, "m");
  if (cell.sensor.max_range <= cell.sensor.min_range) range.fail("range must be [near, far] with near < far");

  // Bin.
  const yaml::Node bin = root["bin"];
  cell.bin.base_from_bin = bin["base_from_bin"].pose(warnings, 20.0);
  const yaml::Node size = bin["inner_size"];
  size.numbers(3);
  for (size_t i = 0; i < 3; ++i) cell.bin.inner_size[static_cast<int>(i)] = size.at(i).num_in(0.01, 5.0, "m");
  cell.bin.wall_thickness = bin["wall_thickness"].num_in(1e-4, 0.2, "m");
  cell.bin.floor_thickness = bin["floor_thickness"].num_in(1e-4, 0.2, "m");

  // Scan poses.
  const yaml::Node scans = root["scan_poses"];
  if (scans.size() == 0) scans.fail("a cell needs at least one scan pose");
  for (size_t i = 0; i < scans.size(); ++i) {
    const yaml::Node s = scans.at(i);
    cell.scan_poses.push_back({s["name"].str(), read_joints(s["joints"], *cell.robot)});
  }

  if (auto pl = root.optional("place")) {
    cell.place = ScanPose{(*pl)["name"].str(), read_joints((*pl)["joints"], *cell.robot)};
  }

  if (auto st = root.optional("static_geometry")) cell.static_geometry = read_shapes(*st, warnings);
  if (auto c = root.optional("cycle")) {
    if (auto v = c->optional("scan")) cell.cycle.scan_s = v->num_in(0, 3600, "s");
    if (auto v = c->optional("overhead")) cell.cycle.overhead_s = v->num_in(0, 3600, "s");
  }
  root.check_keys();
  return cell;
}

}  // namespace binpick
