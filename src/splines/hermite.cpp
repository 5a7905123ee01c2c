#include "vertebra/splines/hermite.h"

namespace vertebra {

HermiteBasis CalcHermiteBasis(double dt, double tau) {
  const double inv_dt = 1.0 / dt;
  const double s = tau * inv_dt;
  const double s2 = s * s;
  const double s3 = s2 * s;
  HermiteBasis b;
  // Value.
  b.value[kHermiteX0] = 2.0 * s3 - 3.0 * s2 + 1.0;
  b.value[kHermiteXd0] = dt * (s3 - 2.0 * s2 + s);
  b.value[kHermiteX1] = -2.0 * s3 + 3.0 * s2;
  b.value[kHermiteXd1] = dt * (s3 - s2);
  // d/dtau = (1/dt) d/ds.
  b.first[kHermiteX0] = inv_dt * (6.0 * s2 - 6.0 * s);
  b.first[kHermiteXd0] = 3.0 * s2 - 4.0 * s + 1.0;
  b.first[kHermiteX1] = inv_dt * (-6.0 * s2 + 6.0 * s);
  b.first[kHermiteXd1] = 3.0 * s2 - 2.0 * s;
  // d2/dtau2 = (1/dt^2) d2/ds2.
  b.second[kHermiteX0] = inv_dt * inv_dt * (12.0 * s - 6.0);
  b.second[kHermiteXd0] = inv_dt * (6.0 * s - 4.0);
  b.second[kHermiteX1] = inv_dt * inv_dt * (-12.0 * s + 6.0);
  b.second[kHermiteXd1] = inv_dt * (6.0 * s - 2.0);
  return b;
}

}  // namespace vertebra
