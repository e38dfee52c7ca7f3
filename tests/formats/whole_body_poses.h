// Hand-made hands, faces and feet for the whole-body formats tests (pixels, [points, 3] flat,
// formats/body_parts.h orders), beside body_poses.h's standing person.
#ifndef TRANSMOMO_TESTS_FORMATS_WHOLE_BODY_POSES_H_
#define TRANSMOMO_TESTS_FORMATS_WHOLE_BODY_POSES_H_

#include <vector>

#include "tests/formats/body_poses.h"

namespace transmomo::formats::testing {

// `points` points on a small grid starting at (x0, y0): point i at (x0 + 3 (i % 7),
// y0 + 4 (i / 7)), all with `confidence`.
inline std::vector<float> Grid(int points, float x0, float y0, float confidence = 0.75f) {
  std::vector<float> k;
  for (int i = 0; i < points; ++i) {
    k.insert(k.end(), {x0 + 3.f * (i % 7), y0 + 4.f * (i / 7), confidence});
  }
  return k;
}

// A 21-point hand near the body's wrist.
inline std::vector<float> HandAt(const Point& wrist, float confidence = 0.75f) {
  return Grid(21, wrist.x, wrist.y, confidence);
}

// A `points`-point face (68 or 70) around the nose.
inline std::vector<float> FaceAt(const Point& nose, int points = 70, float confidence = 0.75f) {
  return Grid(points, nose.x - 10, nose.y - 12, confidence);
}

// The 6 feet of `b` (LBigToe, LSmallToe, LHeel, RBigToe, RSmallToe, RHeel).
inline std::vector<float> Feet(const Body& b, float c = 0.8f) {
  return Flatten({b.l_big_toe, b.l_small_toe, b.l_heel, b.r_big_toe, b.r_small_toe, b.r_heel}, c);
}

// `k` with every point missing (0, 0, 0).
inline std::vector<float> Zeros(const std::vector<float>& k) {
  return std::vector<float>(k.size(), 0.f);
}

}  // namespace transmomo::formats::testing

#endif  // TRANSMOMO_TESTS_FORMATS_WHOLE_BODY_POSES_H_
