// Command-line usage for every transmomo binary: --help and --helpshort print the program's
// usage line and every flag it defines. (Abseil's default lists only the flags of a source
// file named after the binary, which none of ours is, so --help answered "No flags matched".)
// And ParseProgramFlags: the dashed spellings of flag names accepted beside Abseil's
// underscores. Header only, Abseil flags only: the server, the client and the tools include it.
#ifndef TRANSMOMO_COMMON_PROGRAM_USAGE_H_
#define TRANSMOMO_COMMON_PROGRAM_USAGE_H_

#include <string>
#include <utility>
#include <vector>

#include "absl/flags/parse.h"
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

// SetProgramUsage(usage), then absl::ParseCommandLine with every "--dashed-name" before a "--"
// read as "--dashed_name" (--insecure-no-auth, --api-key). Returns the positional arguments
// (argv[0] left out). Exits as absl::ParseCommandLine does on an unknown flag or --help.
inline std::vector<std::string> ParseProgramFlags(int argc, char** argv, absl::string_view usage) {
  SetProgramUsage(usage);
  std::vector<std::string> storage;
  storage.reserve(argc);
  bool flags_done = false;
  for (int i = 0; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--") flags_done = true;
    if (i > 0 && !flags_done && a.size() > 2 && a.rfind("--", 0) == 0) {
      for (size_t k = 2; k < a.size() && a[k] != '='; ++k) {
        if (a[k] == '-') a[k] = '_';
      }
    }
    storage.push_back(std::move(a));
  }
  std::vector<char*> args;
  for (auto& s : storage) args.push_back(s.data());
  std::vector<char*> positional =
      absl::ParseCommandLine(static_cast<int>(args.size()), args.data());
  return std::vector<std::string>(positional.begin() + 1, positional.end());
}

}  // namespace transmomo

#endif  // TRANSMOMO_COMMON_PROGRAM_USAGE_H_
