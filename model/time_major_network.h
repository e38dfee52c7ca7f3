// The trained auto-encoder's inference pass on plain float buffers in time-major layout
// ([time, channels], row-major), one oneDNN sgemm per convolution and no LibTorch
// operator calls: the fast path of Retargeter for batch-1 calls, where LibTorch's per-operator
// cost (dispatch, allocation, re-layout) is most of the time at short lengths.
//
// Why time-major: a convolution of stride s and kernel K over rows of C channels reads, for
// output t, the K * C contiguous floats that start at row s * t, so its im2col matrix is a row
// copy; and each output phase of a polyphase upsample-convolution is one product that writes
// every other row of the [2L, O] output (leading dimension 2O), so no interleaving copy. The
// reformulations are exact: body and view codes as a bias of the first decoder layer, as in
// DecoderImpl::forward; polyphase kernels for every output, on x padded by symmetry, which gets
// all but 2 outputs at each end right, and those 4 are fixed by 4 extra rows in the same products
// (the reflection padding of the upsampled signal differs there in one sample). The results
// equal the network's forward() up to float rounding (tests/model/time_major_network_test.cc checks
// this).
//
// Shapes (Tp = padded frames, a multiple of 8 and at least 24; L = Tp / 8):
//   input   x      [Tp, 30]   learning space, channel = 2 * joint + coord (network.h)
//   motion  code   [L, 128]
//   body    code   [256], view code [8]
//   decoded        [8L, 45]   channel = 3 * joint + axis (horizontal, depth, vertical)
//
// Thread-safe: the weights are read-only after construction; scratch buffers are per thread.
#ifndef TRANSMOMO_MODEL_TIME_MAJOR_NETWORK_H_
#define TRANSMOMO_MODEL_TIME_MAJOR_NETWORK_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "model/network.h"

namespace transmomo {

// Per-thread float buffers of the fast path are kept between calls only up to this size: a
// 20,000-frame clip needs about 16 MB for one im2col matrix, which a pool of server threads
// should not each keep.
inline constexpr size_t kKeptScratchFloats = size_t{1} << 20;  // 4 MB
// Frees *buffer when its capacity is above kKeptScratchFloats.
inline void TrimScratchBuffer(std::vector<float>* buffer) {
  if (buffer->capacity() > kKeptScratchFloats) std::vector<float>().swap(*buffer);
}
// in [rows, cols] -> out [cols, rows], both row-major (between the channel-major tensors of the
// Retargeter interface and the time-major buffers here).
inline void TransposeInto(const float* in, int64_t rows, int64_t cols, float* out) {
  for (int64_t r = 0; r < rows; ++r) {
    for (int64_t c = 0; c < cols; ++c) out[c * rows + r] = in[r * cols + c];
  }
}

class TimeMajorNetwork {
 public:
  // Copies and re-lays out the weights of `net` (any mode; dropout is not applied).
  explicit TimeMajorNetwork(AutoEncoder& net);

  // One sequence of an encoder pass: its input and where each code goes (null: not wanted).
  struct EncodeJob {
    const float* x = nullptr;  // [tp, 30]
    int64_t tp = 0;            // a multiple of 8, >= 24
    float* motion = nullptr;   // [tp / 8, 128]
    float* body = nullptr;     // [256] (average pooling)
    float* view = nullptr;     // [8] (max pooling)
  };
  // One sequence of a decoder pass.
  struct DecodeJob {
    const float* motion = nullptr;  // [l, 128]
    int64_t l = 0;                  // >= 3
    const float* body = nullptr;    // [256]
    const float* view = nullptr;    // [8]
    float* decoded = nullptr;       // [8l, 45]
  };
  // Several sequences in one pass: each layer is one product over the rows of all of them, so
  // its weights are streamed once and the products are taller (two T = 64 sequences cost about
  // 1.4x one). A code that any job wants is computed for all of them (the others' copies are
  // dropped). Results equal one pass per sequence up to float rounding.
  void Encode(const EncodeJob* jobs, int64_t count) const;
  void Decode(const DecodeJob* jobs, int64_t count) const;

  // One sequence: x [tp, 30] -> motion [tp / 8, 128].
  void EncodeMotion(const float* x, int64_t tp, float* motion) const;
  // One sequence: x [tp, 30] -> body [256] and view [8]; either may be null.
  void EncodeStructure(const float* x, int64_t tp, float* body, float* view) const;
  // One sequence: motion [l, 128], body [256], view [8] -> decoded [8l, 45].
  void Decode(const float* motion, int64_t l, const float* body, const float* view,
              float* decoded) const;

 private:
  // One convolution: weights as [K * C, O] (row k * C + c, column o), bias [O].
  struct Conv {
    int64_t in = 0, out = 0, kernel = 0, stride = 1;
    std::vector<float> weight, bias;
  };
  // An upsample(x2)-reflect(3)-conv(7) layer: the even and odd output phases as 4-tap [4C, O]
  // kernels (see RunUpsampleConv for how they also give the outputs at the ends).
  struct UpsampleConv {
    Conv even, odd;
  };
  // Spare rows each side of each sequence's rows in an upsample layer's output buffer.
  static constexpr int64_t kUpsampleMargin = 5;
  // One sequence's rows in a layer's buffer: row i at data + i * stride (floats).
  struct Segment {
    const float* data = nullptr;
    int64_t rows = 0;
  };
  static Conv MakeConv(const torch::Tensor& weight, const torch::Tensor& bias, int64_t stride);
  static UpsampleConv MakeUpsampleConv(const torch::Tensor& weight, const torch::Tensor& bias);

  // The convolution with reflection padding `pad` of every segment (rows of conv.in floats at
  // `stride` floats apart), as one product: out [sum of output rows, O], segment by segment;
  // (*out_segments)[i] gets segment i's rows in `out`. LeakyReLU(0.2) if leaky.
  static void RunConv(const Conv& conv, int64_t pad, const std::vector<Segment>& in, int64_t stride,
                      bool leaky, float* out, std::vector<Segment>* out_segments);
  // out (rows x o) += bias (+ extra_bias), then LeakyReLU(0.2) if leaky.
  static void AddBiasAndActivate(const float* bias, const float* extra_bias, int64_t rows,
                                 int64_t o, bool leaky, float* out);
  // Every segment x [l, C] -> [2l, O] (see DecoderImpl::UpsampleConv), as two products. `out`
  // holds the outputs one after another, each with kUpsampleMargin spare rows on both sides
  // (UpsampleRows floats in all); extra_biases[i] (null, or [O]) is added to segment i's.
  static void RunUpsampleConv(const UpsampleConv& layer, const std::vector<Segment>& in, bool leaky,
                              const std::vector<const float*>& extra_biases, float* out,
                              std::vector<Segment>* out_segments);
  static int64_t UpsampleRows(const std::vector<Segment>& in);
  // The static encoders' layers 1 and 2 after the first layer's pooled output `pooled` (rows
  // of convs[0].out floats): pooling over time into code(i) for segment i.
  void StaticEncodeRest(const Conv (&convs)[3], bool average, const std::vector<Segment>& pooled,
                        const std::vector<float*>& codes) const;

  Conv motion_[3];
  Conv body_[3];
  Conv view_[3];
  Conv structure0_;  // body_[0] and view_[0] side by side: [7 * 28, 64 + 64]
  UpsampleConv decoder_[3];
  std::vector<float> code_matrix_;  // [264, 256]: conv0's body/view kernel summed over taps
};

}  // namespace transmomo

#endif  // TRANSMOMO_MODEL_TIME_MAJOR_NETWORK_H_
