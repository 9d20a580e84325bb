#include "planning/ompl_planning.h"

#include <algorithm>
#include <functional>
#include <map>
#include <mutex>
#include <unordered_set>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/samplers/informed/RejectionInfSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/est/ProjEST.h>
#include <ompl/geometric/planners/fmt/BFMT.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/pdst/PDST.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/LazyRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/TRRT.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/geometric/planners/stride/STRIDE.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace binpick::planning_internal {
namespace {

using PlannerFactory = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&)>;

template <class P>
PlannerFactory make() {
  return [](const ob::SpaceInformationPtr& si) { return std::make_shared<P>(si); };
}

const std::map<std::string, PlannerFactory>& factories() {
  static const std::map<std::string, PlannerFactory> f = {
      {"RRTConnect", make<og::RRTConnect>()}, {"RRT", make<og::RRT>()},
      {"RRTstar", make<og::RRTstar>()},       {"InformedRRTstar", make<og::InformedRRTstar>()},
      {"LazyRRT", make<og::LazyRRT>()},       {"TRRT", make<og::TRRT>()},
      {"BiTRRT", make<og::BiTRRT>()},         {"PRM", make<og::PRM>()},
      {"PRMstar", make<og::PRMstar>()},       {"LazyPRM", make<og::LazyPRM>()},
      {"LazyPRMstar", make<og::LazyPRMstar>()}, {"KPIECE1", make<og::KPIECE1>()},
      {"BKPIECE1", make<og::BKPIECE1>()},     {"LBKPIECE1", make<og::LBKPIECE1>()},
      {"EST", make<og::EST>()},               {"BiEST", make<og::BiEST>()},
      {"ProjEST", make<og::ProjEST>()},       {"SBL", make<og::SBL>()},
      {"STRIDE", make<og::STRIDE>()},         {"PDST", make<og::PDST>()},
      {"FMT", make<og::FMT>()},               {"BFMT", make<og::BFMT>()},
      {"BITstar", make<og::BITstar>()},       {"ABITstar", make<og::ABITstar>()},
      {"AITstar", make<og::AITstar>()},
  };
  return f;
}

// OMPL seeds every RNG it constructs from one process-wide generator; this mutex makes
// "re-seed, then build and run one planner" atomic among binpick's plan calls.
std::mutex& ompl_mutex() {
  static std::mutex m;
  return m;
}

// Re-seeding after the first RNG exists logs an OMPL error (the re-seed still takes
// effect, which is what binpick relies on), and planners log progress at INFO level:
// keep OMPL quiet while binpick runs it and restore the level afterwards.
class QuietOmpl {
 public:
  QuietOmpl() : level_(ompl::msg::getLogLevel()) { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); }
  ~QuietOmpl() { ompl::msg::setLogLevel(level_); }

 private:
  ompl::msg::LogLevel level_;
};

void seed_ompl(std::uint64_t seed) {
  auto s = static_cast<std::uint_fast32_t>((seed ^ (seed >> 32)) & 0xffffffffu);
  ompl::RNG::setSeed(s == 0 ? 1 : s);
}

JointVector to_joints(const ob::State* state, int dof) {
  const auto* v = state->as<ob::RealVectorStateSpace::StateType>();
  JointVector q(dof);
  for (int i = 0; i < dof; ++i) q[i] = v->values[i];
  return q;
}

void set_state(ob::State* state, const JointVector& q) {
  auto* v = state->as<ob::RealVectorStateSpace::StateType>();
  for (int i = 0; i < q.size(); ++i) v->values[i] = q[i];
}

class Validity : public ob::StateValidityChecker {
 public:
  Validity(const ob::SpaceInformationPtr& si, MotionChecker& checker)
      : ob::StateValidityChecker(si), checker_(&checker), dof_(checker.chain().dof()) {}
  bool isValid(const ob::State* state) const override { return checker_->valid(to_joints(state, dof_)); }

 private:
  MotionChecker* checker_;
  int dof_;
};

// DiscreteMotionValidator's contract with binpick's workspace step count.
class WorkspaceMotionValidator : public ob::MotionValidator {
 public:
  WorkspaceMotionValidator(const ob::SpaceInformationPtr& si, MotionChecker& checker)
      : ob::MotionValidator(si), checker_(&checker), dof_(checker.chain().dof()) {}

  // OMPL's valid_/invalid_ statistics are plain counters, so they are not kept: the
  // checker may be called from several threads, and binpick counts in MotionChecker.
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    return checker_->motion(to_joints(s1, dof_), to_joints(s2, dof_));
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    double fraction = 0;
    const bool ok = checker_->motion(to_joints(s1, dof_), to_joints(s2, dof_), false, &fraction);
    if (!ok) {
      if (last_valid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, fraction, last_valid.first);
      last_valid.second = fraction;
    }
    return ok;
  }

 private:
  MotionChecker* checker_;
  int dof_;
};

// Path length, as OMPL's planners assume when no objective is set, but with rejection
// sampling for the informed planners (InformedRRTstar, BITstar, ABITstar, AITstar).
// OMPL's direct ellipsoidal sampler calls Eigen code that, with Debian's libOpen3D loaded
// first (a program that links Open3D before OMPL), binds to Open3D's exported Eigen
// instantiations, built for other alignment, and crashes (third_party_notes/ompl.md).
// The draws per sample are capped: AITstar asks for up to 2^32 - 1, and once its path is
// near the straight line the informed set is a sliver of the 6-D joint box that
// rejection sampling almost never hits. Inside that loop OMPL checks no termination
// condition, so one sample took 10 minutes under a 200 ms budget. A failed draw returns
// false, and the planners check their budget between samples.
constexpr unsigned kMaxInformedDraws = 1000;
class PathLength : public ob::PathLengthOptimizationObjective {
 public:
  using ob::PathLengthOptimizationObjective::PathLengthOptimizationObjective;
  ob::InformedSamplerPtr allocInformedStateSampler(const ob::ProblemDefinitionPtr& problem,
                                                   unsigned int max_calls) const override {
    return std::make_shared<ob::RejectionInfSampler>(problem, std::min(max_calls, kMaxInformedDraws));
  }
};

bool uses_informed_sampling(const std::string& planner) {
  return planner == "InformedRRTstar" || planner == "BITstar" || planner == "ABITstar" || planner == "AITstar";
}

// The joint space of one plan, which owns every state it allocates: the states a planner
// has not freed by the time the plan's last object lets go of the space are freed with
// it. OMPL 1.5.2's LazyPRM and LazyPRMstar lose states they clone in solve() (ompl#833,
// CVE-2021-41490, fixed in ompl PR #909 after 1.5.2): 546 states in one 20,000-check
// plan, which a cell planning around the clock would leak without end. Planners of the
// PRM family allocate from their own threads, hence the lock.
class OwningJointSpace : public ob::RealVectorStateSpace {
 public:
  using ob::RealVectorStateSpace::RealVectorStateSpace;
  ~OwningJointSpace() override {
    for (ob::State* s : live_) ob::RealVectorStateSpace::freeState(s);
  }
  ob::State* allocState() const override {
    ob::State* s = ob::RealVectorStateSpace::allocState();
    const std::lock_guard<std::mutex> lock(mutex_);
    live_.insert(s);
    return s;
  }
  void freeState(ob::State* state) const override {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      live_.erase(state);
    }
    ob::RealVectorStateSpace::freeState(state);
  }

 private:
  mutable std::mutex mutex_;
  mutable std::unordered_set<ob::State*> live_;
};

ob::StateSpacePtr make_space(const KinematicChain& chain) {
  const int dof = chain.dof();
  auto space = std::make_shared<OwningJointSpace>(static_cast<unsigned>(dof));
  ob::RealVectorBounds bounds(static_cast<unsigned>(dof));
  for (int i = 0; i < dof; ++i) {
    const JointInfo& j = chain.joints()[static_cast<size_t>(i)];
    // A continuous joint is planned within one turn either way.
    bounds.setLow(static_cast<unsigned>(i), std::isfinite(j.lower) ? j.lower : -2 * M_PI);
    bounds.setHigh(static_cast<unsigned>(i), std::isfinite(j.upper) ? j.upper : 2 * M_PI);
  }
  space->setBounds(bounds);
  return space;
}

std::shared_ptr<ob::GoalStates> make_goal(const ob::SpaceInformationPtr& si, const std::vector<JointVector>& goals) {
  auto goal = std::make_shared<ob::GoalStates>(si);
  ob::ScopedState<> g(si);
  for (const JointVector& q : goals) {
    set_state(g.get(), q);
    goal->addState(g);
  }
  return goal;
}

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// OMPL stops as soon as binpick's budget (checks or time) is spent.
ob::PlannerTerminationCondition until_spent(const Budget& budget) {
  return ob::PlannerTerminationCondition([&budget] { return budget.spent(); });
}

OmplOutcome outcome_of(ob::PlannerStatus status, const Budget& budget) {
  switch (ob::PlannerStatus::StatusType(status)) {
    case ob::PlannerStatus::EXACT_SOLUTION: return OmplOutcome::kExact;
    case ob::PlannerStatus::INVALID_START: return OmplOutcome::kInvalidStart;
    case ob::PlannerStatus::INVALID_GOAL:
    case ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE: return OmplOutcome::kInvalidGoal;
    case ob::PlannerStatus::TIMEOUT:
    case ob::PlannerStatus::APPROXIMATE_SOLUTION:
      return budget.spent() ? OmplOutcome::kTimeout : OmplOutcome::kNoPath;
    default: return OmplOutcome::kNoPath;
  }
}

std::vector<JointVector> path_of(const og::PathGeometric& path, int dof) {
  std::vector<JointVector> out;
  for (size_t i = 0; i < path.getStateCount(); ++i) out.push_back(to_joints(path.getState(i), dof));
  return out;
}

// binpick's space information: the joint space with its state validity and the
// workspace-resolution motion validator, both on `checker`.
ob::SpaceInformationPtr space_information(MotionChecker& checker) {
  auto si = std::make_shared<ob::SpaceInformation>(make_space(checker.chain()));
  si->setStateValidityChecker(std::make_shared<Validity>(si, checker));
  si->setMotionValidator(std::make_shared<WorkspaceMotionValidator>(si, checker));
  si->setup();
  return si;
}

// Rounds of vertex reduction and shortcutting until a round changes nothing: a fixed
// sequence of random draws, so the result depends on the seed only (unless the budget
// cuts it short).
void simplify_path(const ob::SpaceInformationPtr& si, og::PathGeometric* path, const Budget& budget) {
  og::PathSimplifier simplifier(si);
  for (int round = 0; round < 8 && !budget.spent(); ++round) {
    const bool reduced = simplifier.reduceVertices(*path);
    const bool shortened = !budget.spent() && simplifier.shortcutPath(*path);
    if (!reduced && !shortened) break;
  }
}

}  // namespace

bool is_planner_name(const std::string& name) { return factories().count(name) > 0; }

std::vector<std::string> ompl_planner_names() {
  std::vector<std::string> names;
  for (const auto& [name, f] : factories()) names.push_back(name);
  return names;
}

OmplResult plan_with_ompl(MotionChecker& checker, const JointVector& start, const std::vector<JointVector>& goals,
                          const std::string& planner_name, std::uint64_t seed, bool simplify,
                          const Budget& budget) {
  OmplResult result;
  result.planner = planner_name;
  const int dof = checker.chain().dof();
  const std::lock_guard<std::mutex> lock(ompl_mutex());
  const QuietOmpl quiet;
  // Every RNG below (samplers, planner, nearest-neighbour pivots, simplifier, the
  // space's random projection) is constructed after this and so draws a fixed seed.
  seed_ompl(seed);
  const Clock::time_point t0 = Clock::now();
  const ob::SpaceInformationPtr si = space_information(checker);
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> s(si);
  set_state(s.get(), start);
  pdef->addStartState(s);
  pdef->setGoal(make_goal(si, goals));
  // Only where it changes the sampler: an explicit objective would also change the cost
  // threshold other planners choose when none is given (PRM stops at its first solution
  // only without one).
  if (uses_informed_sampling(planner_name)) pdef->setOptimizationObjective(std::make_shared<PathLength>(si));
  ob::PlannerPtr planner = factories().at(planner_name)(si);
  planner->setProblemDefinition(pdef);
  planner->setup();
  if (budget.spent()) {
    result.outcome = OmplOutcome::kTimeout;
    result.planner_status = "Timeout";
    return result;
  }
  const ob::PlannerStatus status = planner->solve(until_spent(budget));
  result.planner_status = status.asString();
  result.outcome = outcome_of(status, budget);
  result.plan_ms = ms_since(t0);
  if (result.outcome != OmplOutcome::kExact) return result;
  auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
  const Clock::time_point t1 = Clock::now();
  if (simplify) simplify_path(si, path, budget);
  result.simplify_ms = ms_since(t1);
  result.path = path_of(*path, dof);
  return result;
}

std::vector<JointVector> simplify_with_ompl(MotionChecker& checker, const std::vector<JointVector>& path,
                                            std::uint64_t seed, const Budget& budget) {
  if (path.size() < 3) return path;
  const int dof = checker.chain().dof();
  const std::lock_guard<std::mutex> lock(ompl_mutex());
  const QuietOmpl quiet;
  seed_ompl(seed);
  const ob::SpaceInformationPtr si = space_information(checker);
  og::PathGeometric p(si);
  for (const JointVector& q : path) {
    ob::ScopedState<> s(si);
    set_state(s.get(), q);
    p.append(s.get());
  }
  simplify_path(si, &p, budget);
  return path_of(p, dof);
}

OmplResult plan_ompl_default(MotionChecker& checker, const JointVector& start, const std::vector<JointVector>& goals,
                             std::uint64_t seed, const Budget& budget, const std::string& planner) {
  OmplResult result;
  const int dof = checker.chain().dof();
  const std::lock_guard<std::mutex> lock(ompl_mutex());
  const QuietOmpl quiet;
  seed_ompl(seed);
  const Clock::time_point t0 = Clock::now();
  og::SimpleSetup ss(make_space(checker.chain()));
  ss.setStateValidityChecker(std::make_shared<Validity>(ss.getSpaceInformation(), checker));
  ob::ScopedState<> s(ss.getSpaceInformation());
  set_state(s.get(), start);
  ss.setStartState(s);
  ss.setGoal(make_goal(ss.getSpaceInformation(), goals));
  if (!planner.empty()) ss.setPlanner(factories().at(planner)(ss.getSpaceInformation()));
  ss.setup();
  result.planner = ss.getPlanner() ? ss.getPlanner()->getName() : "?";
  if (budget.spent()) {
    result.outcome = OmplOutcome::kTimeout;
    return result;
  }
  const ob::PlannerStatus status = ss.solve(until_spent(budget));
  result.planner_status = status.asString();
  result.outcome = outcome_of(status, budget);
  result.plan_ms = ms_since(t0);
  if (result.outcome != OmplOutcome::kExact) return result;
  const Clock::time_point t1 = Clock::now();
  if (!budget.spent()) ss.simplifySolution(until_spent(budget));
  result.simplify_ms = ms_since(t1);
  result.path = path_of(ss.getSolutionPath(), dof);
  return result;
}

}  // namespace binpick::planning_internal
