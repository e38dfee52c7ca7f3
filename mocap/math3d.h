// math3d.h: the small 3D vector / rotation-matrix toolkit used by the mocap
// readers and forward kinematics.
//
// Conventions: column vectors (v' = M * v); Mat3 is stored row-major
// (m[row][col]); angles passed to the Rotation* helpers are in DEGREES and the
// rotations are right-handed (counter-clockwise when looking down the axis
// towards the origin). Units of Vec3 are whatever the caller uses (file units
// or metres); nothing here converts units.
#ifndef TRANSMOMO_MOCAP_MATH3D_H_
#define TRANSMOMO_MOCAP_MATH3D_H_

#include <cmath>

namespace transmomo::mocap {

struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;

  double& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
};

inline Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator*(double s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline Vec3 operator*(const Vec3& a, double s) { return s * a; }
inline double Dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double Norm(const Vec3& a) { return std::sqrt(Dot(a, a)); }
// Linear interpolation: a at t = 0, b at t = 1.
inline Vec3 Lerp(const Vec3& a, const Vec3& b, double t) { return a + t * (b - a); }

// 3x3 matrix, row-major, acting on column vectors.
struct Mat3 {
  double m[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};  // identity by default

  static Mat3 Identity() { return Mat3(); }
};

Mat3 operator*(const Mat3& a, const Mat3& b);
Vec3 operator*(const Mat3& a, const Vec3& v);
Mat3 Transpose(const Mat3& a);  // == inverse for rotation matrices

// Elementary rotations about the X, Y, Z axes by `degrees`.
Mat3 RotationX(double degrees);
Mat3 RotationY(double degrees);
Mat3 RotationZ(double degrees);
// Rotation about axis index 0 = X, 1 = Y, 2 = Z.
Mat3 RotationAboutAxis(int axis, double degrees);

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegreesPerRadian = 180.0 / kPi;

}  // namespace transmomo::mocap

#endif  // TRANSMOMO_MOCAP_MATH3D_H_
