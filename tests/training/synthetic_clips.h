// Training data for the model tests: synthetic mocap clips of the default body, one per motion
// style, as MocapSampler takes them.
#ifndef TRANSMOMO_TESTS_TRAINING_SYNTHETIC_CLIPS_H_
#define TRANSMOMO_TESTS_TRAINING_SYNTHETIC_CLIPS_H_

#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "model/synthetic_motion.h"
#include "training/mocap_sampler.h"

namespace transmomo::testing {

// One clip of `frames` frames per style, named "c0", "c1", ..., all of performer "one".
inline std::vector<Clip3d> SyntheticClips(std::initializer_list<SyntheticStyle> styles,
                                          int64_t frames) {
  std::vector<Clip3d> clips;
  for (SyntheticStyle style : styles) {
    SyntheticOptions o;
    o.style = style;
    o.frames = frames;
    clips.push_back(SyntheticClip(BodyShape{}, o, "c" + std::to_string(clips.size()), "one"));
  }
  return clips;
}

}  // namespace transmomo::testing

#endif  // TRANSMOMO_TESTS_TRAINING_SYNTHETIC_CLIPS_H_
