// Command-line usage for every transmomo binary: --help and --helpshort print the program's
// usage line and every flag it defines. (Abseil's default lists only the flags of a source
// file named after the binary, which none of ours is, so --help answered "No flags matched".)
// Header only, Abseil flags only: the server, the client and the tools all include it.
#ifndef TRANSMOMO_COMMON_PROGRAM_USAGE_H_
#define TRANSMOMO_COMMON_PROGRAM_USAGE_H_

#include "absl/flags/usage.h"
#include "absl/flags/usage_config.h"
#include "absl/strings/match.h"
#include "absl/strings/string_view.h"

namespace transmomo {

// Call once at the start of main, before absl::ParseCommandLine. `usage`: the synopsis and a
// sentence on what the program does.
inline void SetProgramUsage(absl::string_view usage) {
  absl::SetProgramUsageMessage(usage);
  absl::FlagsUsageConfig config;
  // Every flag not defined inside Abseil itself (its --flagfile, --fromenv, ... stay in
  // --helpfull).
  auto ours = [](absl::string_view file) { return !absl::StrContains(file, "absl/"); };
  config.contains_help_flags = ours;
  config.contains_helpshort_flags = ours;
  absl::SetFlagsUsageConfig(config);
}

}  // namespace transmomo

#endif  // TRANSMOMO_COMMON_PROGRAM_USAGE_H_
