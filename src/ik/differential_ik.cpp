#include "vertebra/ik/differential_ik.h"

namespace vertebra {

FootMotionInSegment CalcFootMotionInSegment(const SegmentMotion& segment, const Vec3& r_IF_I,
                                            const Vec3& rd_IF_I, const Vec3& rdd_IF_I) {
  const Mat3 R_SI = segment.X_IS.linear().transpose();
  const Vec3 omega = segment.V_IS_S.head<3>();  // omega_IS_S [rad/s]
  const Vec3 v = segment.V_IS_S.tail<3>();      // v_IS_S [m/s]
  const Vec3 omegad = segment.A_IS_S.head<3>(); // [rad/s^2]
  const Vec3 vd = segment.A_IS_S.tail<3>();     // d/dt v_IS_S [m/s^2]
  FootMotionInSegment m;
  m.r_SF_S = R_SI * (r_IF_I - segment.X_IS.translation());
  m.v_SF_S = R_SI * rd_IF_I - v - omega.cross(m.r_SF_S);
  m.a_SF_S = R_SI * rdd_IF_I - (vd + omega.cross(v)) - omegad.cross(m.r_SF_S) -
             omega.cross(omega.cross(m.r_SF_S)) - 2.0 * omega.cross(m.v_SF_S);
  return m;
}

Result<LegDifferentialIk> LegDifferentialIk::Create(const LegChain& chain,
                                                    const DlsOptions& options) {
  VERTEBRA_RETURN_IF_ERROR(options.Validate());
  Result<LegKinematics> kin = LegKinematics::Create(chain);
  if (!kin.ok()) return kin.status().WithContext("LegDifferentialIk");
  return LegDifferentialIk(std::move(*kin), options);
}

DifferentialIkReport LegDifferentialIk::Calc(const Eigen::Ref<const Eigen::VectorXd>& q,
                                             const Vec3& v_SF_S, const Vec3& a_SF_S,
                                             LegVector* qd, LegVector* qdd,
                                             LegJacobian* J_out) const {
  LegFrames frames;  // one forward kinematics pass for both J and the bias Jd qd
  kin_.CalcJointFrames(q, &frames);
  return CalcFromFrames(frames, q, v_SF_S, a_SF_S, qd, qdd, J_out);
}

DifferentialIkReport LegDifferentialIk::CalcFromFrames(const LegFrames& frames,
                                                       const Eigen::Ref<const Eigen::VectorXd>& q,
                                                       const Vec3& v_SF_S, const Vec3& a_SF_S,
                                                       LegVector* qd, LegVector* qdd,
                                                       LegJacobian* J_out) const {
  (void)q;  // the frames carry the configuration
  const auto& p = frames.origin_S;
  const auto& a = frames.axis_S;
  const Vec3& r = frames.r_SF_S;
  LegJacobian J;
  kin_.CalcFootJacobianFromAxes(p, a, r, &J);
  DampedLeastSquares dls(options_);  // fixed-capacity, lives on the stack
  DifferentialIkReport rep;
  rep.dls = dls.Factorize(J);
  dls.Solve(v_SF_S, qd);  // Eq. 3-10a with Eq. A-14
  rep.velocity_error = (J * *qd - v_SF_S).norm();
  if (qdd != nullptr) {
    const Vec3 bias = kin_.CalcFootBiasFromAxes(p, a, r, *qd);  // Jd qd [m/s^2]
    dls.Solve(a_SF_S - bias, qdd);                              // Eq. 3-10b
    rep.acceleration_error = (J * *qdd + bias - a_SF_S).norm();
  }
  if (J_out != nullptr) *J_out = J;
  return rep;
}

DifferentialIkReport LegDifferentialIk::CalcFromWorld(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                      const SegmentMotion& segment,
                                                      const Vec3& r_IF_I, const Vec3& rd_IF_I,
                                                      const Vec3& rdd_IF_I, LegVector* qd,
                                                      LegVector* qdd, LegJacobian* J_out,
                                                      const LegFrames* frames) const {
  const FootMotionInSegment m = CalcFootMotionInSegment(segment, r_IF_I, rd_IF_I, rdd_IF_I);
  if (frames != nullptr) return CalcFromFrames(*frames, q, m.v_SF_S, m.a_SF_S, qd, qdd, J_out);
  return Calc(q, m.v_SF_S, m.a_SF_S, qd, qdd, J_out);
}

}  // namespace vertebra
