// motion_clip.cc: forward kinematics and in-place edits of a MotionClip.
#include "mocap/motion_clip.h"

#include <algorithm>

namespace transmomo::mocap {

void ComputeGlobalPositions(const MotionClip& clip, int frame, std::vector<Vec3>* out) {
  const int n = clip.num_joints();
  out->resize(n);
  std::vector<Mat3> global_rot(n);
  const size_t base = static_cast<size_t>(frame) * n;
  for (int j = 0; j < n; ++j) {
    const int parent = clip.skeleton.joints[j].parent;
    const Mat3& local_rot = clip.rotations[base + j];
    const Vec3& local_t = clip.translations[base + j];
    if (parent < 0) {
      global_rot[j] = local_rot;
      (*out)[j] = local_t;
    } else {
      global_rot[j] = global_rot[parent] * local_rot;
      (*out)[j] = (*out)[parent] + global_rot[parent] * local_t;
    }
  }
}

std::vector<Vec3> ComputeGlobalPositions(const MotionClip& clip, int frame) {
  std::vector<Vec3> out;
  ComputeGlobalPositions(clip, frame, &out);
  return out;
}

void ScaleJointTranslations(int joint, double factor, MotionClip* clip) {
  if (joint <= 0 || joint >= clip->num_joints()) return;
  Joint& j = clip->skeleton.joints[joint];
  j.offset = factor * j.offset;
  const int n = clip->num_joints();
  for (int f = 0; f < clip->num_frames; ++f) {
    Vec3& t = clip->translations[static_cast<size_t>(f) * n + joint];
    t = factor * t;
  }
}

void DropLeadingFrames(int count, MotionClip* clip) {
  count = std::clamp(count, 0, clip->num_frames);
  if (count == 0) return;
  const size_t cut = static_cast<size_t>(count) * clip->num_joints();
  clip->rotations.erase(clip->rotations.begin(), clip->rotations.begin() + cut);
  clip->translations.erase(clip->translations.begin(), clip->translations.begin() + cut);
  clip->num_frames -= count;
  clip->info.dropped_leading_frames += count;
}

}  // namespace transmomo::mocap
