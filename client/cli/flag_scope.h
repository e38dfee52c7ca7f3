// Which of the CLI's subcommands read each of its flags (command_options.h's groups), and the
// check that a command line gives only flags its subcommand reads, so that a flag that would be
// ignored ("transmomo retarget ... --views 12") is a usage error that names the commands that
// read it. The connection flags (--server, --deadline_ms, --api-key, --tls-*) and --quiet are
// every command's. Plain C++ + Abseil.
#ifndef TRANSMOMO_CLIENT_CLI_FLAG_SCOPE_H_
#define TRANSMOMO_CLIENT_CLI_FLAG_SCOPE_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace transmomo::client {

// The names of the flags that `args` (the command line, argv[0] left out) gives, spelled as the
// flags are defined: dashes inside a name read as underscores, "--noNAME" as NAME for a boolean
// flag the table knows, the value after "=" dropped. Positional arguments, flag values and
// everything after a "--" are not flags.
std::vector<std::string> FlagsGiven(const std::vector<std::string>& args);

// OK when `command` reads every flag of `given` that the table knows (flags it does not know,
// such as Abseil's own, pass). Else INVALID_ARGUMENT: "--views is not an option of retarget (it
// is read by: video)", for the first such flag.
absl::Status CheckFlagsOf(absl::string_view command, const std::vector<std::string>& given);

}  // namespace transmomo::client

#endif  // TRANSMOMO_CLIENT_CLI_FLAG_SCOPE_H_
