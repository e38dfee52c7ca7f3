// The operations the service offers, on prepared keypoints in pixels: encode a sequence into
// motion / body / view codes and its placement, decode any mix of codes to 3D and to 2D at any
// yaw, retarget the motion of one sequence onto the body (and by default the view) of another
// (codes are blended with code_blending.h). Any length of 1 frame or more is accepted: sequences
// are padded by reflection to a valid length (a multiple of 8, at least 24) and cropped back;
// sequences longer than `max_single_pass_frames` run in windows with 48 frames of context each
// side, with the body and view codes computed once for the whole clip, which reproduces the single
// pass.
//
// Thread-safe: every method is const and runs under torch::InferenceMode.
#ifndef TRANSMOMO_MODEL_RETARGETER_H_
#define TRANSMOMO_MODEL_RETARGETER_H_

#include <torch/torch.h>

#include <memory>
#include <optional>
#include <vector>

#include "model/model_file.h"
#include "model/placement.h"

namespace transmomo {

struct RetargeterOptions {
  int64_t max_single_pass_frames = 2048;  // longer inputs are windowed
  int64_t window_core_frames = 512;       // frames produced per window (a multiple of 8)
  int64_t window_context_frames = 48;     // extra frames each side (>= 45, a multiple of 8)
  // Post-processing: give every decoded 3D bone one length over the whole clip (the median of
  // its decoded lengths, left and right averaged), keeping each frame's bone directions.
  bool rigid_bones = false;
  // Body and view codes of clips longer than this many frames (a multiple of 8, >= 24; 0 = off):
  // the mean of the codes of windows of this length (half-overlapping, the last one ending at
  // the clip's end) instead of one pooling over the whole clip. The encoders were trained on
  // 64-frame windows; the view code's max pooling over a long clip sees a maximum over far
  // more frames than it ever did in training. Off by default (the reference pools globally).
  int64_t structure_window_frames = 0;
  // Encode and decode run on TimeMajorNetwork and the plain-loop learning-space passes (with
  // the same windows) instead of the LibTorch modules: the same results up to float rounding,
  // several times fewer operator calls. Not with rigid_bones or structure_window_frames (those
  // stay on the modules). false: always the LibTorch modules.
  bool fast_path = true;
};

class TimeMajorNetwork;
struct FlatStats;

// Rescales the bones of 3D joints [B, T, 15, 3] so that each limb group has one length per
// sequence: the median over frames of its lengths, left and right averaged. Directions kept.
torch::Tensor MakeBonesRigid(const torch::Tensor& joints3d);

// Per-limb-group lengths [B, 8] of joints [B, T, 15, D] (D = 2 or 3): the median over frames of
// each limb's length, left and right averaged. Units of the input.
torch::Tensor MedianGroupLengths(const torch::Tensor& joints);

// Joints [B, T, 15, D] with every frame's limb directions kept and the limb lengths set to
// `group_lengths` [B, 8] (propagated from the mid-hip outward; the mid-hip does not move).
torch::Tensor SetLimbLengths(const torch::Tensor& joints, const torch::Tensor& group_lengths);

struct EncodedSequence {
  // [L, 128], L = ceil(padded frames / 8), time-major (step l's 128 channels contiguous): the
  // serving network's layout, and the service's and the proto's.
  torch::Tensor motion;
  torch::Tensor body;  // [256]
  torch::Tensor view;  // [8]
  Placement placement;
  int64_t frames = 0;  // frames of the input (the decode is cropped to it)
  // Per-limb-group 3D lengths [8] of the network's decoded reconstruction of this sequence
  // (MedianGroupLengths), in body heights (pixels / placement.scale): the body's 3D
  // proportions as the network sees them. Set only when asked for (with_limb_lengths).
  torch::Tensor limb_lengths;
  // What the lifted-3D retarget needs (lifting.h), set with limb_lengths, in body heights:
  // lengths [8] (GroupLengthEstimates::floored: what the limbs are rescaled by in the source's
  // view), depth_lengths [8] (fused: the lift's depth and the rescale when the view turns),
  // facing (MeanFacing of the lifted sequence, radians) and, not kept in actor profiles, in the
  // sequence's pixels: the reconstruction recon3d [T, 15, 3] (x, depth, y) and the lifted
  // sequence lifted3d [T, 15, 3] (LiftRigid with depth_lengths).
  struct Lift {
    torch::Tensor lengths, depth_lengths;
    double facing = 0;
    torch::Tensor recon3d, lifted3d;
  } lift;
};

struct DecodedSequence {
  torch::Tensor joints3d;  // [frames, 15, 3] pixels: (x right, depth, y down), hip-anchored
  torch::Tensor joints2d;  // [frames, 15, 2] pixels: the 3D sequence projected at the yaw
};

// Yaw, in radians, about the vertical axis of the decoded 3D body, applied before projection.
// Positive turns the body clockwise seen from above (see perturbation.h).
class Retargeter {
 public:
  explicit Retargeter(ModelBundle model, RetargeterOptions options = {});

  const ModelBundle& model() const { return model_; }
  const std::string& version() const { return version_; }

  // joints: [T, 15, 2] pixels, complete (PrepareKeypoints), T >= 1. With with_structure false
  // only the motion code and the placement are computed (a retarget onto cached target codes).
  // With with_limb_lengths (and structure) also `limb_lengths` and `lift` (one more decode).
  EncodedSequence Encode(const torch::Tensor& joints, bool with_structure = true,
                         bool with_limb_lengths = false) const;
  // Only the body and view codes and the placement (what an actor profile keeps), and with
  // with_limb_lengths the limb lengths and the lift geometry (costs a motion encode and a
  // decode).
  EncodedSequence EncodeStructure(const torch::Tensor& joints,
                                  bool with_limb_lengths = false) const;

  // Encode(sequence, /*with_structure=*/true, /*with_limb_lengths=*/true) of each sequence, the
  // network's passes shared by the sequences on the fast path that fit one pass
  // (TimeMajorNetwork's batches: each layer one product over all their rows). A lifted 3D
  // retarget onto an inline target needs exactly this of both (its cost against one sequence's:
  // BM_RetargetLifted3d and BM_RetargetLifted3dCached, docs/performance.md).
  std::vector<EncodedSequence> EncodeWithLift(const std::vector<torch::Tensor>& sequences) const;

  // Decodes motion [L, 128] with body [256] and view [8], cropped to `frames` (<= 8L), placed
  // with `placement`, projected at `yaw`.
  DecodedSequence Decode(const torch::Tensor& motion, const torch::Tensor& body,
                         const torch::Tensor& view, const Placement& placement, int64_t frames,
                         double yaw = 0) const;

  // Motion of `source` on the body of `target`, seen with `view` (the target's by default),
  // placed in the target's picture (its scale and first-frame hip), in its pixels.
  DecodedSequence Retarget(const EncodedSequence& source, const EncodedSequence& target,
                           const torch::Tensor& view, double yaw = 0) const;

  // Lifted limb normalization: the source's own prepared 2D joints [T, 15, 2] (pixels, those it
  // was encoded from), every limb scaled by (target / source) 3D length of its group
  // (`limb_lengths` of both), the hip path scaled by target / source body scale and started at
  // the target's first-frame hip. It keeps the source's view and every detail of its 2D motion;
  // the network supplies the two bodies' 3D proportions, which 2D limb lengths alone get wrong
  // whenever a limb is foreshortened. joints3d: the source's decoded reconstruction with the
  // target's limb lengths, in the target's placement.
  DecodedSequence RetargetLiftedLimbs(const torch::Tensor& source_joints,
                                      const EncodedSequence& source,
                                      const EncodedSequence& target) const;

  // Lifted 3D retarget (lifting.h): the source's own prepared 2D joints [T, 15, 2] (pixels, those
  // it was encoded from) lifted to 3D with the depth of its reconstruction (smoothed over time),
  // every limb scaled by the ratio of the target's length to the source's (target.lift; the
  // source's computed at Encode with_limb_lengths), turned about the vertical axis and
  // projected, in the target's pixels. With `turn_to_target` the body turns from the source's
  // facing to the target's (the target's view; lengths from depth_lengths) and then by `yaw`;
  // without, it keeps the source's view (lengths from `lengths`) turned by `yaw`. Without a
  // turn the 2D is the source's limbs scaled by the length ratio, exactly. The hip path is scaled
  // by target / source body height, turned with the body (its depth from the reconstruction) and
  // started at the target's first-frame hip. joints3d: the lifted, rescaled and turned 3D (x,
  // depth, y), joints2d its projection. No network call: the source's lift (its recon3d and
  // lifted3d) was made by Encode.
  static DecodedSequence RetargetLifted3d(const torch::Tensor& source_joints,
                                          const EncodedSequence& source,
                                          const EncodedSequence& target, bool turn_to_target,
                                          double yaw = 0);

  // The stage of a scene (several people of one clip, each onto its own body): `target`'s
  // codes and lift geometry on `source`'s placement (its body height and first-frame mid-hip,
  // in the scene's pixels). A retarget onto it stands where the source stood, at the source's
  // size, on the source's hip path (a size ratio of 1): the people of a scene keep their
  // places, their sizes relative to each other (a child beside an adult stays smaller, people
  // further back stay higher and smaller) and so their depth order; the target gives the body's
  // proportions.
  static EncodedSequence OnSourceStage(const EncodedSequence& target,
                                       const EncodedSequence& source);

  // One person of a scene: their prepared joints [T, 15, 2] in the scene's pixels, and the body
  // to put them on: stored codes with the lift geometry (`target`, which must outlive the
  // call) or a prepared clip encoded in the call (`target_joints` [T', 15, 2], its pixels;
  // people given the same tensor share one encode).
  struct ScenePerson {
    torch::Tensor source;
    const EncodedSequence* target = nullptr;
    torch::Tensor target_joints;
  };
  struct SceneResult {
    std::vector<DecodedSequence> people;  // per person: [T, 15, *] in the scene's pixels
    // Per person: the inline target's codes and lift geometry (undefined tensors for stored
    // targets).
    std::vector<EncodedSequence> inline_targets;
  };
  // The lifted 3D retarget (RetargetLifted3d) of every person onto their target in their own
  // view, on the stage (OnSourceStage). The codes and reconstructions of every source and
  // inline target come from one batched pass (EncodeWithLift): N people cost one pass of N
  // rows, not N passes (BM_RetargetScene).
  SceneResult RetargetScene(const std::vector<ScenePerson>& people) const;

  // The padded length used for T frames: max(24, T rounded up to a multiple of 8).
  static int64_t PaddedLength(int64_t frames);
  // Pads [T, ...] along time to `length` by reflection (repeated for very short inputs).
  static torch::Tensor PadTime(const torch::Tensor& x, int64_t length);

 private:
  torch::Tensor ToNetwork(const torch::Tensor& joints, Placement* placement) const;
  torch::Tensor EncodeMotion(const torch::Tensor& x) const;  // [1,30,Tp] -> [1,128,Tp/8]
  // Body [256] and view [8] codes of network input x [1, 30, Tp] (structure_window_frames).
  void StructureCodes(const torch::Tensor& x, torch::Tensor* body, torch::Tensor* view) const;
  torch::Tensor DecodeLearning(const torch::Tensor& motion, const torch::Tensor& body,
                               const torch::Tensor& view) const;  // -> [1,45,8L]
  // limb_lengths and lift of e from its codes (motion, body, view, placement) and the joints
  // [T, 15, 2] pixels it was encoded from (decodes the reconstruction once).
  void SetLiftGeometry(const torch::Tensor& joints, EncodedSequence* e) const;
  // The same from the reconstruction recon3d [T, 15, 3] (pixels) already decoded.
  static void SetLiftGeometry(const torch::Tensor& joints, const torch::Tensor& recon3d,
                              EncodedSequence* e);

  // Encode and EncodeStructure: the codes asked for (the motion code, the body and view codes),
  // and the lift geometry (which needs both).
  EncodedSequence EncodeParts(const torch::Tensor& joints, bool motion, bool structure,
                              bool lift) const;
  // The fast path (options_.fast_path): the motion code and/or the body and view codes of
  // joints [T, 15, 2] pixels, and the placement, into *out.
  void EncodeFast(const torch::Tensor& joints, EncodedSequence* out, bool motion,
                  bool structure) const;
  // The fast path's ends: pixels [frames, 15, 2] -> the placement and the learning-space rows
  // x [PaddedLength(frames), 30]; decoded rows [frames, 45] -> joints placed in pixels.
  void FastInput(const float* pixels, int64_t frames, Placement* placement,
                 std::vector<float>* x) const;
  DecodedSequence FastOutput(const float* decoded, int64_t frames, const Placement& placement,
                             double yaw) const;
  bool EncodesFast(int64_t frames) const;
  bool DecodesFast(int64_t code_steps) const;
  DecodedSequence DecodeFast(const torch::Tensor& motion, const torch::Tensor& body,
                             const torch::Tensor& view, const Placement& placement, int64_t frames,
                             double yaw) const;

  // LibTorch forward() is non-const; in eval mode under InferenceMode it mutates nothing.
  mutable ModelBundle model_;
  RetargeterOptions options_;
  std::string version_;
  std::shared_ptr<const TimeMajorNetwork> fast_network_;
  std::shared_ptr<const FlatStats> flat_stats_;
};

}  // namespace transmomo

#endif  // TRANSMOMO_MODEL_RETARGETER_H_
