// A hand-made standing person (pixels, facing the camera) in the detector layouts, for the
// formats tests: the same body as BODY_25, BODY_25B, COCO-18, COCO-17 and our 15 joints.
#ifndef TRANSMOMO_TESTS_FORMATS_BODY_POSES_H_
#define TRANSMOMO_TESTS_FORMATS_BODY_POSES_H_

#include <array>
#include <vector>

namespace transmomo::formats::testing {

struct Point {
  float x, y;
};

// The person's points by name, shifted by (dx, dy).
struct Body {
  Point nose, neck, r_shoulder, r_elbow, r_wrist, l_shoulder, l_elbow, l_wrist, mid_hip, r_hip,
      r_knee, r_ankle, l_hip, l_knee, l_ankle, r_eye, l_eye, r_ear, l_ear, l_big_toe, l_small_toe,
      l_heel, r_big_toe, r_small_toe, r_heel, head_top;
};

inline Body StandingBody(float dx = 0, float dy = 0, float scale = 1) {
  auto p = [&](float x, float y) { return Point{dx + scale * x, dy + scale * y}; };
  return {p(320, 100), p(320, 140), p(290, 140), p(280, 200), p(275, 255), p(350, 140), p(360, 200),
          p(365, 255), p(320, 250), p(302, 250), p(300, 330), p(298, 410), p(338, 250), p(340, 330),
          p(342, 410), p(314, 94),  p(326, 94),  p(306, 98),  p(334, 98),  p(350, 420), p(355, 418),
          p(338, 415), p(290, 420), p(285, 418), p(302, 415), p(320, 70)};
}

inline std::vector<float> Flatten(const std::vector<Point>& points, float confidence) {
  std::vector<float> out;
  for (const Point& q : points) out.insert(out.end(), {q.x, q.y, confidence});
  return out;
}

inline std::vector<float> Ours(const Body& b, float c = 0.8f) {
  return Flatten({b.nose, b.neck, b.r_shoulder, b.r_elbow, b.r_wrist, b.l_shoulder, b.l_elbow,
                  b.l_wrist, b.mid_hip, b.r_hip, b.r_knee, b.r_ankle, b.l_hip, b.l_knee, b.l_ankle},
                 c);
}

inline std::vector<float> Body25(const Body& b, float c = 0.8f) {
  return Flatten(
      {b.nose,    b.neck,      b.r_shoulder,  b.r_elbow, b.r_wrist, b.l_shoulder, b.l_elbow,
       b.l_wrist, b.mid_hip,   b.r_hip,       b.r_knee,  b.r_ankle, b.l_hip,      b.l_knee,
       b.l_ankle, b.r_eye,     b.l_eye,       b.r_ear,   b.l_ear,   b.l_big_toe,  b.l_small_toe,
       b.l_heel,  b.r_big_toe, b.r_small_toe, b.r_heel},
      c);
}

inline std::vector<float> Body25B(const Body& b, float c = 0.8f) {
  return Flatten(
      {b.nose,    b.l_eye,     b.r_eye,       b.l_ear,   b.r_ear,    b.l_shoulder, b.r_shoulder,
       b.l_elbow, b.r_elbow,   b.l_wrist,     b.r_wrist, b.l_hip,    b.r_hip,      b.l_knee,
       b.r_knee,  b.l_ankle,   b.r_ankle,     b.neck,    b.head_top, b.l_big_toe,  b.l_small_toe,
       b.l_heel,  b.r_big_toe, b.r_small_toe, b.r_heel},
      c);
}

inline std::vector<float> Coco18(const Body& b, float c = 0.8f) {
  return Flatten({b.nose, b.neck, b.r_shoulder, b.r_elbow, b.r_wrist, b.l_shoulder, b.l_elbow,
                  b.l_wrist, b.r_hip, b.r_knee, b.r_ankle, b.l_hip, b.l_knee, b.l_ankle, b.r_eye,
                  b.l_eye, b.r_ear, b.l_ear},
                 c);
}

inline std::vector<float> Coco17(const Body& b, float c = 0.8f) {
  return Flatten(
      {b.nose, b.l_eye, b.r_eye, b.l_ear, b.r_ear, b.l_shoulder, b.r_shoulder, b.l_elbow, b.r_elbow,
       b.l_wrist, b.r_wrist, b.l_hip, b.r_hip, b.l_knee, b.r_knee, b.l_ankle, b.r_ankle},
      c);
}

}  // namespace transmomo::formats::testing

#endif  // TRANSMOMO_TESTS_FORMATS_BODY_POSES_H_
