// State and motion validity for the planner: joint limits and RobotScratch collision
// checks, with straight joint-space motions checked at the workspace resolution
// (sweep_bounds.h). One per plan; it is called from the planning thread with that
// thread's RobotScratch, and is thread-safe for the threads OMPL starts itself (PRM's
// solve checks goal states on a thread of its own while the caller grows the roadmap):
// each other thread gets a scratch of its own, and the counters are atomic.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "binpick/grasping/robot_bodies.h"
#include "planning/sweep_bounds.h"

namespace binpick::planning_internal {

class MotionChecker {
 public:
  MotionChecker(RobotScratch& scratch, const KinematicChain& chain, const std::vector<double>& joint_radius,
                double resolution_m)
      : scratch_(&scratch), owner_(std::this_thread::get_id()), chain_(&chain), radius_(&joint_radius),
        resolution_(resolution_m) {}

  const KinematicChain& chain() const { return *chain_; }

  // Within limits and collision-free (touch_target: the tool may touch the target).
  bool valid(const JointVector& q, bool touch_target = false) {
    states_.fetch_add(1, std::memory_order_relaxed);
    if (!chain_->within_limits(q)) return false;
    return !scratch().in_collision(q, touch_target || holding_);
  }

  // From now on (until hold(false)) the gripper holds the target: the tool may touch
  // its place in the map, and `part` (nullptr: not modelled) is checked with the robot
  // in every thread's scratch, with motions checked at steps that bound its points'
  // motion too (part_radius: carried_radius of it). Call it from the planning thread
  // between OMPL runs.
  void hold(bool holding, const CarriedPart* part = nullptr, const std::vector<double>& part_radius = {}) {
    holding_ = holding;
    held_radius_.clear();
    if (holding && part_radius.size() == radius_->size()) {
      held_radius_ = *radius_;
      for (size_t i = 0; i < held_radius_.size(); ++i) held_radius_[i] = std::max(held_radius_[i], part_radius[i]);
    }
    const CarriedPart* p = holding ? part : nullptr;
    scratch_->carry(p);
    const std::lock_guard<std::mutex> lock(others_mutex_);
    for (auto& [id, s] : others_) s->carry(p);
  }

  // sum_i r_i |dq_i|: no robot point (nor a held part's) moves further along a -> b.
  double sweep(const JointVector& a, const JointVector& b) const {
    return sweep_distance(holding_ && !held_radius_.empty() ? held_radius_ : *radius_, a, b);
  }
  // The workspace resolution motions are checked at; set it from the planning thread
  // between OMPL runs.
  double resolution() const { return resolution_; }
  void set_resolution(double resolution_m) { resolution_ = resolution_m; }
  int steps(const JointVector& a, const JointVector& b) const {
    return std::max(1, static_cast<int>(std::ceil(sweep(a, b) / resolution_)));
  }

  // True when every configuration at k/n along a -> b, k = 1..n, is valid (a itself is
  // assumed checked). On failure *last_valid is the fraction of the last valid one, and
  // the configurations are checked in order from a; without last_valid they are checked
  // coarse to fine (b, then the odd multiples of the largest power of two below n, then
  // of each smaller one), which meets an obstacle across the motion after a few checks
  // instead of after every configuration before it. The verdict is the same either way.
  bool motion(const JointVector& a, const JointVector& b, bool touch_target = false, double* last_valid = nullptr) {
    motions_.fetch_add(1, std::memory_order_relaxed);
    const int n = steps(a, b);
    const JointVector d = b - a;
    auto valid_at = [&](int k) { return valid(a + d * (static_cast<double>(k) / n), touch_target); };
    if (last_valid) {
      for (int k = 1; k <= n; ++k) {
        if (!valid_at(k)) {
          *last_valid = static_cast<double>(k - 1) / n;
          return false;
        }
      }
      return true;
    }
    if (!valid_at(n)) return false;
    int stride = 1;
    while (stride * 2 < n) stride *= 2;
    for (; stride >= 1; stride /= 2) {
      for (int k = stride; k < n; k += 2 * stride) {
        if (!valid_at(k)) return false;
      }
    }
    return true;
  }

  size_t states() const { return states_.load(std::memory_order_relaxed); }
  size_t motions() const { return motions_.load(std::memory_order_relaxed); }
  // Scratches made for threads other than the planning thread (0 for most planners).
  size_t other_threads() const {
    const std::lock_guard<std::mutex> lock(others_mutex_);
    return others_.size();
  }

 private:
  // The calling thread's scratch: the planning thread's own, else one made for it.
  RobotScratch& scratch() {
    const std::thread::id me = std::this_thread::get_id();
    if (me == owner_) return *scratch_;
    const std::lock_guard<std::mutex> lock(others_mutex_);
    std::unique_ptr<RobotScratch>& s = others_[me];
    if (!s) s = std::make_unique<RobotScratch>(scratch_->fresh());
    return *s;
  }

  RobotScratch* scratch_;
  std::thread::id owner_;
  mutable std::mutex others_mutex_;
  std::map<std::thread::id, std::unique_ptr<RobotScratch>> others_;
  const KinematicChain* chain_;
  const std::vector<double>* radius_;
  double resolution_;
  bool holding_ = false;
  std::vector<double> held_radius_;  // with a held part: max(joint radius, the part's)
  std::atomic<size_t> states_{0}, motions_{0};
};

using Clock = std::chrono::steady_clock;

// The budget of one grasp's planning: a wall-clock deadline, when max_states > 0 a
// number of state checks of one MotionChecker, and an optional cancellation flag. The
// check budget depends only on what was searched, so a plan that stops on it is the
// same on a loaded machine as on an idle one; the deadline bounds the wall time
// whatever happens.
class Budget {
 public:
  Budget(Clock::time_point deadline, const MotionChecker& checker, std::size_t max_states,
         const std::atomic<bool>* cancel = nullptr)
      : deadline_(deadline), checker_(&checker), max_states_(max_states), cancel_(cancel) {}
  bool spent() const { return cancelled() || checks_spent() || Clock::now() >= deadline_; }
  bool cancelled() const { return cancel_ != nullptr && cancel_->load(std::memory_order_relaxed); }
  bool checks_spent() const { return max_states_ > 0 && checker_->states() >= max_states_; }
  double seconds_left() const { return std::chrono::duration<double>(deadline_ - Clock::now()).count(); }
  // Half of what is left of the time and of the checks, so that whatever runs within it
  // leaves the other half to what follows (the same cancel flag).
  Budget half_of_what_is_left() const {
    const Clock::time_point now = Clock::now();
    const Clock::time_point deadline = deadline_ > now ? now + (deadline_ - now) / 2 : deadline_;
    std::size_t max_states = max_states_;
    if (max_states_ > 0) {
      const std::size_t used = checker_->states();
      max_states = used >= max_states_ ? max_states_ : used + std::max<std::size_t>(1, (max_states_ - used) / 2);
    }
    return Budget(deadline, *checker_, max_states, cancel_);
  }

 private:
  Clock::time_point deadline_;
  const MotionChecker* checker_;
  std::size_t max_states_;
  const std::atomic<bool>* cancel_;
};

}  // namespace binpick::planning_internal
