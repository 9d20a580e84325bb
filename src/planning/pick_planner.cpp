#include "binpick/planning/pick_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <type_traits>
#include <variant>
#include <utility>

#include "binpick/core/error.h"
#include "planning/motion_checker.h"
#include "planning/static_world.h"
#include "planning/transfer_roadmap.h"

namespace binpick {
namespace {

using Clock = std::chrono::steady_clock;

double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// Failures that another turn of the gripper about its axis may not have: its motions
// near the part, and where the part hangs on the way to the place.
bool turn_may_help(PlanStatus s) {
  return s == PlanStatus::kApproachBlocked || s == PlanStatus::kRetreatBlocked || s == PlanStatus::kGoalInCollision ||
         s == PlanStatus::kPlaceBlocked;
}

std::string fmt_turn(double angle_rad) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "gripper turned %.0f deg about its axis, ", angle_rad * 180.0 / M_PI);
  return buf;
}

bool same_shape(const Shape& a, const Shape& b) {
  if (a.index() != b.index()) return false;
  return std::visit(
      [&b](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        const T& y = std::get<T>(b);
        if constexpr (std::is_same_v<T, Box>) return x.size == y.size;
        else if constexpr (std::is_same_v<T, Sphere>) return x.radius == y.radius;
        else if constexpr (std::is_same_v<T, Mesh>) return x.mesh == y.mesh && x.convex == y.convex;
        else return x.radius == y.radius && x.length == y.length;  // cylinder, capsule
      },
      a);
}

// Whether `world` holds exactly the cell's bin and static geometry (a scene may bring
// shapes of its own): then it differs from the cell's static world in its map alone.
bool has_the_cells_fixed_geometry(const CollisionWorld& world, const Cell& cell) {
  const BinGeometry& bin = world.map().bin();
  if (!(bin.base_from_bin.matrix() == cell.bin.base_from_bin.matrix() && bin.inner_size == cell.bin.inner_size &&
        bin.wall_thickness == cell.bin.wall_thickness && bin.floor_thickness == cell.bin.floor_thickness)) {
    return false;
  }
  const std::vector<PlacedShape>& statics = world.static_shapes_in_base();
  if (statics.size() != cell.static_geometry.size()) return false;
  for (size_t i = 0; i < statics.size(); ++i) {
    const PlacedShape &a = statics[i], &b = cell.static_geometry[i];
    if (a.name != b.name || !(a.parent_from_shape.matrix() == b.parent_from_shape.matrix()) || !same_shape(a.shape, b.shape)) {
      return false;
    }
  }
  return true;
}

}  // namespace

std::shared_ptr<const BodySet> carried_part_body(const ObjectModel& object, double margin) {
  if (object.mesh == nullptr) return nullptr;
  const Eigen::Vector3d lo = object.mesh_min(), hi = object.mesh_max();
  const Eigen::Vector3d centre = (lo + hi) / 2, extent = hi - lo;
  auto mesh = std::make_shared<TriangleMesh>(*object.mesh);
  for (Eigen::Vector3d& v : mesh->vertices) {
    for (int i = 0; i < 3; ++i) {
      const double s = extent[i] > 0 ? std::max(0.2, (extent[i] - 2 * margin) / extent[i]) : 1.0;
      v[i] = centre[i] + s * (v[i] - centre[i]);
    }
  }
  Body body{"carried:" + object.name, {PlacedShape{object.name, Mesh{mesh}, Pose::Identity()}}};
  return std::make_shared<const BodySet>(std::vector<Body>{body});
}

namespace {

// What holds `object` in any of its grasps, in any turn of the gripper: a sphere at each
// TCP its grasps use, through the part's farthest vertex from that TCP in any of them
// (null: no mesh). The way kept to the place for it is planned with this in the gripper,
// so that it is free for the part however it is held.
std::shared_ptr<const CarriedPart> part_envelope(const Cell& cell, const ObjectModel& object) {
  if (object.mesh == nullptr || object.mesh->vertices.empty()) return nullptr;
  std::vector<std::pair<const TcpInfo*, double>> spheres;
  for (const Grasp& g : object.grasps.grasps) {
    const TcpInfo* tcp = cell.tool.find_tcp(g.tool);
    if (tcp == nullptr) continue;  // check_grasp_tools refused such a database already
    const Pose tcp_from_object = g.object_from_tcp.inverse();
    double r = 0;
    for (const Eigen::Vector3d& v : object.mesh->vertices) r = std::max(r, (tcp_from_object * v).norm());
    auto it = std::find_if(spheres.begin(), spheres.end(), [tcp](const auto& s) { return s.first == tcp; });
    if (it == spheres.end()) {
      spheres.emplace_back(tcp, r);
    } else {
      it->second = std::max(it->second, r);
    }
  }
  if (spheres.empty()) return nullptr;
  Body body{"envelope:" + object.name, {}};
  for (const auto& [tcp, r] : spheres) body.shapes.push_back(PlacedShape{tcp->name, Sphere{r}, tcp->flange_from_tcp});
  return std::make_shared<const CarriedPart>(
      CarriedPart{std::make_shared<const BodySet>(std::vector<Body>{body}), Pose::Identity()});
}

// The object of a name (nullptr: unknown) and its carried shape (null: not modelled).
struct ObjectLookup {
  std::function<const ObjectModel*(const std::string&)> model;
  std::function<std::shared_ptr<const BodySet>(const std::string&)> carried;
  std::function<const SelectionPolicy*(const std::string&)> policy;
};

// One version of the planner's objects: their models, selection policies and carried
// shapes, per object. A plan uses the version in force when it starts, to its end;
// set_grasp_database makes a new version for the next plan.
struct PlannerObjects {
  std::vector<ObjectModel> models;
  std::vector<std::shared_ptr<SelectionPolicy>> policies;  // their learning state is the only thing that changes
  std::vector<std::shared_ptr<const BodySet>> carried;     // its carried shape, or null
  std::vector<std::shared_ptr<const CarriedPart>> envelope;  // part_envelope, null where `carried` is

  int index(const std::string& name) const {
    for (size_t i = 0; i < models.size(); ++i) {
      if (models[i].name == name) return static_cast<int>(i);
    }
    return -1;
  }
  const ObjectModel* find(const std::string& name) const {
    const int i = index(name);
    return i < 0 ? nullptr : &models[static_cast<size_t>(i)];
  }
  // Valid while this version is alive (the plan holds it).
  ObjectLookup lookup() const {
    return {[this](const std::string& name) { return find(name); },
            [this](const std::string& name) {
              const int i = index(name);
              return i < 0 ? nullptr : carried[static_cast<size_t>(i)];
            },
            [this](const std::string& name) -> const SelectionPolicy* {
              const int i = index(name);
              return i < 0 ? nullptr : policies[static_cast<size_t>(i)].get();
            }};
  }
  // The priority set of `object`; with none (nothing planned), the one all the objects
  // share, else empty.
  std::string priority_set(const std::string& object) const {
    if (const ObjectModel* m = find(object)) return m->grasps.priority_set;
    if (models.empty()) return "";
    std::string set = models.front().grasps.priority_set;
    for (const ObjectModel& m : models) {
      if (m.grasps.priority_set != set) return "";
    }
    return set;
  }
};

}  // namespace

struct PickPlanner::Impl {
  Cell cell;
  PickPlannerOptions options;
  std::unique_ptr<RobotBodies> robot;
  std::unique_ptr<GraspPlanner> planner;
  // The objects in force; replaced whole (set_grasp_database), read under the mutex.
  std::shared_ptr<const PlannerObjects> objects;
  mutable std::mutex objects_mutex;
  std::mutex report_mutex;
  // The drift watch (options.drift_watch_every > 0) and the scans plan(scan) has seen.
  std::unique_ptr<DriftWatch> watch;
  std::mutex watch_mutex;
  long scans_seen = 0;

  std::shared_ptr<const PlannerObjects> objects_in_force() const {
    const std::lock_guard<std::mutex> lock(objects_mutex);
    return objects;
  }
  // A new version of the objects with `models`: checked, with fresh selection policies.
  std::shared_ptr<const PlannerObjects> make_objects(std::vector<ObjectModel> models) const {
    auto o = std::make_shared<PlannerObjects>();
    std::set<std::string> names;
    for (const ObjectModel& m : models) {
      if (!names.insert(m.name).second) throw InputError("pick planner", "objects", "object '" + m.name + "' given twice");
      check_grasp_tools(m.grasps, cell.tool.tcp_names(), m.grasps_path.empty() ? m.name : m.grasps_path);
      o->policies.push_back(make_selection_policy(options.policy, m.grasps, options.policy_options));
      o->carried.push_back(options.carried_part_margin_m >= 0 && m.mesh != nullptr
                               ? carried_part_body(m, options.carried_part_margin_m)
                               : nullptr);
      o->envelope.push_back(o->carried.back() ? part_envelope(cell, m) : nullptr);
    }
    o->models = std::move(models);
    return o;
  }
  // The move from the place position back to `start`, appended to *trajectory (stage
  // kReturn) and the whole re-timed. It repeats every pick, so it is planned once per
  // (place, start) in the cell's static world (bin and static geometry, an
  // empty map; a fixed seed and a check budget, so it is the same whichever thread asks
  // first) and kept; every pick checks the kept path densely in its own world
  // (*kept_used = true when it is free) and plans afresh only when it is not. *checks
  // grows by the checks spent.
  // `static_world`: the scratch's world has the cell's bin and static geometry
  // (has_the_cells_fixed_geometry), so a kept way's check needs only its map.
  PlanStatus plan_return(const JointVector& place, const JointVector& start, RobotScratch& scratch,
                         const MotionOptions& mo, double budget_ms, bool static_world, Trajectory* trajectory,
                         bool* kept_used, std::size_t* checks, std::string* why) const {
    *kept_used = false;
    std::vector<JointVector> path;
    if (const KeptWay* kept = kept_way(place, start)) {
      const Trajectory t = timed_path(kept->back, TrajectoryStage::kReturn, cell.max_velocity, cell.max_acceleration);
      // The way passed the independent check in the cell's static world when it was
      // kept: in a world that differs in its map alone, at that resolution, only the map
      // (which every scan changes) is checked again.
      const bool map_only = static_world && mo.resolution_m == kept->resolution_m;
      const TrajectoryCheck v = planner->check(t, place, scratch, mo.resolution_m, nullptr,
                                               map_only ? GraspPlanner::CheckScope::kMapOnly
                                                        : GraspPlanner::CheckScope::kEverything);
      *checks += v.configurations;
      if (v.ok) {
        path = kept->back;
        *kept_used = true;
      }
    }
    if (!*kept_used) {
      MotionOptions o = mo;
      o.place.reset();
      o.place_via.clear();
      o.carried.reset();
      const GraspPlan p = planner->plan_motion(place, start, scratch, o, budget_ms);
      *checks += p.state_checks;
      if (p.status != PlanStatus::kSolved) {
        *why = p.message;
        return p.status;
      }
      path = p.trajectory.waypoints;
    }
    for (const JointVector& q : path) append_waypoint(trajectory, q, TrajectoryStage::kReturn);
    time_parameterize(trajectory, cell.max_velocity, cell.max_acceleration);
    return PlanStatus::kSolved;
  }
  // The way kept between the place and a start (nullptr: none was found in the static
  // world): the fastest of kReturnSeeds RRTConnect plans from the place to the start,
  // shortcut; plan_return runs it back, and the place leg (MotionOptions::place_via)
  // joins it run towards the place.
  struct KeptWay {
    std::vector<JointVector> back;                         // place -> start
    std::shared_ptr<const std::vector<JointVector>> there;  // start -> place
    // Its independent check was at least this fine: the default resolution's, or half
    // of it when plan_motion planned the way again (GraspPlan::resolution_m).
    double resolution_m = 0;
  };
  const KeptWay* kept_way(const JointVector& place, const JointVector& start) const {
    const std::lock_guard<std::mutex> lock(returns_mutex);
    const std::string key = way_key(place, start);
    auto it = returns.find(key);
    if (it == returns.end()) {
      std::optional<KeptWay> way;
      if (std::optional<std::vector<JointVector>> kept = fastest_static_way(place, start, nullptr)) {
        way.emplace();
        way->there = std::make_shared<const std::vector<JointVector>>(kept->rbegin(), kept->rend());
        way->back = std::move(*kept);
        way->resolution_m = MotionOptions{}.resolution_m;  // fastest_static_way's
      }
      it = returns.emplace(key, std::move(way)).first;
    }
    return it->second ? &*it->second : nullptr;  // never changed once kept
  }
  // The way kept from `start` to the place with `envelope` (part_envelope) in the
  // gripper, planned as the robot's own (null: none found): free for the part however
  // it is held, where the robot's own way may carry it into something.
  std::shared_ptr<const std::vector<JointVector>> carried_way(const JointVector& place, const JointVector& start,
                                                              const CarriedPart& envelope) const {
    std::string key = way_key(place, start);
    for (const PlacedShape& shape : envelope.body->body(0).shapes) {
      char buf[160];
      const Eigen::Vector3d& t = shape.parent_from_shape.translation();
      std::snprintf(buf, sizeof buf, " %s %a %a %a %a", shape.name.c_str(), std::get<Sphere>(shape.shape).radius, t.x(),
                    t.y(), t.z());
      key += buf;
    }
    const std::lock_guard<std::mutex> lock(returns_mutex);
    auto it = carried_ways.find(key);
    if (it == carried_ways.end()) {
      std::shared_ptr<const std::vector<JointVector>> way;
      if (std::optional<std::vector<JointVector>> kept = fastest_static_way(place, start, &envelope)) {
        way = std::make_shared<const std::vector<JointVector>>(kept->rbegin(), kept->rend());
      }
      it = carried_ways.emplace(key, std::move(way)).first;
    }
    return it->second;
  }
  // PickPlanner::place_ways of `object` in `objects`.
  std::vector<std::shared_ptr<const std::vector<JointVector>>> place_ways(const PlannerObjects& objects,
                                                                          const std::string& object,
                                                                          const JointVector& place,
                                                                          const JointVector& start) const {
    std::vector<std::shared_ptr<const std::vector<JointVector>>> ways;
    if (const KeptWay* way = kept_way(place, start)) ways.push_back(way->there);
    const int oi = objects.index(object);
    if (oi >= 0 && objects.envelope[static_cast<size_t>(oi)]) {
      if (auto way = carried_way(place, start, *objects.envelope[static_cast<size_t>(oi)])) ways.push_back(std::move(way));
    }
    return ways;
  }
  // The exact values of (place, start).
  static std::string way_key(const JointVector& place, const JointVector& start) {
    std::string key;
    for (const JointVector* q : {&place, &start}) {
      for (int i = 0; i < q->size(); ++i) {
        char buf[40];
        std::snprintf(buf, sizeof buf, " %a", (*q)[i]);
        key += buf;
      }
    }
    return key;
  }
  // The fastest of kReturnSeeds motions from -> to in the cell's static world (bin and
  // static geometry, an empty map), with `held` in the gripper when given; a fixed seed
  // and a check budget each, so it is the same whichever thread asks first.
  std::optional<std::vector<JointVector>> fastest_static_way(const JointVector& from, const JointVector& to,
                                                             const CarriedPart* held) const {
    RobotScratch s(*robot, planning_internal::cell_static_world(cell));
    std::optional<std::vector<JointVector>> kept;
    double best_s = 0;
    for (std::uint64_t seed = 1; seed <= kReturnSeeds; ++seed) {
      MotionOptions o;
      o.planner = "RRTConnect";
      o.seed = seed;
      o.max_state_checks = kReturnCheckBudget;
      const GraspPlan p = planner->plan_motion(from, to, s, o, kReturnWallBudgetMs, held);
      if (p.status != PlanStatus::kSolved || (kept && p.trajectory.duration() >= best_s)) continue;
      kept = p.trajectory.waypoints;
      best_s = p.trajectory.duration();
      if (p.direct) break;
    }
    return kept;
  }
  static constexpr std::uint64_t kReturnSeeds = 8;
  static constexpr std::size_t kReturnCheckBudget = 200000;
  static constexpr double kReturnWallBudgetMs = 20000;
  mutable std::mutex returns_mutex;
  mutable std::map<std::string, std::optional<KeptWay>> returns;
  mutable std::map<std::string, std::shared_ptr<const std::vector<JointVector>>> carried_ways;
  // PickPlannerOptions::roadmap_nodes (null: none), built after the kept ways, whose
  // waypoints it starts from.
  std::shared_ptr<const TransferRoadmap> roadmap;
  void build_roadmap() {
    if (!cell.place || options.roadmap_nodes <= 0) return;
    std::vector<JointVector> anchors;
    for (const ScanPose& sp : cell.scan_poses) anchors.push_back(sp.joints);
    anchors.push_back(cell.place->joints);
    {
      const std::lock_guard<std::mutex> lock(returns_mutex);
      for (const auto& [key, way] : returns) {
        if (way) anchors.insert(anchors.end(), way->back.begin(), way->back.end());
      }
      for (const auto& [key, way] : carried_ways) {
        if (way) anchors.insert(anchors.end(), way->begin(), way->end());
      }
    }
    RobotScratch s(*robot, planning_internal::cell_static_world(cell));
    planning_internal::MotionChecker checker(s, *cell.robot, planner->joint_radii(), MotionOptions{}.resolution_m);
    TransferRoadmapOptions o;
    o.ik_nodes = options.roadmap_nodes / 2;
    o.uniform_nodes = options.roadmap_nodes - o.ik_nodes;
    roadmap = std::make_shared<const TransferRoadmap>(checker, cell, planner->joint_radii(), anchors, o);
  }

  JointVector start_or_default(const JointVector& start) const {
    if (start.size() > 0) return start;
    return cell.scan_poses.empty() ? cell.home : cell.scan_poses.front().joints;
  }

  // The scan pose whose flange pose is nearest the scan's.
  JointVector start_for(const Pose& base_from_flange) const {
    JointVector best = cell.scan_poses.empty() ? cell.home : cell.scan_poses.front().joints;
    double best_d = 1e300;
    for (const ScanPose& s : cell.scan_poses) {
      const Pose p = cell.base_from_flange(s.joints);
      const double d = translation_distance(p, base_from_flange) + 0.1 * rotation_distance(p, base_from_flange);
      if (d < best_d) {
        best_d = d;
        best = s.joints;
      }
    }
    return best;
  }
};

PickPlanner::PickPlanner(Cell cell, std::vector<ObjectModel> objects, PickPlannerOptions options)
    : impl_(std::make_unique<Impl>()) {
  options.filter.validate();
  if (options.roadmap_nodes < 0) throw InputError("pick planner", "roadmap_nodes", "must be >= 0 (0: no roadmap)");
  impl_->cell = std::move(cell);
  impl_->options = std::move(options);
  impl_->objects = impl_->make_objects(std::move(objects));
  if (impl_->options.drift_watch_every < 0) {
    throw InputError("pick planner", "drift_watch_every", "must be >= 0 (0: no drift watch)");
  }
  if (impl_->options.drift_watch_every > 0) {
    if (impl_->cell.sensor.calibration.mount != SensorMount::Hand) {
      throw InputError("pick planner", "drift_watch_every", "the drift watch needs a hand-mounted sensor");
    }
    impl_->watch = std::make_unique<DriftWatch>(impl_->cell.bin, impl_->cell.static_geometry,
                                                impl_->cell.sensor.calibration.sensor_pose, impl_->options.drift_watch);
  }
  impl_->robot = std::make_unique<RobotBodies>(impl_->cell, impl_->options.bodies);
  impl_->planner = std::make_unique<GraspPlanner>(*impl_->robot);
  // The way back from the place to every scan pose, and each part's kept way there
  // (place_ways), planned once here rather than in the first pick.
  if (impl_->cell.place) {
    for (const ScanPose& sp : impl_->cell.scan_poses) {
      for (const ObjectModel& m : impl_->objects->models) place_ways(m.name, sp.joints);
      impl_->kept_way(impl_->cell.place->joints, sp.joints);
    }
  }
  impl_->build_roadmap();
}

PickPlanner::~PickPlanner() = default;
PickPlanner::PickPlanner(PickPlanner&&) noexcept = default;
PickPlanner& PickPlanner::operator=(PickPlanner&&) noexcept = default;

const Cell& PickPlanner::cell() const { return impl_->cell; }
const PickPlannerOptions& PickPlanner::options() const { return impl_->options; }
const RobotBodies& PickPlanner::robot() const { return *impl_->robot; }
const GraspPlanner& PickPlanner::grasp_planner() const { return *impl_->planner; }
const ObjectModel* PickPlanner::find_object(const std::string& name) const {
  return impl_->objects_in_force()->find(name);
}

void PickPlanner::set_grasp_database(const GraspDatabase& grasps) {
  const auto current = impl_->objects_in_force();
  std::vector<ObjectModel> models = current->models;
  const int i = current->index(grasps.object);
  if (i < 0) {
    std::string names;
    for (const ObjectModel& m : models) names += (names.empty() ? "'" : ", '") + m.name + "'";
    throw InputError("grasp database", "object",
                     "'" + grasps.object + "' is not an object of this planner (it has " + names + ")");
  }
  models[static_cast<size_t>(i)].grasps = grasps;
  auto next = impl_->make_objects(std::move(models));  // checks the tools before anything changes
  const std::lock_guard<std::mutex> lock(impl_->objects_mutex);
  impl_->objects = std::move(next);
}

PickPlan PickPlanner::plan(const Scan& scan, const std::vector<ObjectPose>& estimates, const PlanOptions& options) const {
  const PickScene scene = options.map ? make_pick_scene(impl_->cell, scan, *options.map)
                                      : make_pick_scene(impl_->cell, scan, impl_->options.map);
  PlanOptions o = options;
  if (o.start.size() == 0) o.start = impl_->start_for(scan.base_from_flange);
  PickPlan p = plan(scene, estimates, o);
  p.timings.map_ms = scene.map_ms;
  p.timings.total_ms += scene.map_ms;
  if (impl_->watch) {
    const std::lock_guard<std::mutex> lock(impl_->watch_mutex);
    if (++impl_->scans_seen % impl_->options.drift_watch_every == 0) {
      p.drift = impl_->watch->add(scan, options.scan_id.empty() ? std::to_string(impl_->scans_seen) : options.scan_id);
      if (p.drift.moved) p.warnings.push_back("drift watch: " + p.drift.sentence + ": recalibrate the sensor");
    }
  }
  return p;
}

namespace {

// An estimate whose object origin lies outside the bin's box (5 cm of slack, a rim as
// high as the bin is deep) is a pose in the wrong units or frame, or of a part outside
// the bin: skipped, with a warning, never planned on.
std::vector<bool> estimates_outside_bin(const BinGeometry& bin, const PickScene& scene,
                                        const std::vector<ObjectPose>& estimates, std::vector<std::string>* warnings) {
  constexpr double kSlack = 0.05;
  std::vector<bool> outside(estimates.size(), false);
  const Pose bin_from_base = bin.base_from_bin.inverse();
  for (size_t i = 0; i < estimates.size(); ++i) {
    const Pose base_from_object = estimates[i].base_from_object(scene.base_from_sensor);
    const Eigen::Vector3d b = bin_from_base * base_from_object.translation();
    const bool in = b.allFinite() && std::abs(b.x()) <= bin.inner_size.x() / 2 + kSlack &&
                    std::abs(b.y()) <= bin.inner_size.y() / 2 + kSlack && b.z() >= -kSlack &&
                    b.z() <= 2 * bin.inner_size.z() + kSlack;
    if (in) continue;
    outside[i] = true;
    char buf[200];
    std::snprintf(buf, sizeof buf, "estimate %zu (%s) lies outside the bin, at (%.4g, %.4g, %.4g) m in the bin frame: skipped",
                  i, estimates[i].object.c_str(), b.x(), b.y(), b.z());
    warnings->push_back(buf);
  }
  return outside;
}

// The candidates of one plan: every estimate of a known object, filtered on demand
// (once each), and handed out in the object ranking's order. The filter of candidate k
// runs in its own pick world (the target cleared for the tool); the planner plans in
// the same world with the same scratch.
class CandidateRanking {
 public:
  using ObjectOf = ObjectLookup;

  CandidateRanking(const ObjectOf& object_of, const PickPlannerOptions& options, const RobotBodies& robot,
                   const PickScene& scene, const std::vector<ObjectPose>& estimates, const JointVector& start,
                   const MotionOptions& motion, const std::vector<bool>& skip, std::vector<PickCandidate>* candidates,
                   double* filter_ms)
      : options_(&options), robot_(&robot), scene_(&scene),
        world_(scene.world.with_static_clearance(fixture_clearance(motion.resolution_m))), start_(start),
        motion_(&motion), cand_(candidates), filter_ms_(filter_ms) {
    for (size_t i = 0; i < estimates.size(); ++i) {
      const ObjectModel* object = object_of.model(estimates[i].object);
      if (object == nullptr || skip[i]) continue;
      PickCandidate c;
      c.estimate_index = static_cast<int>(i);
      c.object = estimates[i].object;
      c.score = estimates[i].score;
      c.base_from_object = estimates[i].base_from_object(scene.base_from_sensor);
      c.pose_class = pose_class(c.base_from_object);
      State st;
      st.object = object;
      st.carried = object_of.carried(estimates[i].object);
      st.policy = object_of.policy(estimates[i].object);
      // The value's bound before filtering: the object's best grasp from above (step 1
      // of the filter, a few products per grasp), feasible or not.
      double best = 0;
      for (size_t g = 0; g < object->grasps.grasps.size(); ++g) {
        const Grasp& grasp = object->grasps.grasps[g];
        if (!from_above(c.base_from_object * grasp.object_from_tcp, grasp, options.filter.cone_deg)) continue;
        best = std::max(best, success_of(st, g, c.pose_class));
      }
      st.bound = value_of(best, c.score);
      cand_->push_back(std::move(c));
      state_.push_back(std::move(st));
    }
    ranked_.assign(cand_->size(), false);
  }

  size_t size() const { return cand_->size(); }
  const GraspFilterResult& filtered(size_t k) const { return state_[k].filtered; }
  // The other symmetric variants of candidate k's feasible grasp f (GraspFilter::other_variants).
  std::vector<FeasibleGrasp> other_variants(size_t k, const FeasibleGrasp& f) {
    GraspFilterOptions fo = options_->filter;
    fo.reference = start_;
    return GraspFilter(*robot_, fo).other_variants(*state_[k].object, (*cand_)[k].base_from_object, f, *state_[k].scratch);
  }
  RobotScratch& scratch(size_t k) { return *state_[k].scratch; }
  // Omega(p) of candidate k as its policy sees it (after filter(k)): the feasible grasps
  // in the filter's order, with their priorities and the candidate's pose class.
  SelectionContext selection(size_t k) const { return context_of(state_[k], (*cand_)[k].pose_class); }
  // Omega(p) of candidate k (once), and whether the part can come out at all. The way
  // out is the same for every grasp (straight up by lift_m), so it is checked first: a
  // part under a neighbour or a lip costs no grasp filter and no copy of the map.
  void filter(size_t k) {
    PickCandidate& c = (*cand_)[k];
    State& st = state_[k];
    if (c.filtered) return;
    const Clock::time_point t0 = Clock::now();
    c.filtered = true;
    std::string hit;
    const std::string pose_bad = pose_problem(robot_->cell().bin, c.base_from_object);
    if (!pose_bad.empty()) {
      c.status = PlanStatus::kNoFeasibleGrasp;
      c.filter_message = pose_bad;
      st.filtered.status = GraspFilterStatus::kInvalidPose;
      st.filtered.message = pose_bad;
    } else if (st.carried != nullptr &&
               !part_sweep_free(k, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, motion_->lift_m), &hit)) {
      c.status = PlanStatus::kRetreatBlockedByPart;
      char buf[160];
      std::snprintf(buf, sizeof buf, "the part cannot be lifted straight up by %.3f m: it would hit ", motion_->lift_m);
      c.filter_message = buf + hit;
      st.filtered.status = GraspFilterStatus::kNoneFeasible;
      st.filtered.message = c.filter_message;
    } else {
      st.world = std::make_unique<CollisionWorld>(
          make_pick_world(world_, *st.object, c.base_from_object, options_->target_padding_m));
      st.scratch = std::make_unique<RobotScratch>(*robot_, *st.world);
      GraspFilterOptions fo = options_->filter;
      fo.reference = start_;
      st.filtered = GraspFilter(*robot_, fo).filter(*st.object, c.base_from_object, *st.scratch);
      if (st.filtered.feasible.empty()) {
        c.status = PlanStatus::kNoFeasibleGrasp;
        c.filter_message = st.filtered.message.empty() ? std::string("no feasible grasp: ") + to_string(st.filtered.status)
                                                       : st.filtered.message;
      }
    }
    c.feasible_grasps = static_cast<int>(st.filtered.feasible.size());
    if (c.feasible_grasps == 0) release(k);  // never planned
    for (const FeasibleGrasp& f : st.filtered.feasible) {
      st.selection.push_back({f.grasp_index, st.object->grasps.grasps[static_cast<size_t>(f.grasp_index)].priority});
    }
    c.best_success = feasible_success(st, c.pose_class);
    c.value = value_of(c.best_success, c.score);
    c.filter_ms = ms_between(t0, Clock::now());
    *filter_ms_ += c.filter_ms;
  }

  // The next candidate to try (one with feasible grasps), or -1: none left, or
  // `stop()` said so before a filter. A custom chooser sees every candidate filtered; a
  // built-in order filters lazily: the best filtered candidate is next once no
  // unfiltered one's bound ranks before it, which is the order filtering all would give.
  int next(const std::function<bool()>& stop) {
    if (last_taken_ >= 0) release(static_cast<size_t>(last_taken_));  // planned, and done with
    if (options_->choose_object) {
      if (!chosen_) {
        for (size_t k = 0; k < size(); ++k) filter(k);
        order_ = options_->choose_object(*cand_);
        for (int k : order_) {
          if (k < 0 || k >= static_cast<int>(size())) {
            throw InputError("object chooser", "candidate " + std::to_string(k),
                             "out of range (" + std::to_string(size()) + " candidates)");
          }
        }
        chosen_ = true;
      }
      while (next_chosen_ < order_.size()) {
        const size_t k = static_cast<size_t>(order_[next_chosen_++]);
        if (ranked_[k] || (*cand_)[k].feasible_grasps == 0) continue;
        return take(k);
      }
      return -1;
    }
    const std::vector<PickCandidate>& c = *cand_;
    for (;;) {
      int best = -1, open = -1;
      for (size_t k = 0; k < size(); ++k) {
        if (ranked_[k]) continue;
        if (c[k].filtered) {
          if (c[k].feasible_grasps > 0 && (best < 0 || before(c[k].value, c[k], c[best].value, c[best]))) best = int(k);
        } else if (open < 0 || before(state_[k].bound, c[k], state_[open].bound, c[open])) {
          open = static_cast<int>(k);
        }
      }
      if (best >= 0 && (open < 0 || !before(state_[open].bound, c[open], c[best].value, c[best]))) {
        return take(static_cast<size_t>(best));
      }
      if (open < 0 || stop()) return -1;
      filter(static_cast<size_t>(open));
    }
  }

  // The part's carried shape (null: not modelled).
  const std::shared_ptr<const BodySet>& carried(size_t k) const { return state_[k].carried; }

  // The part moved from where it lies by `from` to `to` in a straight line, at the
  // workspace resolution, against the map cleared of it with room for the estimate's
  // error, the bin and the static geometry; *hit (when given) names what it hits.
  // A sweep within the straight lift's box (the check of every estimate's way out) is
  // checked in a copy of the map's blocks around that box (BinMap::without_object in a
  // window: the same answer for shapes inside it, for a fraction of a full copy's cost);
  // any other sweep (a tilted retreat's) in a full copy.
  bool part_sweep_free(size_t k, const Eigen::Vector3d& from, const Eigen::Vector3d& to, std::string* hit) {
    State& st = state_[k];
    if (st.carried == nullptr) return true;
    const PickCandidate& c = (*cand_)[k];
    const BinMap& map = scene_->world.map();
    const Pose bin_from_base = map.bin().base_from_bin.inverse();
    if (st.part_box_in_bin.isEmpty()) {
      // The part's vertices' box, one voxel wider: the carried shape lies inside the
      // part's mesh box, so no voxel outside this box can touch it.
      const Pose bin_from_part = bin_from_base * c.base_from_object;
      for (const Eigen::Vector3d& v : st.object->mesh->vertices) st.part_box_in_bin.extend(bin_from_part * v);
      const Eigen::Vector3d pad = Eigen::Vector3d::Constant(map.resolution());
      st.part_box_in_bin = Eigen::AlignedBox3d(st.part_box_in_bin.min() - pad, st.part_box_in_bin.max() + pad);
    }
    // The part's box over its straight moves (base frame) from `a` to `b`, in the bin frame.
    const auto swept = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      const Eigen::Matrix3d r = bin_from_base.linear();
      return st.part_box_in_bin.translated(r * a).merged(st.part_box_in_bin.translated(r * b));
    };
    const Eigen::AlignedBox3d lift = swept(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, motion_->lift_m));
    const CollisionWorld* world = nullptr;
    if (lift.contains(swept(from, to))) {
      if (!st.lift_world) {
        st.lift_world = std::make_unique<CollisionWorld>(world_.with_target_map(
            map.without_object(*st.object->mesh, c.base_from_object, options_->carried_part_clearance_m, lift)));
      }
      world = st.lift_world.get();
    } else {
      if (!st.carried_world) {
        st.carried_world = std::make_unique<CollisionWorld>(
            make_pick_world(world_, *st.object, c.base_from_object, options_->carried_part_clearance_m));
      }
      world = st.carried_world.get();
    }
    CollisionScratch scratch(*world, *st.carried);
    const int steps = std::max(1, static_cast<int>(std::ceil((to - from).norm() / motion_->resolution_m)));
    std::vector<Pose> pose(1, c.base_from_object);
    const std::vector<uint32_t> flags{kBodyTouchesTarget};
    for (int s = 0; s <= steps; ++s) {
      const Eigen::Vector3d by = from + (to - from) * (static_cast<double>(s) / steps);
      if (s == 0 && by.isZero()) continue;  // where it lies
      pose[0].translation() = c.base_from_object.translation() + by;
      CollisionReport report;
      if (scratch.collides(pose, flags, hit ? &report : nullptr)) {
        if (hit) {
          *hit = report.contacts.empty() ? std::string("something") : report.contacts.front().obstacle_name;
          char buf[64];
          std::snprintf(buf, sizeof buf, " after %.0f mm", 1000.0 * by.norm());
          *hit += buf;
        }
        return false;
      }
    }
    return true;
  }

 private:
  struct State {
    const ObjectModel* object = nullptr;
    std::shared_ptr<const BodySet> carried;  // the part's carried shape, or null
    std::unique_ptr<CollisionWorld> world;
    std::unique_ptr<RobotScratch> scratch;
    std::unique_ptr<CollisionWorld> lift_world;     // the part's own world around its lift, at its first sweep
    std::unique_ptr<CollisionWorld> carried_world;  // the part's own world, at its first sweep beyond the lift
    Eigen::AlignedBox3d part_box_in_bin;            // the part's mesh box where it lies; empty until a sweep
    GraspFilterResult filtered;
    std::vector<SelectionCandidate> selection;  // the feasible grasps with their priorities, for the policy
    double bound = 0;  // an upper bound of the value before filtering
    const SelectionPolicy* policy = nullptr;  // the object's policy in force
  };

  // What the object order ranks a grasp by: what the policy in force has learned of it
  // where it has (SelectionPolicy::learned_success), else expected_success().
  double success_of(const State& st, size_t grasp, const std::string& pose_class) const {
    if (st.policy != nullptr) {
      if (const std::optional<double> learned = st.policy->learned_success(static_cast<int>(grasp))) return *learned;
    }
    return expected_success(st.object->grasps, grasp, pose_class, options_->policy_options);
  }

  // A filtered part's success: what the policy in force has learned of the grasp it
  // would try first (SelectionPolicy::learned_success_of_choice), else the highest
  // success_of() among the feasible grasps; 0 for none. Never above the bound's.
  double feasible_success(const State& st, const std::string& pose_class) const {
    if (st.policy != nullptr && !st.selection.empty()) {
      if (const std::optional<double> learned = st.policy->learned_success_of_choice(context_of(st, pose_class))) {
        return *learned;
      }
    }
    double best = 0;
    for (const SelectionCandidate& s : st.selection) {
      best = std::max(best, success_of(st, static_cast<size_t>(s.grasp), pose_class));
    }
    return best;
  }
  static SelectionContext context_of(const State& st, const std::string& pose_class) {
    SelectionContext context(st.selection);
    context.pose_class = pose_class;
    return context;
  }

  double value_of(double success, double score) const {
    return options_->object_order == ObjectOrder::kScore ? score : success * score;
  }
  // The lexicographic rank key: value, then score, then estimate order.
  static bool before(double value_a, const PickCandidate& a, double value_b, const PickCandidate& b) {
    if (value_a != value_b) return value_a > value_b;
    if (a.score != b.score) return a.score > b.score;
    return a.estimate_index < b.estimate_index;
  }
  int take(size_t k) {
    ranked_[k] = true;
    (*cand_)[k].rank = taken_++;
    last_taken_ = static_cast<int>(k);
    return static_cast<int>(k);
  }
  // A candidate's worlds are copies of the scene's map (megabytes each): they are
  // dropped as soon as the candidate is known not to be planned again, so that a scan
  // with many estimates keeps few copies alive and their buffers are reused.
  void release(size_t k) {
    State& st = state_[k];
    st.scratch.reset();
    st.world.reset();
    st.lift_world.reset();
    st.carried_world.reset();
  }

  const PickPlannerOptions* options_;
  const RobotBodies* robot_;
  const PickScene* scene_;
  CollisionWorld world_;  // the scene's, its fixtures grown by fixture_clearance: every pick world's base
  JointVector start_;
  const MotionOptions* motion_;
  std::vector<PickCandidate>* cand_;
  double* filter_ms_;
  std::vector<State> state_;
  std::vector<bool> ranked_;
  std::vector<int> order_;
  size_t next_chosen_ = 0;
  bool chosen_ = false;
  int taken_ = 0;
  int last_taken_ = -1;
};

}  // namespace

const char* to_string(ObjectOrder order) {
  switch (order) {
    case ObjectOrder::kExpectedSuccess: return "expected_success";
    case ObjectOrder::kScore: return "score";
  }
  return "?";
}

ObjectOrder object_order_from_string(const std::string& name) {
  for (ObjectOrder o : {ObjectOrder::kExpectedSuccess, ObjectOrder::kScore}) {
    if (name == to_string(o)) return o;
  }
  throw InputError("--object-order", name, "unknown object order (known: expected_success, score)");
}

double expected_success(const GraspDatabase& db, size_t i, const std::string& pose_class,
                        const SelectionPolicyOptions& options) {
  const Grasp& g = db.grasps[i];
  const auto c = g.class_success_estimates.find(pose_class);
  if (c != g.class_success_estimates.end()) return c->second;
  return assumed_success(db, i, options);
}

void PlanOptions::validate() const {
  for (const auto& [v, field] : {std::pair{budget_ms, "budget_ms"}, std::pair{grasp_budget_ms, "grasp_budget_ms"}}) {
    if (!(v >= 0) || !(v <= kMaxBudgetMs)) {
      char range[64];
      std::snprintf(range, sizeof range, "must be a number of milliseconds in [0, %g]", kMaxBudgetMs);
      throw InputError("plan options", field, range);
    }
  }
  if (max_grasps < 0) throw InputError("plan options", "max_grasps", "must be >= 0 (0: all)");
  if (max_candidates < 0) throw InputError("plan options", "max_candidates", "must be >= 0 (0: all)");
  motion.validate();
}

PickPlan PickPlanner::plan(const PickScene& scene, const std::vector<ObjectPose>& estimates,
                           const PlanOptions& options) const {
  options.validate();
  const Impl& im = *impl_;
  // The objects in force when the plan starts serve it to its end, whatever
  // set_grasp_database does meanwhile.
  const std::shared_ptr<const PlannerObjects> objects = im.objects_in_force();
  const Clock::time_point t0 = Clock::now();
  PickPlan out;
  auto elapsed_ms = [&] { return ms_between(t0, Clock::now()); };
  auto cancelled = [&] { return options.cancel != nullptr && options.cancel->load(std::memory_order_relaxed); };
  auto checks_spent = [&] { return options.check_budget > 0 && out.state_checks >= options.check_budget; };
  auto spent = [&] { return elapsed_ms() >= options.budget_ms || checks_spent(); };
  const bool static_world = has_the_cells_fixed_geometry(scene.world, im.cell);
  auto finish = [&](PlanStatus status, std::string message) {
    out.status = status;
    out.message = std::move(message);
    out.timings.total_ms = elapsed_ms();
    out.priority_set = objects->priority_set(out.object);
    return out;
  };
  out.scan_id = options.scan_id;
  out.estimates = static_cast<int>(estimates.size());
  out.warnings = scene.check.warnings;
  // A scan in the wrong units or frame still builds a map; planning into it would solve
  // picks of parts that are not there.
  if (!scene.check.plannable()) {
    return finish(scene.check.verdict == ScanCheck::Verdict::kOutOfRange ? PlanStatus::kScanOutOfRange
                                                                         : PlanStatus::kNoPointsInBin,
                  scene.check.problem);
  }
  const std::vector<bool> outside = estimates_outside_bin(im.cell.bin, scene, estimates, &out.warnings);
  CandidateRanking ranking(objects->lookup(), im.options, *im.robot, scene, estimates, im.start_or_default(options.start),
                           options.motion, outside, &out.candidates, &out.timings.filter_ms);
  if (ranking.size() == 0) {
    return finish(PlanStatus::kNoObject, estimates.empty()              ? "no pose estimates"
                                         : out.warnings.empty()        ? "no estimate of a known object"
                                                                       : "no usable estimate: " + out.warnings.back());
  }
  const JointVector start = im.start_or_default(options.start);
  const std::vector<PickCandidate>& cand = out.candidates;

  // Per candidate, its feasible grasps in the selection policy's order, each planned
  // until one is solved or the pick's budget is spent.
  std::mt19937_64 rng(options.motion.seed);
  int candidates_tried = 0;
  bool stopped = false;  // by the budget, the grasp limit or cancellation
  while (!stopped) {
    if (options.max_candidates > 0 && candidates_tried >= options.max_candidates) break;
    const int k = ranking.next([&] { return cancelled() || spent(); });
    if (k < 0) {
      stopped = cancelled() || spent();
      break;
    }
    ++candidates_tried;
    PickCandidate& c = out.candidates[static_cast<size_t>(k)];
    const GraspFilterResult& filtered = ranking.filtered(static_cast<size_t>(k));
    RobotScratch& scratch = ranking.scratch(static_cast<size_t>(k));
    const size_t oi = static_cast<size_t>(objects->index(c.object));
    const ObjectModel& object = objects->models[oi];
    out.estimate_index = c.estimate_index;
    out.object = c.object;
    out.base_from_object = c.base_from_object;
    out.feasible_grasps = c.feasible_grasps;

    std::vector<CandidateGrasp> omega;
    std::map<int, size_t> feasible_of;
    for (size_t i = 0; i < filtered.feasible.size(); ++i) {
      const int g = filtered.feasible[i].grasp_index;
      const Grasp& grasp = object.grasps.grasps[static_cast<size_t>(g)];
      omega.push_back({grasp.id, grasp.priority});
      feasible_of[g] = i;
    }
    const SelectionPolicy& policy = *objects->policies[oi];
    const std::vector<int> order = policy.order(ranking.selection(static_cast<size_t>(k)), rng);
    // The kept ways to the place of this part from this start: the same for its grasps.
    std::optional<JointVector> place = options.motion.place;
    if (!place && im.cell.place) place = im.cell.place->joints;
    std::vector<std::shared_ptr<const std::vector<JointVector>>> ways = options.motion.place_via;
    if (place && ways.empty() && options.place_via_kept_way) ways = im.place_ways(*objects, object.name, *place, start);

    for (size_t j = 0; j < order.size(); ++j) {
      const int position = static_cast<int>(out.tried.size());
      if (options.max_grasps > 0 && position >= options.max_grasps) {
        stopped = true;
        break;
      }
      const double left = options.budget_ms - elapsed_ms();
      if (cancelled() || left <= 0 || checks_spent()) {
        stopped = true;
        break;
      }
      const FeasibleGrasp& f = filtered.feasible[feasible_of.at(order[j])];
      const Grasp& grasp = object.grasps.grasps[static_cast<size_t>(f.grasp_index)];
      MotionOptions mo = options.motion;
      mo.seed = options.motion.seed + static_cast<std::uint64_t>(position);  // a fixed seed per position in the pick
      mo.cancel = options.cancel;
      mo.approach_cone_deg = im.options.filter.cone_deg;
      mo.carried_free = [&ranking, k](const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
        return ranking.part_sweep_free(static_cast<size_t>(k), from, to, nullptr);
      };
      mo.place = place;
      mo.place_via = ways;
      if (!mo.roadmap && options.use_roadmap) mo.roadmap = im.roadmap;
      mo.carried = ranking.carried(static_cast<size_t>(k));
      mo.base_from_part = c.base_from_object;
      mo.max_state_checks = options.grasp_check_budget;
      if (options.check_budget > 0) {
        const std::size_t rest = options.check_budget - out.state_checks;
        mo.max_state_checks = mo.max_state_checks > 0 ? std::min(mo.max_state_checks, rest) : rest;
      }
      // The part's own way out was checked with the filter (CandidateRanking::filter).
      const double grasp_ms = std::min(options.grasp_budget_ms, left);
      const auto account = [&out](const GraspPlan& p) {
        out.state_checks += p.state_checks;
        out.timings.plan_ms += p.timings.approach_ms + p.timings.plan_ms + p.timings.simplify_ms;
        out.timings.validate_ms += p.timings.validate_ms;
      };
      GraspPlan gp = im.planner->plan(grasp, f, start, scratch, mo, grasp_ms);
      account(gp);
      // Blocked with this turn of the gripper: its other symmetric turns (TcpInfo::variants)
      // within what is left of the grasp's budget. One attempt: it is the same grasp.
      const FeasibleGrasp* used = &f;
      std::vector<FeasibleGrasp> turns;
      if (mo.approach_search && turn_may_help(gp.status)) {
        const Clock::time_point tf = Clock::now();
        turns = ranking.other_variants(static_cast<size_t>(k), f);
        out.timings.filter_ms += ms_between(tf, Clock::now());
        std::size_t checks = gp.state_checks;
        double spent_ms = gp.timings.total_ms;
        int tried = 0;
        for (const FeasibleGrasp& v : turns) {
          MotionOptions mv = mo;
          if (mo.max_state_checks > 0) {
            if (checks >= mo.max_state_checks) break;
            mv.max_state_checks = mo.max_state_checks - checks;
          }
          if (grasp_ms - spent_ms <= 0 || cancelled()) break;
          GraspPlan turned = im.planner->plan(grasp, v, start, scratch, mv, grasp_ms - spent_ms);
          account(turned);
          ++tried;
          checks += turned.state_checks;
          spent_ms += turned.timings.total_ms;
          if (turned.status == PlanStatus::kSolved || turned.status == PlanStatus::kCancelled) {
            turned.message = fmt_turn(v.variant_angle_rad) + turned.message;
            gp = std::move(turned);
            used = &v;
            break;
          }
        }
        if (used == &f && tried > 0) gp.message += "; " + std::to_string(tried) + " other turns of the gripper blocked too";
        gp.state_checks = checks;
        gp.timings.total_ms = spent_ms;
      }
      if (gp.status == PlanStatus::kCancelled) {
        stopped = true;  // not an attempt: the grasp was not judged
        break;
      }
      ++c.grasps_tried;
      c.status = gp.status;

      GraspTry t;
      t.candidate = k;
      t.grasp_index = f.grasp_index;
      t.grasp_id = grasp.id;
      t.priority = grasp.priority;
      t.status = gp.status;
      t.message = gp.message;
      t.direct = gp.direct;
      t.plan_ms = gp.timings.total_ms;
      t.state_checks = gp.state_checks;
      out.tried.push_back(t);

      AttemptRecord a;
      a.cell = im.cell.name;
      a.object = object.name;
      a.base_from_object = c.base_from_object;
      a.pose_score = c.score;
      a.candidates = omega;
      a.grasp_id = grasp.id;
      a.policy = policy.name();
      a.priority_set = object.grasps.priority_set;
      a.planning_status = to_string(gp.status);
      a.planning_time_ms = gp.timings.total_ms;
      a.success = false;
      a.failure_reason = failure_reason(gp.status);
      a.notes = gp.message;
      Trajectory whole = std::move(gp.trajectory);  // empty unless solved
      if (gp.status == PlanStatus::kSolved && mo.place) {
        // The way back to the start: the same for every grasp, so a failure is the
        // cell's, not the grasp's (no attempt).
        std::string why;
        const Clock::time_point tr0 = Clock::now();
        const PlanStatus rs = im.plan_return(*mo.place, start, scratch, mo,
                                             std::min(options.grasp_budget_ms, options.budget_ms - elapsed_ms()),
                                             static_world, &whole, &out.return_kept, &out.state_checks, &why);
        out.timings.plan_ms += ms_between(tr0, Clock::now());
        if (rs != PlanStatus::kSolved) {
          out.tried.pop_back();  // not the grasp's failure: no attempt
          --c.grasps_tried;
          c.status = PlanStatus::kNoPath;
          return finish(rs == PlanStatus::kCancelled || rs == PlanStatus::kTimeout ? rs : PlanStatus::kNoPath,
                        "grasp " + grasp.id + " solved, but the way back from the place position was not: " + why);
        }
      }
      if (gp.status == PlanStatus::kSolved) {
        a.motion_time_s = whole.duration();
        out.attempts.push_back(a);
        out.executed_attempt = static_cast<int>(out.attempts.size()) - 1;
        out.grasp_index = used->grasp_index;
        out.grasp_id = grasp.id;
        out.variant = used->variant;
        out.motion_time_s = whole.duration();
        out.path_length_rad = whole.path_length();
        out.trajectory = std::move(whole);
        out.direct = gp.direct;
        out.transfer_from_above = gp.transfer_from_above;
        out.transfer_roadmap = gp.transfer_roadmap;
        out.place_direct = gp.place_direct;
        out.place_via = gp.place_via;
        out.place_up = gp.place_up;
        out.place_roadmap = gp.place_roadmap;
        out.segments_replanned = gp.segments_replanned;
        return finish(PlanStatus::kSolved, "estimate " + std::to_string(c.estimate_index) + ", grasp " + grasp.id + ": " +
                                               gp.message);
      }
      out.attempts.push_back(a);
    }
  }

  const std::string tally = std::to_string(candidates_tried) + " of " + std::to_string(cand.size()) +
                            " estimates tried, " + std::to_string(out.tried.size()) + " grasps planned, none solved";
  if (cancelled()) return finish(PlanStatus::kCancelled, "cancelled: " + tally);
  if (candidates_tried == 0 && !stopped) {
    int buried = 0;
    std::string why;
    for (const PickCandidate& c : cand) {
      buried += c.status == PlanStatus::kRetreatBlockedByPart ? 1 : 0;
      if (c.filtered && why.empty()) why = c.filter_message;
    }
    return finish(PlanStatus::kNoFeasibleGrasp, "no feasible grasp for any of " + std::to_string(cand.size()) +
                                                    " estimates (" + std::to_string(buried) +
                                                    " cannot be lifted out; first: " + why + ")");
  }
  if (out.tried.empty()) return finish(PlanStatus::kTimeout, "the pick's budget was spent before any grasp was planned");
  const PlanStatus last = out.tried.back().status;
  return finish(stopped ? PlanStatus::kTimeout : last, tally + (stopped ? " (budget spent)" : ""));
}

std::vector<PickCandidate> PickPlanner::rank(const PickScene& scene, const std::vector<ObjectPose>& estimates,
                                             const PlanOptions& options) const {
  const Impl& im = *impl_;
  const std::shared_ptr<const PlannerObjects> objects = im.objects_in_force();
  std::vector<PickCandidate> out;
  if (!scene.check.plannable()) return out;
  double filter_ms = 0;
  std::vector<std::string> warnings;
  const std::vector<bool> outside = estimates_outside_bin(im.cell.bin, scene, estimates, &warnings);
  CandidateRanking ranking(objects->lookup(), im.options, *im.robot, scene, estimates, im.start_or_default(options.start),
                           options.motion, outside, &out, &filter_ms);
  for (size_t k = 0; k < ranking.size(); ++k) ranking.filter(k);
  while (ranking.next([] { return false; }) >= 0) {
  }
  return out;
}

CarriedPart PickPlanner::carried_part(const PickPlan& plan) const {
  const int grasp_at = plan.trajectory.stage_begin(TrajectoryStage::kRetreat);
  if (plan.status != PlanStatus::kSolved || grasp_at < 0) return CarriedPart{};
  const std::shared_ptr<const PlannerObjects> objects = impl_->objects_in_force();
  const int oi = objects->index(plan.object);
  return grasped_part(impl_->cell, oi < 0 ? nullptr : objects->carried[static_cast<size_t>(oi)],
                      plan.trajectory.waypoints[static_cast<size_t>(grasp_at)], plan.base_from_object);
}

std::vector<std::shared_ptr<const std::vector<JointVector>>> PickPlanner::place_ways(const std::string& object,
                                                                                   const JointVector& start) const {
  const Impl& im = *impl_;
  if (!im.cell.place) return {};
  return im.place_ways(*im.objects_in_force(), object, im.cell.place->joints, start);
}

PickRecord PickPlanner::pick_record(const PickPlan& plan, const PickOutcome& outcome) const {
  const bool executed = plan.status == PlanStatus::kSolved;
  PickRecord r;
  r.cell = impl_->cell.name;
  r.scan = plan.scan_id;
  r.object = plan.object;
  r.priority_set = plan.priority_set;  // the set the plan was made with
  r.estimates = plan.estimates;
  for (const PickCandidate& c : plan.candidates) r.candidates_tried += c.rank >= 0 ? 1 : 0;
  r.attempts = static_cast<int>(plan.attempts.size());
  r.status = to_string(plan.status);
  r.executed = executed;
  r.success = executed && outcome.success;
  r.reason = r.success ? FailureReason::None : executed ? outcome.reason : failure_reason(plan.status);
  const CycleInfo& cycle = impl_->cell.cycle;
  r.scan_s = cycle.scan_s;
  r.plan_s = plan.timings.total_ms / 1000.0;
  r.motion_s = executed ? plan.motion_time_s : 0;
  r.cycle_s = r.scan_s + r.plan_s + r.motion_s + (executed ? cycle.overhead_s : 0);
  r.notes = executed ? outcome.notes : plan.message;
  return r;
}

std::vector<AttemptRecord> PickPlanner::report(const PickPlan& plan, const PickOutcome& outcome) {
  if (outcome.success && (plan.status != PlanStatus::kSolved || plan.executed_attempt < 0)) {
    throw InputError("pick report", "success",
                     std::string("a success reported for a plan that was not solved (status ") + to_string(plan.status) +
                         "): nothing was executed");
  }
  std::vector<AttemptRecord> records = plan.attempts;
  if (plan.executed_attempt >= 0 && plan.executed_attempt < static_cast<int>(records.size())) {
    AttemptRecord& a = records[static_cast<size_t>(plan.executed_attempt)];
    a.success = outcome.success;
    a.failure_reason = outcome.success ? FailureReason::None : outcome.reason;
    if (!outcome.notes.empty()) a.notes = a.notes.empty() ? outcome.notes : a.notes + "; " + outcome.notes;
  }
  const std::lock_guard<std::mutex> lock(impl_->report_mutex);
  // The policies in force learn, by grasp id: a plan made before set_grasp_database
  // reports into the new set's policy, whose grasps may be ordered differently.
  const std::shared_ptr<const PlannerObjects> objects = impl_->objects_in_force();
  for (size_t i = 0; i < records.size(); ++i) {
    const int oi = objects->index(records[i].object);
    if (oi >= 0 && i < plan.tried.size()) {
      const int g = objects->models[static_cast<size_t>(oi)].grasps.index_of(records[i].grasp_id);
      if (g >= 0) objects->policies[static_cast<size_t>(oi)]->observe(g, records[i].success);
    }
    if (impl_->options.recorder) impl_->options.recorder(records[i]);
  }
  if (impl_->options.pick_recorder) impl_->options.pick_recorder(pick_record(plan, outcome), records);
  return records;
}

}  // namespace binpick
