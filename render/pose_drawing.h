// Stick-figure drawing of 15-joint 2D poses for figures (not the label-map format): limbs as
// lines, left side blue, right side red, centre green, in BGR.
#ifndef TRANSMOMO_RENDER_POSE_DRAWING_H_
#define TRANSMOMO_RENDER_POSE_DRAWING_H_

#include <opencv2/core.hpp>

namespace transmomo {

// pose: 15 x (x, y) already in canvas pixels; a joint that is not finite (NaN marks a missing
// detection) is not drawn, nor its limbs. `faded` draws in light grey (ground truth).
void DrawStickFigure(cv::Mat* canvas, const float* pose, int thickness, bool faded);

}  // namespace transmomo

#endif  // TRANSMOMO_RENDER_POSE_DRAWING_H_
