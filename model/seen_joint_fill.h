// Filling a clip's missing points from the joints seen in the same frame. A point a detector
// missed (a joint hidden behind another person, a dropout) is first filled from its own track
// alone (track_repair.h: the smoother interpolates the gap), which over a long gap is a straight
// line however the body moved meanwhile. Here every such point in a frame where other joints
// were seen is estimated again, by three families of predictors:
//   - its own track's fill (what is there);
//   - for each joint d seen in that frame: d's point there plus the offset (joint - d),
//     interpolated linearly in time between the nearest frames before and after where both
//     were seen (held beyond the last of them): where the body moves as a whole, the offset
//     changes far less than the positions;
//   - for each triad of joints d1, d2 seen in that frame (d1 next to the joint on the body, d2
//     next to it or to d1: the elbow from the shoulder and the wrist, the knee from the hip and
//     the ankle, the hip from the other hip and a shoulder), the joint's place in their frame
//     (the complex ratio (joint - d1) / (d2 - d1)) carried the same way: it stays the same where
//     a limb swings about its joint or the body turns, where every offset turns with it.
// Each predictor's error variance is measured on the clip itself, where all of its points were
// seen, at gaps of 1, 2, 4, ..., 512 frames: for a value interpolated across a gap, the mean
// square distance of a gap's midpoint from the straight line between its ends (for its own
// track, whose smoother bends with the motion, from the cubic through the ends and one gap
// beyond each), less towards the ends; for one held from a single end, the mean square change
// over that distance. Within a family the estimate is the inverse-variance mean; the families
// are then weighed by their best member's inverse variance (a family's members share most of
// their errors): a joint rigidly tied to the missing one dominates, a fast-moving, loosely tied
// one counts little, and a gap of a frame or two keeps nearly its own track's fill.
// Frames where nothing was seen keep their own tracks' fill. Neck and mid-hip are left alone
// (PrepareKeypoints recomputes them as midpoints).
//
// What it gains on people partly hidden behind another (transmomo-eval --protocol multi-person)
// and on the single-person benchmark with detector faults: model/MODEL.md, "With detector noise
// on every input" and "Group dances".
#ifndef TRANSMOMO_MODEL_SEEN_JOINT_FILL_H_
#define TRANSMOMO_MODEL_SEEN_JOINT_FILL_H_

#include <cstdint>
#include <vector>

namespace transmomo {

// xy: [frames, 15, 2] (any unit, pixels from the server), complete: every point filled from its
// own track. seen: [frames, 15], nonzero where a detected point was kept. Rewrites the missing
// points of the 13 detected joints in frames with at least one of them seen; returns how many
// it rewrote.
int64_t FillFromSeenJoints(std::vector<float>* xy, const std::vector<char>& seen, int64_t frames);

}  // namespace transmomo

#endif  // TRANSMOMO_MODEL_SEEN_JOINT_FILL_H_
