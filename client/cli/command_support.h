// What the CLI's subcommands share: error printing ("transmomo: CODE_NAME: message"), loading
// clips as the input options say, and the Retarget request the retarget options describe
// (command_options.h).
#ifndef TRANSMOMO_CLIENT_CLI_COMMAND_SUPPORT_H_
#define TRANSMOMO_CLIENT_CLI_COMMAND_SUPPORT_H_

#include <cstdint>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "client/cli/clip_io.h"
#include "client/cli/commands.h"
#include "client/lib/retargeter_client.h"
#include "transmomo/v1/retargeter.grpc.pb.h"

namespace transmomo::client {

// Print the error; return exit code 1 (2 for Usage).
int Fail(const absl::Status& s);
int Usage(const std::string& what);

// A clip file (any format clip_io reads) read as `input` says (--clip_width, --clip_height,
// --clip_fps, --layout, --person); a note on stderr, unless input.quiet, when the person was not
// found in some frames.
absl::StatusOr<formats::KeypointClip> LoadClipFile(const InputOptions& input,
                                                   const std::string& path);
// Every person of a clip file (LoadClip with every_person, `input`'s frame, rate and layout): a
// scene to draw, its people in `everyone` with their spans; a file of one person is a scene of
// one.
absl::StatusOr<formats::KeypointClip> LoadSceneFile(const InputOptions& input,
                                                    const std::string& path);
// The same as a wire sequence; *normalized (when given) says whether the file's coordinates
// were normalized to its canvas (POSE_KEYPOINT), so that outputs can be written alike.
absl::StatusOr<v1::KeypointSequence> LoadSequence(const InputOptions& input,
                                                  const std::string& path,
                                                  bool* normalized = nullptr);

// Source from `source`, target from --actor or --target, view from --view/--yaw (unset
// without --view: the target's view for the decoder, the source's for lifted limbs), method
// from --method (auto: unset, the server's pick; lifted3d: RETARGET_METHOD_LIFTED_3D; decoder:
// RETARGET_METHOD_DECODER; lifted: RETARGET_METHOD_LIFTED_LIMBS), cleaning from --smoothing.
// *source_normalized: as LoadSequence's *normalized, for the source.
absl::StatusOr<v1::RetargetRequest> BuildRetarget(const RetargetOptions& o,
                                                  const std::string& source,
                                                  bool* source_normalized = nullptr);

// --method's name as the request's method: auto (unset, the server's pick), lifted3d, decoder,
// lifted; INVALID_ARGUMENT for another.
absl::StatusOr<v1::RetargetMethod> MethodOf(const std::string& name);

// The result of `req` must have been made by the method it asked for: a server older than
// RetargetRequest.method ignores it and answers with the decoder (`used` unset), which is
// FAILED_PRECONDITION for a lifted-limbs request.
absl::Status CheckMethodUsed(const v1::RetargetRequest& req, v1::RetargetMethod used);

// --smoothing and --smoothing_sigma as the request's Smoothing and sigma: "auto" leaves the
// mode unset (the server's robust default, or its Gaussian where a sigma is given), "robust",
// "off" or "gaussian" name it. INVALID_ARGUMENT for another name.
absl::StatusOr<v1::Smoothing> SmoothingOf(const CleaningOptions& o);
template <typename Request>
absl::Status SetCleaning(const CleaningOptions& o, Request* req) {
  auto smoothing = SmoothingOf(o);
  if (!smoothing.ok()) return smoothing.status();
  req->set_smoothing(*smoothing);
  req->set_smoothing_sigma(o.sigma);
  return absl::OkStatus();
}

// A retarget of `source` as the flags ask: the request (BuildRetarget, *source_normalized as
// its), sent through `connection`, and the answer, checked by CheckMethodUsed.
struct RetargetExchange {
  v1::RetargetRequest request;
  v1::RetargetResponse response;
};
absl::StatusOr<RetargetExchange> RetargetAsFlagsSay(const ClientOptions& connection,
                                                    const RetargetOptions& o,
                                                    const std::string& source,
                                                    bool* source_normalized = nullptr);
// "lifted3d", "decoder" or "lifted", as --method spells it (unset: "decoder", what a server
// older than RetargetRequest.method always used).
const char* MethodName(v1::RetargetMethod method);

}  // namespace transmomo::client

#endif  // TRANSMOMO_CLIENT_CLI_COMMAND_SUPPORT_H_
