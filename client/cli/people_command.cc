// transmomo people: who a clip file's detections show, as one JSON object on stdout (local, no
// server); see commands.h.
#include <iostream>
#include <nlohmann/json.hpp>

#include "client/cli/clip_io.h"
#include "client/cli/command_support.h"
#include "client/cli/commands.h"
#include "formats/keypoint_layouts.h"

namespace transmomo::client {
namespace {

constexpr char kPeopleUsage[] =
    "transmomo people CLIP: every person the clip's detections show (one track each, with the "
    "frames it is seen in) and which one --person follows, as one JSON object";

}  // namespace

int RunPeople(const PeopleCommand& o, const std::vector<std::string>& args) {
  if (args.size() != 1) return Usage(kPeopleUsage);
  InputOptions input = o.input;
  input.quiet = true;  // the JSON says how many frames the followed person is missing in
  auto clip = LoadClipFile(input, args[0]);
  if (!clip.ok()) return Fail(clip.status());
  nlohmann::json people = nlohmann::json::array();
  for (const formats::PersonSpan& p : clip->people) {
    people.push_back({{"track", p.track},
                      {"first_frame", p.first_frame},
                      {"last_frame", p.last_frame},
                      {"seen_frames", p.seen_frames}});
  }
  nlohmann::json j = {{"clip", args[0]},
                      {"layout", formats::LayoutName(clip->layout)},
                      {"frames", clip->frames},
                      {"multi_person_frames", clip->multi_person_frames},
                      {"followed_person", o.input.person},
                      {"followed_untracked_frames", clip->untracked_frames},
                      {"people", std::move(people)}};
  std::cout << j.dump() << "\n";
  return 0;
}

}  // namespace transmomo::client
