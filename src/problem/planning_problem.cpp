#include "vertebra/problem/planning_problem.h"

#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include <ceres/manifold.h>

#include "vertebra/model/kinematics.h"
#include "vertebra/model/tree_kinematics.h"
#include "vertebra/problem/base_bounds_constraint.h"
#include "vertebra/problem/contact_force_constraint.h"
#include "vertebra/problem/costs.h"
#include "vertebra/problem/dynamics_constraint.h"
#include "vertebra/problem/foot_separation_constraint.h"
#include "vertebra/problem/gait_cycle.h"
#include "vertebra/problem/initial_guess.h"
#include "vertebra/problem/leg_joint_position_constraint.h"
#include "vertebra/problem/leg_joint_torque_constraint.h"
#include "vertebra/problem/leg_swing_torque_constraint.h"
#include "vertebra/problem/leg_joint_velocity_constraint.h"
#include "vertebra/problem/range_of_motion_constraint.h"
#include "vertebra/problem/terrain_constraint.h"
#include "vertebra/problem/torso_joint_torque_constraint.h"
#include "vertebra/problem/torso_limit_constraint.h"
#include "vertebra/terrain/terrain_factory.h"

namespace vertebra {
namespace {


// Penalty cap after a warm start. Measured on nine plans (spot_articulated bound 2.5/4 m,
// trot, gallop, walk, pace, rigid bound; anymal_c trot and bound): 1e4 with the split rule of
// plan_job.cpp takes 2144 inner iterations in all, 100 with halving 2610.
constexpr double kWarmStartRhoMax = 1e4;

// Share of each carried multiplier after a warm start on a refined mesh: the old
// multipliers belong to other constraint points and pieces, and at full weight they
// can hold the refined problem at a point it cannot leave. Measured on the 140 cells
// of `vertebra-bench --torso-comparison` (five gaits, 1-7 m, both torso modes and
// cycle rules): 0.5 succeeds in 55 cells, full weight in 52 (no cell lost), with
// 1.8 % more inner iterations on the 52 common ones. On eleven plans, 0.25 loses
// the pace at 2 m and 0 (nothing carried) the rigid bound at 2.5 m.
constexpr double kWarmStartMultiplierScale = 0.5;

}  // namespace

const RigidBodyTree& PlanningProblem::dynamics_tree() const {
  return config_.rigid ? model_->srbd_tree() : model_->trbd_tree();
}

Result<std::unique_ptr<PlanningProblem>> PlanningProblem::Build(RobotModelPtr model, const ProblemConfig& config,
                                                                Mesh mesh) {
  VERTEBRA_RETURN_IF_ERROR(config.Validate());
  std::unique_ptr<PlanningProblem> p(new PlanningProblem());
  p->model_ = std::move(model);
  p->config_ = config;
  auto terrain = MakeTerrain(config.terrain, config.terrain_params);
  if (!terrain.ok()) return terrain.status().WithContext("field 'terrain'");
  p->terrain_ = std::move(terrain).value();
  auto gait = GaitTypeFromName(config.gait);
  if (!gait.ok()) return gait.status().WithContext("field 'gait'");
  GaitLibrary library = GaitLibrary::Defaults();
  if (!config.gaits_file.empty()) {
    auto lib = GaitLibrary::LoadFile(config.gaits_file);
    if (!lib.ok()) return lib.status().WithContext("field 'gaits_file'");
    library = std::move(lib).value();
  }
  // Gait cycle rule (gait_cycle.h).
  p->cycle_scale_ = ApplyCycleRule(config, *p->model_, *gait, &library);
  const std::optional<InitialState>& state = config.initial_state;
  if (state) {
    VERTEBRA_RETURN_IF_ERROR(CheckAgainstRobot(*state, *p->model_, *p->terrain_, config.rigid));
    VERTEBRA_RETURN_IF_ERROR(ResolveTorso(*state, *p->model_, &p->initial_torso_q_, &p->initial_torso_qd_));
  }
  Result<GaitSchedule> schedule = Internal("gait schedule not generated");
  if (state) {
    std::array<FootPhaseState, kNumFeet> feet;
    for (int i = 0; i < kNumFeet; ++i) feet[i] = {state->feet[i].in_contact, state->feet[i].phase_time};
    schedule = GaitSchedule::GenerateFrom(*gait, config.duration, library, feet, config.final_at_rest);
    if (!schedule.ok()) return schedule.status();
  } else {
    schedule = GaitSchedule::Generate(*gait, config.duration, library);
  }
  if (!schedule.ok()) return schedule.status().WithContext("fields 'gait'/'duration'");
  p->schedule_ = std::make_unique<GaitSchedule>(std::move(schedule).value());

  // Friction: terrain, else problem, else robot.
  p->mu_ = p->terrain_->friction_coefficient().value_or(
      config.friction_coefficient.value_or(p->model_->friction_coefficient()));

  // Start, heading and goal. The robot's forward axis in B points from the
  // hind to the front nominal feet.
  const RobotModel& m = *p->model_;
  KinematicsData kin(m);
  CalcForwardKinematics(m, Vec3::Zero(), Vec3::Zero(), m.nominal_joint_positions(), &kin);
  Vec3 front = Vec3::Zero(), hind = Vec3::Zero();
  for (int f : {kLF, kRF}) front += FootPositionInBase(m, kin, f) / 2;
  for (int f : {kLH, kRH}) hind += FootPositionInBase(m, kin, f) / 2;
  Eigen::Vector2d fwd = (front - hind).head<2>();
  if (fwd.norm() < 1e-6) return FailedPrecondition("robot '" + m.id() + "': front and hind feet coincide");
  p->forward_B_ = fwd.normalized();
  const double yaw0 = state ? state->euler.z() : config.initial_yaw;
  p->heading_ = yaw0;
  const Eigen::Vector2d dir = Eigen::Rotation2Dd(yaw0) * p->forward_B_;
  const double h0 = m.nominal_base_height();
  const Eigen::Vector2d xy0 = state ? Eigen::Vector2d(state->position.head<2>()) : Eigen::Vector2d(config.initial_position.head<2>());
  const Eigen::Vector2d xyf = config.goal_xy ? *config.goal_xy : Eigen::Vector2d(xy0 + config.distance * dir);
  p->start_ = state ? state->position : Vec3(xy0.x(), xy0.y(), p->terrain_->Height(xy0.x(), xy0.y()) + h0);
  p->goal_ = Vec3(xyf.x(), xyf.y(), p->terrain_->Height(xyf.x(), xyf.y()) + h0);

  if (*gait == GaitType::kStand && (p->goal_ - p->start_).head<2>().norm() > 1e-6)
    return FailedPrecondition("infeasible: gait 'stand' keeps every foot on the ground, so the base cannot travel " +
                              std::to_string((p->goal_ - p->start_).head<2>().norm()) +
                              " m; set distance to 0 or choose a moving gait");
  // Up-front feasibility: average speed against the Froude-number bound (gait_cycle.h).
  VERTEBRA_RETURN_IF_ERROR(CheckFroudeBound((p->goal_ - p->start_).head<2>().norm(), config.duration, h0));

  TrajectoryLayout layout;
  layout.duration = config.duration;
  layout.base_node_dt = config.base_node_dt;
  layout.num_torso_joints = config.rigid ? 0 : m.num_torso_joints();
  layout.swing_pieces = config.swing_pieces;
  layout.stance_force_pieces = config.stance_force_pieces;
  layout.node_times = mesh.node_times;
  for (double& t : mesh.check_times) t = CanonicalTime(std::clamp(t, 0.0, config.duration));
  std::sort(mesh.check_times.begin(), mesh.check_times.end());
  p->mesh_ = std::move(mesh);
  auto traj = Trajectory::Create(layout, p->schedule_->all_phases());
  if (!traj.ok()) return traj.status();
  p->trajectory_ = std::move(traj).value();
  p->rho_.fill(1.0);
  p->SetInitialGuess();
  VERTEBRA_RETURN_IF_ERROR(p->Assemble());
  return p;
}

InitialGuessInputs PlanningProblem::guess_inputs() const {
  InitialGuessInputs in;
  in.model = model_.get();
  in.config = &config_;
  in.terrain = terrain_.get();
  in.schedule = schedule_.get();
  in.start = start_;
  in.goal = goal_;
  in.heading = heading_;
  in.forward_B = forward_B_;
  return in;
}

void PlanningProblem::SetInitialGuess() {
  vertebra::SetInitialGuess(guess_inputs(), trajectory_.get());
  ApplyInitialState();
}

void PlanningProblem::ApplyInitialState() {
  if (!config_.initial_state) return;
  const InitialState& s = *config_.initial_state;
  Trajectory& tr = *trajectory_;
  tr.base_position().SetNode(0, s.position, s.velocity);
  tr.base_euler().SetNode(0, s.euler, s.euler_rates);
  if (NodeSpline* torso = tr.torso()) torso->SetNode(0, initial_torso_q_, initial_torso_qd_);
  for (int i = 0; i < kNumFeet; ++i) {
    PhaseSpline& foot = tr.foot(i);
    double* b = foot.block(0);
    Eigen::Map<Vec3>{b} = s.feet[i].position;
    // A foot that starts in swing: block 0 is its own [p, pd] node at t = 0.
    if (foot.block_info(0).size == 6 && s.feet[i].has_velocity) Eigen::Map<Vec3>{b + 3} = s.feet[i].velocity;
  }
}

void PlanningProblem::AddConstraint(std::unique_ptr<Constraint> c) {
  if (!c) return;
  if (assembling_ != FamilyGroup::kCount && Family(c->family()).group != assembling_ && !misplaced_family_)
    misplaced_family_ = c->family();
  std::vector<double*> blocks = c->parameters().blocks();
  auto* al = new AugmentedLagrangianResidual(std::move(c), rho_.data());
  al->AttachEvaluator(evaluator_.get());
  problem_->AddResidualBlock(al, nullptr, blocks);
  constraints_.push_back(al);
}

// ------------------------------------------------------------- assembly
// One function per family group (FamilyGroup, constraint_families.h), run in
// group order; a new family joins its group with one AddConstraint line. The
// order of the AddConstraint calls is the order of the residual blocks, which
// the plan depends on bit for bit.

// Range-of-motion times of foot i: every rom_dt, the collocation points (positions
// are continuous at knots, so one side of a knot suffices), the mesh-refinement
// check times, and a quarter swing piece after lift-off and before touch-down.
std::vector<double> PlanningProblem::RangeOfMotionTimes(int i, const std::vector<CollocationPoint>& colloc) const {
  const double T = config_.duration;
  std::vector<double> times = UniformSampleTimes(config_.rom_dt, T);
  if (config_.dynamics_both_sides)
    for (const CollocationPoint& c : colloc)
      if (c.side == Side::kAfter) times.push_back(c.t);
  times.insert(times.end(), mesh_.check_times.begin(), mesh_.check_times.end());
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  // Right after lift-off and before touch-down the foot is slow in I while the base
  // moves, so it drifts fastest in its segment frame: check it there too.
  const ContactPhases& ph = trajectory_->phases(i);
  if (config_.dynamics_both_sides)
    for (int k = 0; k < ph.num_phases(); ++k) {
      if (ph.InContact(k)) continue;
      const double a = ph.StartTime(k), b = ph.StartTime(k + 1), d = (b - a) / (4.0 * config_.swing_pieces);
      if (a > 0.0) times.push_back(CanonicalTime(a + d));
      if (b < T) times.push_back(CanonicalTime(b - d));
    }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

// Dynamics at every collocation point, with the composite inertia about the CoM at
// nominal posture.
void PlanningProblem::AddDynamicsGroup(const std::vector<CollocationPoint>& colloc) {
  const RigidBodyTree& tree = dynamics_tree();
  TreeData d(tree);
  CalcTreePositions(tree, config_.rigid ? Eigen::VectorXd(0) : model_->nominal_torso_positions(), &d);
  const Mat3 cx = Skew(d.com_total);
  const Mat3 I_com = d.I_sub[0].topLeftCorner<3, 3>() - d.mass * cx * cx.transpose();
  for (const CollocationPoint& c : colloc)
    AddConstraint(std::make_unique<DynamicsConstraint>(tree, I_com, trajectory_.get(), c.t, c.side));
}

// Range of motion of every foot.
void PlanningProblem::AddKinematicsGroup(const std::vector<CollocationPoint>& colloc) {
  for (int i = 0; i < kNumFeet; ++i)
    for (double t : RangeOfMotionTimes(i, colloc))
      AddConstraint(std::make_unique<RangeOfMotionConstraint>(*model_, i, trajectory_.get(), t));
}

// Contact: terrain and forces per phase of every foot.
void PlanningProblem::AddContactGroup(const std::vector<CollocationPoint>& colloc) {
  Trajectory& tr = *trajectory_;
  const RobotModel& m = *model_;
  const double T = config_.duration;
  const double weight = m.total_mass() * kGravity;
  for (int i = 0; i < kNumFeet; ++i) {
    const ContactPhases& ph = tr.phases(i);
    for (int k = 0; k < ph.num_phases(); ++k) {
      const double a = ph.StartTime(k), b = a + ph.durations[k];
      if (ph.InContact(k)) {
        if (k > 0 || !ph.first_in_contact) {
          AddConstraint(std::make_unique<TerrainStanceConstraint>(*terrain_, &tr, i, 0.5 * (a + b)));
          AddConstraint(std::make_unique<TerrainSlopeConstraint>(*terrain_, config_.max_stance_slope, &tr, i,
                                                                 0.5 * (a + b)));
        }
        // Force checks at both ends of the stance and at every collocation point inside
        // it. At a touch-down or lift-off whose force is fixed at zero, the check is on
        // the force extrapolated half a piece into the stance.
        using K = ContactForceConstraint::Kind;
        auto add_force_checks = [&](double t, Side side, double rate_time) {
          for (K kind : {K::kUnilateral, K::kFriction, K::kMaxNormal}) {
            if (rate_time != 0.0 && kind == K::kMaxNormal) continue;
            AddConstraint(std::make_unique<ContactForceConstraint>(kind, *terrain_, weight, mu_, m.max_normal_force(),
                                                                   &tr, i, t, side, rate_time));
          }
        };
        const NodeSpline& base = tr.base_position();
        const bool zero_start = config_.continuous_forces && a > 0.0;
        const bool zero_end = config_.continuous_forces && b < T;
        add_force_checks(a, Side::kAfter, zero_start ? 0.5 * base.Locate(a, Side::kAfter).dt : 0.0);
        for (const CollocationPoint& c : colloc)
          if (c.t > a && c.t < b && c.side == Side::kAfter) add_force_checks(c.t, Side::kAfter, 0.0);
        add_force_checks(b, Side::kBefore, zero_end ? -0.5 * base.Locate(b, Side::kBefore).dt : 0.0);
      } else {
        const int n = std::max(2, static_cast<int>(std::ceil((b - a) / config_.contact_dt)));
        for (int s = 1; s < n; ++s) {
          const double t = a + (b - a) * s / n;
          AddConstraint(std::make_unique<TerrainSwingConstraint>(*terrain_, config_.swing_clearance, &tr, i, t));
          if (config_.swing_smoothness > 0.0) {
            auto* c = new SwingFootAccelerationCost(config_.swing_smoothness, &tr, i, t);
            problem_->AddResidualBlock(c, nullptr, c->parameters().blocks());
          }
        }
      }
    }
  }
}

// Bounds: torso limits and base bounds at the collocation points (positions and rates
// are continuous at knots, so a left-hand limit adds only the acceleration limit);
// torso limits and swing clearance again at the mesh-refinement check times; foot
// separation every rom_dt.
void PlanningProblem::AddBoundsGroup(const std::vector<CollocationPoint>& colloc) {
  Trajectory& tr = *trajectory_;
  const RobotModel& m = *model_;
  const double T = config_.duration;
  const double h0 = m.nominal_base_height();
  for (const CollocationPoint& c : colloc) {
    const bool left_of_knot = c.side == Side::kBefore && c.t < T;
    for (int order = left_of_knot ? 2 : 0; order < 3; ++order)
      AddConstraint(TorsoLimitConstraint::Make(m, order, &tr, c.t, c.side));
    if (left_of_knot) continue;
    AddConstraint(std::make_unique<BaseHeightConstraint>(*terrain_, config_.base_height_min * h0,
                                                         config_.base_height_max * h0, &tr, c.t));
    AddConstraint(std::make_unique<BaseAttitudeConstraint>(config_.roll_max, config_.pitch_max, &tr, c.t));
  }
  // The mesh-refinement check points re-check two groups (torso limits, swing
  // clearance) at the worst times of the failed dense check; they stay here, where
  // they always were, because the residual order fixes the plan bit for bit.
  assembling_ = FamilyGroup::kCount;  // any group
  for (double t : mesh_.check_times) {
    for (int order = 0; order < 3; ++order) AddConstraint(TorsoLimitConstraint::Make(m, order, &tr, t));
    for (int i = 0; i < kNumFeet; ++i)
      if (!tr.phases(i).InContact(tr.phases(i).PhaseAt(t)))
        AddConstraint(std::make_unique<TerrainSwingConstraint>(*terrain_, config_.swing_clearance, &tr, i, t));
  }
  assembling_ = FamilyGroup::kBounds;
  for (double t : UniformSampleTimes(config_.rom_dt, T)) {
    AddConstraint(std::make_unique<FootSeparationConstraint>(forward_B_, config_.foot_separation_min, kLF, kLH, &tr, t));
    AddConstraint(std::make_unique<FootSeparationConstraint>(forward_B_, config_.foot_separation_min, kRF, kRH, &tr, t));
  }
}

// Joint limits (joint_limit_config.h, off by default): the leg families at the leg's
// range-of-motion times (the torque only where the foot can push: stance, including
// its ends), the torso joint torque at every collocation point (both sides of a knot:
// it depends on accelerations) and mesh-refinement check time.
void PlanningProblem::AddJointLimitsGroup(const std::vector<CollocationPoint>& colloc) {
  Trajectory& tr = *trajectory_;
  const RobotModel& m = *model_;
  const JointLimitConfig& jl = config_.joint_limits;
  if (jl.leg_position || jl.leg_velocity || jl.leg_torque || jl.leg_swing_torque)
    for (int i = 0; i < kNumFeet; ++i) {
      std::optional<LegJointModel> leg_model = LegJointModel::Make(m, i, jl);
      if (!leg_model) continue;
      const auto leg = std::make_shared<const LegJointModel>(std::move(*leg_model));
      const ContactPhases& ph = tr.phases(i);
      for (double t : RangeOfMotionTimes(i, colloc)) {
        if (jl.leg_position) AddConstraint(std::make_unique<LegJointPositionConstraint>(m, leg, &tr, t));
        if (jl.leg_velocity) AddConstraint(LegJointVelocityConstraint::Make(m, leg, &tr, t));
        const bool after = ph.InContact(ph.PhaseAt(t, Side::kAfter));
        if (jl.leg_torque && (after || ph.InContact(ph.PhaseAt(t, Side::kBefore))))
          AddConstraint(LegJointTorqueConstraint::Make(m, leg, &tr, t, after ? Side::kAfter : Side::kBefore));
        if (jl.leg_swing_torque && (!after || !ph.InContact(ph.PhaseAt(t, Side::kBefore))))
          AddConstraint(LegSwingTorqueConstraint::Make(m, leg, &tr, t, after ? Side::kBefore : Side::kAfter));
      }
      // The swing torque follows the base and torso accelerations, which jump at knots:
      // at a mesh-refinement check time also the left-hand limit.
      if (jl.leg_swing_torque)
        for (double t : mesh_.check_times)
          if (!ph.InContact(ph.PhaseAt(t, Side::kBefore)) && !ph.InContact(ph.PhaseAt(t, Side::kAfter)))
            AddConstraint(LegSwingTorqueConstraint::Make(m, leg, &tr, t, Side::kBefore));
    }
  if (jl.torso_torque) {
    for (const CollocationPoint& c : colloc)
      AddConstraint(TorsoJointTorqueConstraint::Make(m, jl, &tr, c.t, c.side));
    for (double t : mesh_.check_times) AddConstraint(TorsoJointTorqueConstraint::Make(m, jl, &tr, t, Side::kAfter));
  }
}

Status PlanningProblem::Assemble() {
  ceres::Problem::Options opts;
  opts.enable_fast_removal = false;
  evaluator_ = std::make_unique<ParallelConstraintEvaluator>(&constraints_);
  opts.evaluation_callback = evaluator_.get();
  problem_ = std::make_unique<ceres::Problem>(opts);
  Trajectory& tr = *trajectory_;
  const RobotModel& m = *model_;
  const double T = config_.duration;
  const double weight = m.total_mass() * kGravity;
  const double h0 = m.nominal_base_height();
  const std::vector<CollocationPoint> colloc = CollocationPoints();

  // The constraint families, group by group (FamilyGroup order).
  using Group = void (PlanningProblem::*)(const std::vector<CollocationPoint>&);
  constexpr Group kGroups[] = {&PlanningProblem::AddDynamicsGroup, &PlanningProblem::AddKinematicsGroup,
                               &PlanningProblem::AddContactGroup, &PlanningProblem::AddBoundsGroup,
                               &PlanningProblem::AddJointLimitsGroup};
  static_assert(std::size(kGroups) == static_cast<std::size_t>(FamilyGroup::kCount), "one function per FamilyGroup");
  for (int g = 0; g < static_cast<int>(FamilyGroup::kCount); ++g) {
    assembling_ = static_cast<FamilyGroup>(g);
    (this->*kGroups[g])(colloc);
  }
  if (misplaced_family_)
    return Internal(std::string("PlanningProblem: family '") + FamilyName(*misplaced_family_) +
                    "' was added outside its group '" + FamilyGroupName(Family(*misplaced_family_).group) +
                    "' (constraint_families.h)");

  // Costs.
  if (config_.force_smoothness > 0.0)
    for (int i = 0; i < kNumFeet; ++i) {
      PhaseSpline& f = tr.force(i);
      for (int b = 0; b + 1 < f.num_blocks(); ++b) {
        const PhaseSplineBlockInfo &u = f.block_info(b), &v = f.block_info(b + 1);
        if (u.phase != v.phase) continue;
        problem_->AddResidualBlock(new ForceRateCost(config_.force_smoothness, weight, v.t_begin - u.t_begin),
                                   nullptr, f.block(b), f.block(b + 1));
      }
    }
  if (config_.base_smoothness > 0.0)
    for (double t : UniformSampleTimes(config_.dynamics_dt, T)) {
      auto* c = new BaseAccelerationCost(config_.base_smoothness, h0, &tr, t);
      problem_->AddResidualBlock(c, nullptr, c->parameters().blocks());
    }
  if (config_.acceleration_jump > 0.0) {
    auto add_jumps = [&](NodeSpline* spline, double scale) {
      for (int k = 1; k + 1 < spline->num_nodes(); ++k) {
        auto* c = new AccelerationJumpCost(config_.acceleration_jump, scale, spline, k);
        problem_->AddResidualBlock(c, nullptr, c->parameters().blocks());
      }
    };
    add_jumps(&tr.base_position(), 1.0 / kGravity);
    add_jumps(&tr.base_euler(), h0 / kGravity);
    if (tr.torso() && tr.torso()->dim() <= 16) add_jumps(tr.torso(), h0 / kGravity);
  }
  for (const ReferencePoint& rp : config_.reference) {
    auto* c = new ReferenceTrackingCost(config_.reference_position_weight, config_.reference_orientation_weight,
                                        rp.position, rp.euler, &tr, rp.t);
    problem_->AddResidualBlock(c, nullptr, c->parameters().blocks());
  }

  // Boundary conditions by construction: fixed blocks and fixed components.
  NodeSpline& pos = tr.base_position();
  NodeSpline& eul = tr.base_euler();
  const int last = pos.num_nodes() - 1;
  problem_->SetParameterBlockConstant(pos.node_block(0));
  problem_->SetParameterBlockConstant(eul.node_block(0));
  if (config_.final_at_rest) {
    problem_->SetParameterBlockConstant(pos.node_block(last));
  } else {
    problem_->SetManifold(pos.node_block(last), new ceres::SubsetManifold(6, {0, 1, 2}));
  }
  std::vector<int> fixed_euler;
  if (config_.goal_yaw) fixed_euler.insert(fixed_euler.end(), {0, 1, 2});
  if (config_.final_at_rest) fixed_euler.insert(fixed_euler.end(), {3, 4, 5});
  if (fixed_euler.size() == 6) {
    problem_->SetParameterBlockConstant(eul.node_block(last));
  } else if (!fixed_euler.empty()) {
    problem_->SetManifold(eul.node_block(last), new ceres::SubsetManifold(6, fixed_euler));
  }
  if (NodeSpline* torso = tr.torso())
    if (problem_->HasParameterBlock(torso->node_block(0))) problem_->SetParameterBlockConstant(torso->node_block(0));
  for (int i = 0; i < kNumFeet; ++i)
    if (tr.phases(i).first_in_contact && problem_->HasParameterBlock(tr.foot(i).block(0)))
      problem_->SetParameterBlockConstant(tr.foot(i).block(0));
  // A foot that starts in swing (initial state): its position at t = 0 is fixed, and its
  // velocity too if the state gives one.
  if (config_.initial_state)
    for (int i = 0; i < kNumFeet; ++i) {
      double* b = tr.foot(i).block(0);
      if (tr.phases(i).first_in_contact || !problem_->HasParameterBlock(b)) continue;
      if (config_.initial_state->feet[i].has_velocity)
        problem_->SetParameterBlockConstant(b);
      else
        problem_->SetManifold(b, new ceres::SubsetManifold(6, {0, 1, 2}));
    }
  // Continuous forces: a force node at a touch-down or lift-off has its value fixed at
  // zero (its rate stays free).
  if (config_.continuous_forces)
    for (int i = 0; i < kNumFeet; ++i) {
      PhaseSpline& f = tr.force(i);
      for (int b = 0; b < f.num_blocks(); ++b)
        if (IsZeroForceNode(f, b) && problem_->HasParameterBlock(f.block(b)))
          problem_->SetParameterBlockConstant(f.block(b));
    }
  return Status::Ok();
}

void PlanningProblem::WarmStartFrom(const PlanningProblem& other) {
  Trajectory& tr = *trajectory_;
  const Trajectory& o = other.trajectory();
  auto resample = [](const NodeSpline& from, NodeSpline* to) {
    Eigen::VectorXd x(from.dim()), xd(from.dim()), xdd(from.dim());
    for (int k = 0; k < to->num_nodes(); ++k) {
      from.Evaluate(to->node_time(k), x, xd, xdd);
      to->SetNode(k, x, xd);
    }
  };
  resample(o.base_position(), &tr.base_position());
  resample(o.base_euler(), &tr.base_euler());
  if (tr.torso() && o.torso()) resample(*o.torso(), tr.torso());
  for (int i = 0; i < kNumFeet; ++i) {
    // Feet have the same blocks; linear forces get nodes at the new knots, re-sampled
    // inside their own phase (the same piecewise-linear curve).
    if (o.foot(i).num_parameters() == tr.foot(i).num_parameters())
      for (int b = 0; b < tr.foot(i).num_blocks(); ++b)
        std::copy(o.foot(i).block(b), o.foot(i).block(b) + tr.foot(i).block_info(b).size, tr.foot(i).block(b));
    PhaseSpline& f = tr.force(i);
    for (int b = 0; b < f.num_blocks(); ++b) {
      const PhaseSplineBlockInfo& info = f.block_info(b);
      const Side side = info.t_begin == tr.phases(i).StartTime(info.phase) ? Side::kAfter : Side::kBefore;
      Vec3 value, rate;
      o.force(i).Evaluate(info.t_begin, &value, &rate, nullptr, side);
      Eigen::Map<Vec3>(f.block(b)) = value;
      if (info.size == 6) Eigen::Map<Vec3>(f.block(b) + 3) = rate;
    }
  }
  // Penalties restart moderate; the multipliers are carried at kWarmStartMultiplierScale.
  for (int f = 0; f < kNumConstraintFamilies; ++f) rho_[f] = std::min(other.rho_[f], kWarmStartRhoMax);
  std::map<std::pair<int, double>, std::vector<const AugmentedLagrangianResidual*>> by_key;
  for (auto it = other.constraints_.rbegin(); it != other.constraints_.rend(); ++it)
    by_key[{static_cast<int>((*it)->constraint().family()), (*it)->constraint().time()}].push_back(*it);
  for (AugmentedLagrangianResidual* al : constraints_) {
    auto found = by_key.find({static_cast<int>(al->constraint().family()), al->constraint().time()});
    if (found == by_key.end() || found->second.empty()) continue;
    std::vector<double> lambda = found->second.back()->multipliers();
    for (double& l : lambda) l *= kWarmStartMultiplierScale;
    al->SetMultipliers(lambda);
    found->second.pop_back();
  }
}

void PlanningProblem::WarmStartShifted(const Trajectory& prev, double elapsed, const PlanningProblem* prev_problem,
                                       double multiplier_scale) {
  Trajectory& tr = *trajectory_;
  const double Tp = prev.duration();
  auto shift = [&](double t) { return CanonicalTime(t + elapsed); };
  // Past the previous horizon: the base position goes on at its final velocity, every
  // other curve holds its final value (rates zero).
  auto resample = [&](const NodeSpline& from, NodeSpline* to, bool extrapolate) {
    Eigen::VectorXd x(from.dim()), xd(from.dim()), xdd(from.dim());
    for (int k = 0; k < to->num_nodes(); ++k) {
      const double t = shift(to->node_time(k));
      from.Evaluate(std::min(t, Tp), x, xd, xdd);
      if (t > Tp) {
        if (extrapolate) x += (t - Tp) * xd;
        else xd.setZero();
      }
      to->SetNode(k, x, xd);
    }
  };
  Vec3 r_end, v_end;
  {
    Eigen::VectorXd x(3), xd(3), xdd(3);
    prev.base_position().Evaluate(Tp, x, xd, xdd);
    r_end = x;
    v_end = xd;
  }
  // The final boundary values (goal position, rest, goal yaw) are fixed components of
  // the last nodes: kept from this problem's own guess.
  NodeSpline& pos = tr.base_position();
  NodeSpline& eul = tr.base_euler();
  const int last = pos.num_nodes() - 1;
  const std::vector<double> pos_last(pos.node_block(last), pos.node_block(last) + 6);
  const std::vector<double> eul_last(eul.node_block(last), eul.node_block(last) + 6);
  resample(prev.base_position(), &pos, true);
  resample(prev.base_euler(), &eul, false);
  for (int c = 0; c < 6; ++c) {
    if (c < 3 || config_.final_at_rest) pos.node_block(last)[c] = pos_last[c];
    if ((c < 3 && config_.goal_yaw) || (c >= 3 && config_.final_at_rest)) eul.node_block(last)[c] = eul_last[c];
  }
  if (tr.torso() && prev.torso() && tr.torso()->dim() == prev.torso()->dim()) resample(*prev.torso(), tr.torso(), false);
  for (int i = 0; i < kNumFeet; ++i) {
    const ContactPhases& ph = tr.phases(i);
    const ContactPhases& pph = prev.phases(i);
    tr.foot(i).SetFromFunction([&](double t, Vec3* value, Vec3* rate) {
      const double tp = shift(t);
      prev.foot(i).Evaluate(std::min(tp, Tp), value, rate, nullptr);
      if (tp > Tp) {  // moved along with the base
        *value += (tp - Tp) * Vec3(v_end.x(), v_end.y(), 0.0);
        *rate = Vec3(v_end.x(), v_end.y(), 0.0);
      }
      const bool stance = ph.InContact(ph.PhaseAt(t));
      if (stance && (tp > Tp || !pph.InContact(pph.PhaseAt(tp)))) value->z() = terrain_->Height(value->x(), value->y());
      if (stance) rate->setZero();
    });
    PhaseSpline& f = tr.force(i);
    for (int b = 0; b < f.num_blocks(); ++b) {
      const PhaseSplineBlockInfo& info = f.block_info(b);
      const Side side = info.t_begin == ph.StartTime(info.phase) ? Side::kAfter : Side::kBefore;
      const double tp = shift(info.t_begin);
      if (tp > Tp || !pph.InContact(pph.PhaseAt(tp, side))) continue;  // keep the cold guess
      Vec3 value, rate;
      prev.force(i).Evaluate(tp, &value, &rate, nullptr, side);
      Eigen::Map<Vec3>(f.block(b)) = value;
      if (info.size == 6) Eigen::Map<Vec3>(f.block(b) + 3) = rate;
    }
    if (config_.continuous_forces)
      for (int b = 0; b < f.num_blocks(); ++b)
        if (IsZeroForceNode(f, b)) Eigen::Map<Vec3>(f.block(b)).setZero();
  }
  if (prev_problem) {
    // Penalties restart moderate (as after a mesh refinement).
    for (int f = 0; f < kNumConstraintFamilies; ++f) rho_[f] = std::min(prev_problem->rho_[f], kWarmStartRhoMax);
    // Constraints of the same family at the same (shifted) time, matched in creation
    // order; times compared to 1e-7 s.
    auto key = [](int family, double t) { return std::make_pair(family, std::llround(t * 1e7)); };
    std::map<std::pair<int, long long>, std::vector<const AugmentedLagrangianResidual*>> by_key;
    for (auto it = prev_problem->constraints_.rbegin(); it != prev_problem->constraints_.rend(); ++it)
      by_key[key(static_cast<int>((*it)->constraint().family()), (*it)->constraint().time())].push_back(*it);
    for (AugmentedLagrangianResidual* al : constraints_) {
      auto found = by_key.find(key(static_cast<int>(al->constraint().family()), shift(al->constraint().time())));
      if (found == by_key.end() || found->second.empty()) continue;
      std::vector<double> lambda = found->second.back()->multipliers();
      found->second.pop_back();
      if (lambda.size() != al->multipliers().size()) continue;
      for (double& l : lambda) l *= multiplier_scale;
      al->SetMultipliers(lambda);
    }
  }
  ApplyInitialState();
  evaluator_->Invalidate();
}

std::vector<PlanningProblem::CollocationPoint> PlanningProblem::CollocationPoints() const {
  std::vector<CollocationPoint> out;
  const double T = config_.duration;
  if (!config_.dynamics_both_sides) {
    // The old scheme: right-hand limits at uniform times only.
    for (double t : UniformSampleTimes(config_.dynamics_dt, T)) out.push_back({t, Side::kAfter, false});
    return out;
  }
  const std::vector<double>& knots = trajectory_->base_position().node_times();
  for (size_t p = 0; p + 1 < knots.size(); ++p) {
    const double a = knots[p], b = knots[p + 1];
    const int n = std::max(config_.collocation_midpoints,
                           static_cast<int>(std::ceil((b - a) / config_.dynamics_dt - 1e-9)) - 1);
    out.push_back({a, Side::kAfter, false});
    for (int j = 1; j <= n; ++j) out.push_back({CanonicalTime(a + (b - a) * j / (n + 1)), Side::kAfter, true});
    out.push_back({b, Side::kBefore, false});
  }
  return out;
}

bool IsZeroForceNode(const PhaseSpline& force, int block) {
  const PhaseSplineBlockInfo& info = force.block_info(block);
  if (info.t_begin != info.t_end) return false;
  const ContactPhases& ph = force.phases();
  const double t = info.t_begin;
  const bool touch_down = info.phase > 0 && t == ph.StartTime(info.phase);
  const bool lift_off = info.phase + 1 < ph.num_phases() && t == ph.StartTime(info.phase + 1);
  return touch_down || lift_off;
}

int PlanningProblem::num_parameters() const { return problem_->NumParameters(); }
int PlanningProblem::num_residuals() const { return problem_->NumResiduals(); }

}  // namespace vertebra
