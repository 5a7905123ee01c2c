// The one place where a planning problem is assembled (thesis Eq. 4-2): the
// trajectory variables, boundary conditions, every constraint family wrapped
// as an augmented-Lagrangian residual, and the optional costs, in one
// ceres::Problem that is kept across outer iterations.
//
// Before assembly, Build applies the gait cycle rule and the Froude bound
// (gait_cycle.h; cycle_scale()) and sets the initial guess (initial_guess.h).
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include <ceres/problem.h>

#include "vertebra/model/robot_model.h"
#include "vertebra/problem/augmented_lagrangian.h"
#include "vertebra/problem/gait.h"
#include "vertebra/problem/initial_guess.h"
#include "vertebra/problem/parallel_evaluation.h"
#include "vertebra/problem/problem_config.h"
#include "vertebra/problem/trajectory.h"
#include "vertebra/terrain/terrain.h"

namespace vertebra {

// Whether force-spline block `block` is the node at a touch-down or lift-off (a stance
// boundary strictly inside (0, T)), whose force is zero with continuous forces.
bool IsZeroForceNode(const PhaseSpline& force, int block);

class PlanningProblem {
 public:
  // Validates the config against the robot and builds the problem. Errors
  // name the field (kInvalidArgument) or explain why the request is
  // infeasible up front (kFailedPrecondition).
  // Mesh refinement (job/plan_job.cpp): base/torso knots when not the default (they must
  // contain every phase switch, trajectory.h), and extra times at which the range of
  // motion, swing-foot terrain clearance and torso limits are also checked.
  struct Mesh {
    std::vector<double> node_times;
    std::vector<double> check_times;
  };
  static Result<std::unique_ptr<PlanningProblem>> Build(RobotModelPtr model, const ProblemConfig& config,
                                                        Mesh mesh = {});
  const Mesh& mesh() const { return mesh_; }

  // Warm start from `other`, the same request on knots that this problem's knots
  // contain: the base and torso splines re-sampled at this problem's knots (the same
  // curves: a cubic Hermite piece split at an interior point is unchanged), feet and
  // forces copied, the penalty weights, and the multipliers of every constraint that
  // has a counterpart at the same family and time (matched in creation order).
  void WarmStartFrom(const PlanningProblem& other);

  // Warm start for a replan (receding horizon): every curve of `previous` shifted by
  // `elapsed` [s] (this plan's t is the previous plan's t + elapsed), extended past the
  // previous horizon (the base position and the feet go on at the base's final velocity,
  // the Euler angles and torso hold their final values), re-sampled on this problem's
  // knots and blocks; a stance foot past the previous horizon is put on the terrain, the
  // fixed final boundary values stay this problem's own, and a force
  // node where the previous plan has no stance keeps the cold guess. If
  // `previous_problem` is given (in process), its penalty weights (capped at 1e4, as
  // after a mesh refinement) and the multipliers of every constraint of the same family
  // at the shifted time are carried over, times `multiplier_scale`. The initial state (config().initial_state) is re-applied last.
  void WarmStartShifted(const Trajectory& previous, double elapsed, const PlanningProblem* previous_problem = nullptr,
                        double multiplier_scale = 1.0);

  // Writes config().initial_state into the pinned first-node blocks (base, Euler angles,
  // torso, each foot's first block); nothing without an initial state.
  void ApplyInitialState();

  ceres::Problem& ceres_problem() { return *problem_; }
  Trajectory& trajectory() { return *trajectory_; }
  const Trajectory& trajectory() const { return *trajectory_; }
  const RobotModel& model() const { return *model_; }
  const RobotModelPtr& model_ptr() const { return model_; }
  const ProblemConfig& config() const { return config_; }
  const Terrain& terrain() const { return *terrain_; }
  const GaitSchedule& schedule() const { return *schedule_; }
  // Tree used for dynamics: TRBD, or SRBD in rigid mode.
  const RigidBodyTree& dynamics_tree() const;
  double friction_coefficient() const { return mu_; }
  const Vec3& goal_position() const { return goal_; }
  // Horizontal unit vector in B from the hind to the front nominal feet.
  const Eigen::Vector2d& forward_B() const { return forward_B_; }
  // Factor applied to the gait's durations by the speed-adaptive cycle rule (1 = none).
  double cycle_scale() const { return cycle_scale_; }

  const std::vector<AugmentedLagrangianResidual*>& constraints() const { return constraints_; }
  double* rho() { return rho_.data(); }
  // Evaluates the constraint blocks ahead of Ceres on a fixed number of threads
  // (the plan does not depend on that number).
  ParallelConstraintEvaluator& evaluator() { return *evaluator_; }
  const ParallelConstraintEvaluator& evaluator() const { return *evaluator_; }
  int num_parameters() const;
  int num_residuals() const;

  // Initial guess only (boundary values included); called by Build.
  void SetInitialGuess();

  // Where dynamics is collocated (and torso limits and base bounds checked): for each
  // base piece [a, b], a from the right, interior points (interior = true) and b from
  // the left (config.dynamics_both_sides; otherwise uniform times from the right).
  struct CollocationPoint {
    double t;       // canonical time [s]
    Side side;
    bool interior;  // strictly inside a piece
  };
  std::vector<CollocationPoint> CollocationPoints() const;

 private:
  PlanningProblem() = default;
  Status Assemble();
  // One function per FamilyGroup (constraint_families.h), called by Assemble in order.
  void AddDynamicsGroup(const std::vector<CollocationPoint>& colloc);
  void AddKinematicsGroup(const std::vector<CollocationPoint>& colloc);
  void AddContactGroup(const std::vector<CollocationPoint>& colloc);
  void AddBoundsGroup(const std::vector<CollocationPoint>& colloc);
  void AddJointLimitsGroup(const std::vector<CollocationPoint>& colloc);
  std::vector<double> RangeOfMotionTimes(int foot, const std::vector<CollocationPoint>& colloc) const;
  void AddConstraint(std::unique_ptr<Constraint> c);
  InitialGuessInputs guess_inputs() const;

  RobotModelPtr model_;
  ProblemConfig config_;
  std::unique_ptr<Terrain> terrain_;
  std::unique_ptr<GaitSchedule> schedule_;
  std::unique_ptr<Trajectory> trajectory_;
  std::vector<AugmentedLagrangianResidual*> constraints_;
  // Declared before problem_, which refers to it: destroyed after it.
  std::unique_ptr<ParallelConstraintEvaluator> evaluator_;
  std::unique_ptr<ceres::Problem> problem_;
  std::array<double, kNumConstraintFamilies> rho_{};
  // The group Assemble is adding, and the first family added outside its
  // table group (kFamilies), which Assemble reports as an internal error.
  FamilyGroup assembling_ = FamilyGroup::kDynamics;
  std::optional<ConstraintFamily> misplaced_family_;
  double mu_ = 0.8;
  double cycle_scale_ = 1.0;
  Mesh mesh_;
  Vec3 start_ = Vec3::Zero(), goal_ = Vec3::Zero();
  double heading_ = 0.0;
  // Torso positions and rates of the initial state (role-file order), resolved at Build.
  Eigen::VectorXd initial_torso_q_, initial_torso_qd_;
  Eigen::Vector2d forward_B_ = Eigen::Vector2d::UnitX();
};

}  // namespace vertebra
