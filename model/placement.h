// Placement: where a sequence sits in its own picture, in pixels: its robust body height
// (learning_space.h RobustBodyHeight) and its first frame's mid-hip. Encoding takes it off a
// sequence and decoding puts it back; the model, the server and the proto carry this one type.
// Plain C++ (no LibTorch), for the libraries that do not link the model.
#ifndef TRANSMOMO_MODEL_PLACEMENT_H_
#define TRANSMOMO_MODEL_PLACEMENT_H_

namespace transmomo {

struct Placement {
  float scale = 1;                 // robust body height, pixels
  float start_x = 0, start_y = 0;  // mid-hip of the first frame, pixels
};

}  // namespace transmomo

#endif  // TRANSMOMO_MODEL_PLACEMENT_H_
