// math3d.cc: matrix products and elementary rotations (degrees) for math3d.h.
#include "mocap/math3d.h"

namespace transmomo::mocap {

Mat3 operator*(const Mat3& a, const Mat3& b) {
  Mat3 r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      r.m[i][j] = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j] + a.m[i][2] * b.m[2][j];
    }
  }
  return r;
}

Vec3 operator*(const Mat3& a, const Vec3& v) {
  return {a.m[0][0] * v.x + a.m[0][1] * v.y + a.m[0][2] * v.z,
          a.m[1][0] * v.x + a.m[1][1] * v.y + a.m[1][2] * v.z,
          a.m[2][0] * v.x + a.m[2][1] * v.y + a.m[2][2] * v.z};
}

Mat3 Transpose(const Mat3& a) {
  Mat3 r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r.m[i][j] = a.m[j][i];
  }
  return r;
}

Mat3 RotationAboutAxis(int axis, double degrees) {
  const double rad = degrees / kDegreesPerRadian;
  const double c = std::cos(rad);
  const double s = std::sin(rad);
  Mat3 r;
  switch (axis) {
    case 0:  // X
      r.m[1][1] = c;
      r.m[1][2] = -s;
      r.m[2][1] = s;
      r.m[2][2] = c;
      break;
    case 1:  // Y
      r.m[0][0] = c;
      r.m[0][2] = s;
      r.m[2][0] = -s;
      r.m[2][2] = c;
      break;
    default:  // Z
      r.m[0][0] = c;
      r.m[0][1] = -s;
      r.m[1][0] = s;
      r.m[1][1] = c;
      break;
  }
  return r;
}

Mat3 RotationX(double degrees) { return RotationAboutAxis(0, degrees); }
Mat3 RotationY(double degrees) { return RotationAboutAxis(1, degrees); }
Mat3 RotationZ(double degrees) { return RotationAboutAxis(2, degrees); }

}  // namespace transmomo::mocap
