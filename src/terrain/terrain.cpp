#include "vertebra/terrain/terrain.h"

#include <cmath>

namespace vertebra {

void Terrain::CalcNormalFromDerivatives(const HeightDerivatives& d, Vec3* n, Mat32* dn_dxy) {
  // u = (-h_x, -h_y, 1), n = u / |u|, dn/du = (I - n n^T) / |u|, du/d(x,y) = [-H; 0].
  const Vec3 u(-d.grad.x(), -d.grad.y(), 1.0);
  const double norm = u.norm();
  const Vec3 nn = u / norm;
  if (n) *n = nn;
  if (dn_dxy) {
    Mat32 du = Mat32::Zero();
    du.topRows<2>() = -d.hess;
    *dn_dxy = (Mat3::Identity() - nn * nn.transpose()) * du / norm;
  }
}

void Terrain::CalcNormal(double x, double y, Vec3* n, Mat32* dn_dxy) const {
  CalcNormalFromDerivatives(CalcHeightDerivatives(x, y), n, dn_dxy);
}

Vec3 Terrain::Normal(double x, double y) const {
  Vec3 n;
  CalcNormal(x, y, &n, nullptr);
  return n;
}

Mat32 Terrain::NormalJacobian(double x, double y) const {
  Mat32 J;
  CalcNormal(x, y, nullptr, &J);
  return J;
}

}  // namespace vertebra
