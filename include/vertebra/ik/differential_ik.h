// Differential inverse kinematics of one leg (Eq. 3-10), relative to the
// torso segment S that carries it, including the segment's own motion.
//
// With r_IF = r_IS + R_IS r_SF_S and the segment twist (omega, v) =
// (omega_IS_S, v_IS_S) and its rate (omegad, vd) = (d/dt omega_IS_S,
// d/dt v_IS_S) (notation.md: R_IS^T rdd_IS = vd + omega x v), the foot motion
// relative to S, in S coordinates, is
//   v_SF_S = R_IS^T rd_IF - v - omega x r_SF_S
//   a_SF_S = R_IS^T rdd_IF - (vd + omega x v) - omegad x r_SF_S
//            - omega x (omega x r_SF_S) - 2 omega x v_SF_S.
// (The thesis's shorthand v_jee = v_ee - v_tj, J_jee = J_ee - J_tj omits the
// omega terms.) Joint rates and accelerations then follow from the leg
// Jacobian J = J_r_SF (3 x n, in S) by damped least squares (Eq. A-14):
//   qd  = DLS(J) v_SF_S,   qdd = DLS(J) (a_SF_S - Jd qd).
#pragma once

#include <Eigen/Geometry>

#include "vertebra/common/spatial.h"
#include "vertebra/common/status.h"
#include "vertebra/ik/damped_least_squares.h"
#include "vertebra/model/leg_chain.h"

namespace vertebra {

// Motion of a torso segment S.
struct SegmentMotion {
  Eigen::Isometry3d X_IS = Eigen::Isometry3d::Identity();  // pose of S in I
  Vec6 V_IS_S = Vec6::Zero();  // twist (omega_IS_S [rad/s]; v_IS_S [m/s]), in S
  Vec6 A_IS_S = Vec6::Zero();  // its rate (d/dt omega_IS_S [rad/s^2]; d/dt v_IS_S [m/s^2]), in S
};

// Foot position [m], velocity [m/s] and acceleration [m/s^2] relative to S, in S.
struct FootMotionInSegment {
  Vec3 r_SF_S = Vec3::Zero();
  Vec3 v_SF_S = Vec3::Zero();
  Vec3 a_SF_S = Vec3::Zero();
};

// Converts world foot motion (r_IF_I [m], rd_IF_I [m/s], rdd_IF_I [m/s^2])
// into motion relative to the moving segment S (formulas above).
FootMotionInSegment CalcFootMotionInSegment(const SegmentMotion& segment, const Vec3& r_IF_I,
                                            const Vec3& rd_IF_I, const Vec3& rdd_IF_I);

struct DifferentialIkReport {
  DlsReport dls;                  // singularity measures of J at q
  double velocity_error = 0.0;    // [m/s]   |J qd - v_SF_S|
  double acceleration_error = 0.0;// [m/s^2] |J qdd + Jd qd - a_SF_S|
};

class LegDifferentialIk {
 public:
  static Result<LegDifferentialIk> Create(const LegChain& chain, const DlsOptions& options = {});

  int num_joints() const { return kin_.num_joints(); }
  const LegKinematics& kinematics() const { return kin_; }
  const DlsOptions& options() const { return options_; }

  // q: leg joint positions [rad] (size n, e.g. from LegIk); v_SF_S [m/s] and
  // a_SF_S [m/s^2]: foot motion relative to S, in S. Outputs qd [rad/s] and
  // qdd [rad/s^2] (resized to n; qdd may be nullptr). J_out (optional): the
  // Jacobian J_r_SF at q, in S. No allocation.
  DifferentialIkReport Calc(const Eigen::Ref<const Eigen::VectorXd>& q, const Vec3& v_SF_S,
                            const Vec3& a_SF_S, LegVector* qd, LegVector* qdd,
                            LegJacobian* J_out = nullptr) const;

  // The same from the joint frames at q (LegIk::Solve or
  // LegKinematics::CalcJointFrames): no forward kinematics.
  DifferentialIkReport CalcFromFrames(const LegFrames& frames,
                                      const Eigen::Ref<const Eigen::VectorXd>& q,
                                      const Vec3& v_SF_S, const Vec3& a_SF_S, LegVector* qd,
                                      LegVector* qdd, LegJacobian* J_out = nullptr) const;

  // World-frame form: converts with CalcFootMotionInSegment (using the given
  // foot position r_IF_I for the omega terms), then calls Calc (or
  // CalcFromFrames when the frames at q are given).
  DifferentialIkReport CalcFromWorld(const Eigen::Ref<const Eigen::VectorXd>& q,
                                     const SegmentMotion& segment, const Vec3& r_IF_I,
                                     const Vec3& rd_IF_I, const Vec3& rdd_IF_I, LegVector* qd,
                                     LegVector* qdd, LegJacobian* J_out = nullptr,
                                     const LegFrames* frames = nullptr) const;

 private:
  LegDifferentialIk(LegKinematics kin, const DlsOptions& options)
      : kin_(std::move(kin)), options_(options) {}
  LegKinematics kin_;
  DlsOptions options_;
};

}  // namespace vertebra
