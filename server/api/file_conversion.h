// A request's clip, given either as a KeypointSequence or as a KeypointFile (its bytes read with
// the readers the CLI uses on files, formats/keypoint_file.h), as the one pose type
// (formats::KeypointClip) checked against the server's limits (clip_checks.h).
#ifndef TRANSMOMO_SERVER_API_FILE_CONVERSION_H_
#define TRANSMOMO_SERVER_API_FILE_CONVERSION_H_

#include <string>

#include "absl/status/statusor.h"
#include "formats/keypoint_clip.h"
#include "server/types/request_limits.h"
#include "transmomo/v1/retargeter.pb.h"

namespace transmomo::server {

// The clip a KeypointFile holds, pixels, its layout as read (normalized_input set when the file
// held coordinates normalized to its canvas). INVALID_ARGUMENT naming `field` (e.g.
// "source_file") for empty content, content over limits.max_file_bytes, a frame size, rate,
// layout or person out of range, anything the readers refuse (naming the file too), and a clip
// CheckClip refuses.
// With `every_person` the clip also holds every tracked person's clip (formats::ReadOptions).
absl::StatusOr<formats::KeypointClip> ClipFromFile(const v1::KeypointFile& file,
                                                   const std::string& field,
                                                   const RequestLimits& limits,
                                                   bool every_person = false);

// The clip a request gives either as `sequence` (set: has_sequence; ClipFromProto) or as `file`
// (has_file; ClipFromFile); INVALID_ARGUMENT "FIELD: required" when neither is set and "set
// FIELD or FILE_FIELD, not both" when both are.
absl::StatusOr<formats::KeypointClip> ClipOrFile(bool has_sequence,
                                                 const v1::KeypointSequence& sequence,
                                                 bool has_file, const v1::KeypointFile& file,
                                                 const std::string& field,
                                                 const std::string& file_field,
                                                 const RequestLimits& limits);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_API_FILE_CONVERSION_H_
