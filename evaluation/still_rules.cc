// Pose-alignment rules of video pipelines; see still_rules.h.
#include "evaluation/still_rules.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <tuple>
#include <utility>
#include <vector>

#include "model/skeleton.h"

namespace transmomo {
namespace {

double Dist(const float (*p)[2], int a, int b) {
  return std::hypot(p[a][0] - p[b][0], p[a][1] - p[b][1]);
}

double Ratio(double num, double den) {
  const double r = num / den;
  return std::isfinite(r) ? r : 1.0;
}

// Segment ratio |R a-b| / |F a-b|.
double SegmentRatio(const float (*r)[2], const float (*f)[2], int a, int b) {
  return Ratio(Dist(r, a, b), Dist(f, a, b));
}

// Midpoint distance |mid(a1, a2) - b| of a pose.
double MidDist(const float (*p)[2], int a1, int a2, int b) {
  return std::hypot(0.5 * (p[a1][0] + p[a2][0]) - p[b][0], 0.5 * (p[a1][1] + p[a2][1]) - p[b][1]);
}

// q = base + s (p_child - p_parent).
void Rebuild(const float* base, const float* child, const float* parent, double s, float* q) {
  for (int d = 0; d < 2; ++d) q[d] = static_cast<float>(base[d] + s * (child[d] - parent[d]));
}

torch::Tensor Prepare(const torch::Tensor& x) { return x.to(torch::kFloat32).contiguous(); }

}  // namespace

torch::Tensor MusePoseAlign(const torch::Tensor& source, const torch::Tensor& still,
                            int64_t calibration_frame) {
  const auto src = Prepare(source), ref = Prepare(still);
  const int64_t t = src.size(0);
  const auto* s = reinterpret_cast<const float(*)[kNumJoints][2]>(src.data_ptr<float>());
  const auto* r = reinterpret_cast<const float(*)[2]>(ref.data_ptr<float>());
  const auto* f = s[std::min(calibration_frame, t - 1)];
  const double neck = SegmentRatio(r, f, kNose, kNeck);
  const double shoulder = SegmentRatio(r, f, kRShoulder, kLShoulder);
  const double arm_upper =
      0.5 * (SegmentRatio(r, f, kRShoulder, kRElbow) + SegmentRatio(r, f, kLShoulder, kLElbow));
  const double arm_lower =
      0.5 * (SegmentRatio(r, f, kRElbow, kRWrist) + SegmentRatio(r, f, kLElbow, kLWrist));
  const double body_len = Ratio(MidDist(r, kRHip, kLHip, kNeck), MidDist(f, kRHip, kLHip, kNeck));
  const double leg_upper =
      0.5 * (SegmentRatio(r, f, kRHip, kRKnee) + SegmentRatio(r, f, kLHip, kLKnee));
  const double leg_lower =
      0.5 * (SegmentRatio(r, f, kRKnee, kRAnkle) + SegmentRatio(r, f, kLKnee, kLAnkle));
  auto out = torch::empty_like(src);
  auto* o = reinterpret_cast<float(*)[kNumJoints][2]>(out.data_ptr<float>());
  for (int64_t i = 0; i < t; ++i) {
    const auto* p = s[i];
    auto* q = o[i];
    q[kNeck][0] = p[kNeck][0];
    q[kNeck][1] = p[kNeck][1];
    Rebuild(p[kNeck], p[kNose], p[kNeck], neck, q[kNose]);
    for (auto [sh, el, wr] : {std::make_tuple(kRShoulder, kRElbow, kRWrist),
                              std::make_tuple(kLShoulder, kLElbow, kLWrist)}) {
      Rebuild(p[kNeck], p[sh], p[kNeck], shoulder, q[sh]);
      Rebuild(q[sh], p[el], p[sh], arm_upper, q[el]);
      Rebuild(q[el], p[wr], p[el], arm_lower, q[wr]);
    }
    Rebuild(p[kNeck], p[kMidHip], p[kNeck], body_len, q[kMidHip]);
    for (auto [hip, knee, ankle] :
         {std::make_tuple(kRHip, kRKnee, kRAnkle), std::make_tuple(kLHip, kLKnee, kLAnkle)}) {
      Rebuild(p[kNeck], p[hip], p[kNeck], body_len, q[hip]);
      Rebuild(q[hip], p[knee], p[hip], leg_upper, q[knee]);
      Rebuild(q[knee], p[ankle], p[knee], leg_lower, q[ankle]);
    }
  }
  return out;
}

torch::Tensor UniAnimateAlign(const torch::Tensor& source, const torch::Tensor& still,
                              int64_t calibration_frame) {
  const auto ref = Prepare(still);
  const auto* r = reinterpret_cast<const float(*)[2]>(ref.data_ptr<float>());
  const int64_t t = source.size(0);
  auto frame = Prepare(source[std::min(calibration_frame, t - 1)]);
  const auto* f = reinterpret_cast<const float(*)[2]>(frame.data_ptr<float>());
  auto mid_y = [](const float(*p)[2], int a, int b) { return 0.5 * (p[a][1] + p[b][1]); };
  const double x_ratio =
      Ratio(r[kLShoulder][0] - r[kRShoulder][0], f[kLShoulder][0] - f[kRShoulder][0]);
  const double y_ratio = Ratio(mid_y(r, kRHip, kLHip) - mid_y(r, kRShoulder, kLShoulder),
                               mid_y(f, kRHip, kLHip) - mid_y(f, kRShoulder, kLShoulder));
  auto scale = torch::tensor({static_cast<float>(x_ratio), static_cast<float>(y_ratio)});
  auto out = (Prepare(source) * scale).contiguous();
  const auto f_scaled = (frame * scale).contiguous();
  const auto* g = reinterpret_cast<const float(*)[2]>(f_scaled.data_ptr<float>());
  // (parent, child, ratio); each moves the child's subtree.
  struct Step {
    int parent, child;
    double ratio;
  };
  std::vector<Step> steps;
  for (auto [a, b] :
       {std::pair{kNeck, kNose}, std::pair{kNeck, kRShoulder}, std::pair{kNeck, kLShoulder},
        std::pair{kRShoulder, kRElbow}, std::pair{kRElbow, kRWrist}, std::pair{kLShoulder, kLElbow},
        std::pair{kLElbow, kLWrist}, std::pair{kRHip, kRKnee}, std::pair{kRKnee, kRAnkle},
        std::pair{kLHip, kLKnee}, std::pair{kLKnee, kLAnkle}}) {
    steps.push_back({a, b, SegmentRatio(r, g, a, b)});
  }
  auto* o = reinterpret_cast<float(*)[kNumJoints][2]>(out.data_ptr<float>());
  for (int64_t i = 0; i < t; ++i) {
    auto* q = o[i];
    for (const auto& st : steps) {
      const float dx = static_cast<float>((q[st.child][0] - q[st.parent][0]) * (st.ratio - 1));
      const float dy = static_cast<float>((q[st.child][1] - q[st.parent][1]) * (st.ratio - 1));
      for (int j = 0; j < kNumJoints; ++j) {
        if (IsAncestor(st.child, j)) {
          q[j][0] += dx;
          q[j][1] += dy;
        }
      }
    }
  }
  return out;
}

}  // namespace transmomo
