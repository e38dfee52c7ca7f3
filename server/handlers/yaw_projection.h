// Projection of a decoded 3D sequence at a yaw per frame (turntables), in plain C++. It matches
// Retargeter::Decode's projection at a constant yaw: the body is rotated about the vertical
// line through the first-frame mid-hip (start_x, depth 0), h' = cos(a) (h - start_x) + sin(a) d
// + start_x, and depth is dropped.
#ifndef TRANSMOMO_SERVER_HANDLERS_YAW_PROJECTION_H_
#define TRANSMOMO_SERVER_HANDLERS_YAW_PROJECTION_H_

#include <cstdint>
#include <vector>

namespace transmomo::server {

// joints3d: [frames, 15, 3] pixels (x right, depth, y down), unrotated; yaws: [frames] radians.
// Returns [frames, 15, 2] pixels.
std::vector<float> ProjectAtYaws(const std::vector<float>& joints3d, int64_t frames, float start_x,
                                 const std::vector<double>& yaws);

// The yaw of frame t of T for a turntable of N yaws: yaws[t * N / T] (0 when N == 0).
double TurntableYaw(const std::vector<double>& yaws, int64_t t, int64_t frames);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_HANDLERS_YAW_PROJECTION_H_
