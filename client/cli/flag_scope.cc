// The flag table of flag_scope.h.
#include "client/cli/flag_scope.h"

#include <algorithm>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_replace.h"
#include "absl/strings/str_split.h"

namespace transmomo::client {
namespace {

// The subcommands by what they read (command_options.h).
constexpr char kReadClips[] = "encode retarget render actor convert people video bench shake";
constexpr char kSendClips[] = "encode retarget render actor video bench shake";
constexpr char kRetarget[] = "retarget render video shake";
constexpr char kTargets[] = "retarget render video shake bench";
constexpr char kWriteSequences[] = "decode retarget convert video";  // videos and folders too

struct FlagUse {
  const char* flag;
  const char* commands;  // space-separated
  bool boolean = false;
};

const FlagUse kFlagUses[] = {
    {"clip_width", kReadClips},
    {"clip_height", kReadClips},
    {"clip_fps", kReadClips},
    {"layout", kReadClips},
    {"person", kReadClips},
    {"smoothing", kSendClips},
    {"smoothing_sigma", kSendClips},
    {"actor", kTargets},
    {"target", kTargets},
    {"scene", "retarget render video", true},
    {"targets", "retarget render video"},
    {"view", kRetarget},
    {"method", kRetarget},
    {"yaw", "decode retarget render video shake"},
    {"out", "encode decode retarget render actor convert video"},
    {"overwrite", "decode retarget actor convert", true},
    {"panel_width", kWriteSequences},
    {"panel_height", kWriteSequences},
    {"sheet_frames", kWriteSequences},
    {"width", "render"},
    {"height", "render"},
    {"format", "render"},
    {"yaws", "render"},
    {"render_deadline_ms", "render bench"},
    {"views", "video"},
    {"steps", "video"},
    {"page_size", "actor"},
    {"callers", "bench"},
    {"seconds", "bench"},
    {"calls", "bench"},
    {"mix", "bench"},
    {"render_frames", "bench"},
    {"json", "bench", true},
};

const FlagUse* Find(absl::string_view name) {
  for (const FlagUse& use : kFlagUses) {
    if (name == use.flag) return &use;
  }
  return nullptr;
}

}  // namespace

std::vector<std::string> FlagsGiven(const std::vector<std::string>& args) {
  std::vector<std::string> names;
  for (const std::string& arg : args) {
    if (arg == "--") break;
    if (arg.size() < 2 || arg[0] != '-') continue;
    absl::string_view name = arg;
    name.remove_prefix(absl::StartsWith(name, "--") ? 2 : 1);
    name = name.substr(0, name.find('='));
    std::string flag = absl::StrReplaceAll(name, {{"-", "_"}});
    if (Find(flag) == nullptr && absl::StartsWith(flag, "no")) {
      const FlagUse* negated = Find(absl::string_view(flag).substr(2));
      if (negated != nullptr && negated->boolean) flag = negated->flag;
    }
    names.push_back(std::move(flag));
  }
  return names;
}

absl::Status CheckFlagsOf(absl::string_view command, const std::vector<std::string>& given) {
  for (const std::string& flag : given) {
    const FlagUse* use = Find(flag);
    if (use == nullptr) continue;
    const std::vector<absl::string_view> readers =
        absl::StrSplit(use->commands, ' ', absl::SkipEmpty());
    if (std::find(readers.begin(), readers.end(), command) != readers.end()) continue;
    return absl::InvalidArgumentError(
        absl::StrCat("--", flag, " is not an option of ", command,
                     " (it is read by: ", absl::StrJoin(readers, ", "), ")"));
  }
  return absl::OkStatus();
}

}  // namespace transmomo::client
