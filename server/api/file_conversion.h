// A request's KeypointFile read as the KeypointSequence it holds, with the readers the CLI uses on
// files (formats/keypoint_file.h): the sequence then goes through ClipFromProto
// (proto_conversion.h) like any sent sequence. And which of a request's sequence and file
// fields holds its clip.
#ifndef TRANSMOMO_SERVER_API_FILE_CONVERSION_H_
#define TRANSMOMO_SERVER_API_FILE_CONVERSION_H_

#include <string>

#include "absl/status/statusor.h"
#include "server/types/request_limits.h"
#include "transmomo/v1/retargeter.pb.h"

namespace transmomo::server {

struct SequenceFromFileResult {
  v1::KeypointSequence sequence;
  bool normalized = false;  // the file held coordinates normalized to its canvas
};

// INVALID_ARGUMENT naming `field` (e.g. "source_file") for empty content, content over
// limits.max_file_bytes, a frame size, rate, layout or person out of range, and, naming the
// file too, anything the readers refuse.
absl::StatusOr<SequenceFromFileResult> SequenceFromFile(const v1::KeypointFile& file,
                                                        const std::string& field,
                                                        const RequestLimits& limits);

// The clip a request gives either as `sequence` (set: has_sequence) or as `file` (has_file):
// the sequence itself, or the file read (SequenceFromFile); INVALID_ARGUMENT "FIELD: required"
// when neither is set and "set FIELD or FILE_FIELD, not both" when both are. *normalized (when
// given) is SequenceFromFileResult's (false for a sequence).
absl::StatusOr<v1::KeypointSequence> SequenceOrFile(
    bool has_sequence, const v1::KeypointSequence& sequence, bool has_file,
    const v1::KeypointFile& file, const std::string& field, const std::string& file_field,
    const RequestLimits& limits, bool* normalized = nullptr);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_API_FILE_CONVERSION_H_
