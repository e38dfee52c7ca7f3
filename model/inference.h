// The model's inference entry on plain buffers (no LibTorch in this header): encode a cleaned
// clip into codes, decode codes, and retarget one clip onto a body given as a cleaned clip or
// as stored codes, by any method and view (RetargetSpec). Everything the network needs around
// it happens inside: the network's frame rate (network_rate.h: clips under 29 fps go through
// it resampled to 30 fps and come back at their own frames), the fast path, the lifting, the
// target's encode and the source's in one batched pass where the method allows it.
//
// Shapes and units where data crosses: poses [frames, 15, 2] pixels of their frame (x right,
// y down), codes as model/codes.h states them, results in the target's pixels at the source's
// frames. Thread-safe: every method is const; calls may run concurrently.
#ifndef TRANSMOMO_MODEL_INFERENCE_H_
#define TRANSMOMO_MODEL_INFERENCE_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "model/codes.h"

namespace transmomo {

class Retargeter;

// A cleaned 2D clip as the network takes it: every point present (keypoint_preparation.h).
struct PoseRows {
  int64_t frames = 0;         // >= 1
  const float* xy = nullptr;  // [frames, 15, 2] pixels; must outlive the call
  double fps = 0;             // frames per second, > 0
  int width = 0, height = 0;  // its frame, pixels (the frame of the codes made of it)
};

// Which codes Encode makes.
enum class CodeSet {
  // The motion code at the clip's own frames (it decodes back to them), the body and view
  // codes and the placement: what the Encode RPC returns.
  kMotionAndStructure,
  // The body and view codes, the placement, the 3D limb lengths and the lift geometry, the
  // structure taken at the network's rate: what an actor profile keeps.
  kProfile,
};

// How a retarget makes its result (docs/api.md compares them on the ground-truth benchmark).
enum class RetargetMethod {
  kDecoder,      // the network's decode of the source's motion with the target's body code
  kLiftedLimbs,  // the source's 2D, every limb scaled by the ratio of the bodies' 3D lengths
  kLifted3d,     // the source's 2D lifted to 3D, limbs set to the target's lengths, projected
};

// Which view a retarget is seen in: the target's, the source's, or the source's turned by a yaw
// about the vertical axis (RetargetSpec::yaw radians; positive turns the body clockwise seen
// from above).
enum class ViewMode { kTarget, kSource, kYaw };

// One retarget: the motion of `source` on the body of the target, which is either a cleaned clip
// (target_pose.frames > 0, encoded in the same call) or the codes of one (target_codes; what an
// actor profile keeps).
struct RetargetSpec {
  PoseRows source;
  PoseRows target_pose;
  const Codes* target_codes = nullptr;  // must outlive the call
  RetargetMethod method = RetargetMethod::kLifted3d;
  ViewMode view = ViewMode::kTarget;
  double yaw = 0;  // radians; only with ViewMode::kYaw
  // Placed on the source's stage (Retargeter::OnSourceStage: where the source stood, at its
  // size; a scene's people) instead of in the target's picture.
  bool on_source_stage = false;
};

// What is wrong with `spec`, "" when nothing: no target or two, a method without what it needs
// of stored codes (kLiftedLimbs: kNumLimbGroups limb lengths; kLifted3d: the lift geometry),
// kLiftedLimbs in another view than the source's, a yaw without ViewMode::kYaw.
std::string RetargetSpecProblem(const RetargetSpec& spec);

struct RetargetOutcome {
  Decoded decoded;  // the source's frames, the target's pixels
  // An inline target's codes as Encode(kProfile) makes them (without the limb lengths and the
  // lift for kDecoder, which does not need them); empty for stored codes.
  Codes target_codes;
};

// A scene: several people of one clip (one track each), each onto their own body, in one call.
// Each person is retargeted in their own view (the formation's facings kept) and placed on the
// scene's stage: where their source stood, at their source's size, on their source's hip path
// (Retargeter::OnSourceStage), so the people keep their places, relative sizes and depth
// order; their targets give the bodies' proportions. Results are in the scene's pixels.
struct ScenePerson {
  PoseRows source;       // this person's frames of the scene, [frames, 15, 2] scene pixels
  PoseRows target_pose;  // an inline target (frames > 0), or
  const Codes* target_codes = nullptr;  // stored codes (must outlive the call)
};
struct SceneSpec {
  std::vector<ScenePerson> people;  // at least one
  RetargetMethod method = RetargetMethod::kLifted3d;
};

// What is wrong with `spec`, "" when nothing: no people, or a person's target as
// RetargetSpecProblem finds it in the source's view ("person 2: no target").
std::string SceneSpecProblem(const SceneSpec& spec);

class Inference {
 public:
  // Loads a model file (model_file.h format).
  static absl::StatusOr<std::unique_ptr<Inference>> Load(const std::string& model_path);
  ~Inference();

  const std::string& version() const;

  Codes Encode(const PoseRows& clip, CodeSet set) const;
  // Decodes codes.motion with codes.body and codes.view, placed with codes.placement, projected
  // at `yaw` radians; shapes as model/codes.h states them.
  Decoded Decode(const Codes& codes, double yaw) const;
  // `spec` must have no RetargetSpecProblem.
  RetargetOutcome Retarget(const RetargetSpec& spec) const;

  // `spec` must have no SceneSpecProblem. One outcome per person, in `spec.people`'s order, at
  // that person's frames. With kLifted3d (the default) every source's and inline target's codes
  // come from one batched pass; the other methods run person by person (Retarget on the stage).
  std::vector<RetargetOutcome> RetargetScene(const SceneSpec& spec) const;

  // The intra-op threads LibTorch runs this thread's calls on.
  static void SetThreadsOfThisThread(int threads);

 private:
  explicit Inference(std::unique_ptr<const Retargeter> retargeter);
  std::unique_ptr<const Retargeter> retargeter_;
};

}  // namespace transmomo

#endif  // TRANSMOMO_MODEL_INFERENCE_H_
