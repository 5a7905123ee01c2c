// Constraint residual blocks and their families.
//
// A Constraint is a ceres::CostFunction whose residual vector is the raw
// constraint value c(x), divided by the family's scale so that
// c * scale() is in the family's natural unit (m, rad, N, m/s^2, ...).
// Each row is an equality (c = 0) or an inequality (c <= 0). Constraints are
// wrapped by AugmentedLagrangianResidual before they enter the problem; their
// pure form is what the gradient tests probe.
#pragma once

#include <string>
#include <vector>

#include <ceres/cost_function.h>

#include "vertebra/problem/constraint_families.h"
#include "vertebra/problem/spline_access.h"

namespace vertebra {

// ConstraintFamily, its name and unit, and the families table: constraint_families.h.

enum class RowType { kEquality, kInequality };  // inequality rows mean c <= 0

class Constraint : public ceres::CostFunction {
 public:
  Constraint(ConstraintFamily family, double time, double scale)
      : family_(family), time_(time), scale_(scale) {}

  ConstraintFamily family() const { return family_; }
  double time() const { return time_; }     // sample time [s] (or a phase's start)
  double scale() const { return scale_; }   // natural units per residual unit
  const std::vector<RowType>& row_types() const { return row_types_; }
  const ParameterList& parameters() const { return params_; }

  // Largest violation of this block, in natural units, at the given
  // parameter values (equalities |c|, inequalities max(0, c)).
  double Violation(double const* const* parameters) const;
  // The same at the current values of its own parameter blocks.
  double CurrentViolation() const { return Violation(params_.blocks().data()); }

  // The violation the report, the progress line and the stopping test use, in
  // the family's natural unit (FamilyInfo::violation). By default Violation;
  // a family whose residual is a scaled proxy (dynamics) measures the true
  // quantity instead. +inf when not finite.
  virtual double NaturalViolation(double const* const* parameters) const { return Violation(parameters); }
  double CurrentNaturalViolation() const { return NaturalViolation(params_.blocks().data()); }

  // Whether the augmented-Lagrangian wrapper may first evaluate the residual alone
  // and skip the Jacobian when no row is active (it would zero it anyway). The result
  // is the same either way. Default: for every inequality-only block. At the headline's
  // solution 85 % of the constraint rows' J^T J work belongs to inactive inequality
  // blocks (range of motion, leg joint position and velocity, torso joint torque), and
  // skipping their Jacobians took 13 % off the evaluation time with the same plan.
  virtual bool PreferResidualFirst() const { return inequality_only_; }

  // Rows the augmented-Lagrangian wrapper hands to Ceres (its "slots"); the
  // constraint's own rows stay num_residuals(). An inequality-only block has
  // ceil(n / 2) slots: its active rows fill them in order, and rows beyond the
  // last slot are merged into it as sqrt(sum e_i^2) (the cost is the same; the
  // Gauss-Newton model loses curvature only when more rows than slots are
  // active). Most of these blocks are lower/upper pairs of one quantity, of
  // which at most one side is active, so ceil(n / 2) slots are exact there.
  int AugmentedLagrangianSlots() const { return inequality_only_ ? (num_residuals() + 1) / 2 : num_residuals(); }

 protected:
  // Call once the parameter list is complete: sets Ceres' block sizes.
  void Finalize(std::vector<RowType> row_types);
  ParameterList params_;

 private:
  ConstraintFamily family_;
  double time_;
  double scale_;
  std::vector<RowType> row_types_;
  bool inequality_only_ = false;
};

}  // namespace vertebra
