// The CLI's flags (defined in cli_flags.cc, listed by --help) read into each subcommand's
// options (command_options.h), after absl::ParseCommandLine. Errors name the flag.
#ifndef TRANSMOMO_CLIENT_CLI_CLI_FLAGS_H_
#define TRANSMOMO_CLIENT_CLI_CLI_FLAGS_H_

#include "absl/status/statusor.h"
#include "client/cli/command_options.h"

namespace transmomo::client {

// --server, --deadline_ms, --api-key, --tls-*: INVALID_ARGUMENT for --deadline_ms <= 0.
absl::StatusOr<ClientOptions> ConnectionFromFlags();

HealthCommand HealthFromFlags(const ClientOptions& connection);
EncodeCommand EncodeFromFlags(const ClientOptions& connection);
DecodeCommand DecodeFromFlags(const ClientOptions& connection);
RetargetCommand RetargetFromFlags(const ClientOptions& connection);
ShakeCommand ShakeFromFlags(const ClientOptions& connection);
// INVALID_ARGUMENT for --yaws that are not numbers or a negative --render_deadline_ms.
absl::StatusOr<RenderCommand> RenderFromFlags(const ClientOptions& connection);
ActorCommand ActorFromFlags(const ClientOptions& connection);
ConvertCommand ConvertFromFlags();
PeopleCommand PeopleFromFlags();
VideoCommand VideoFromFlags(const ClientOptions& connection);
// INVALID_ARGUMENT for a negative --render_deadline_ms.
absl::StatusOr<BenchCommand> BenchFromFlags(const ClientOptions& connection);

}  // namespace transmomo::client

#endif  // TRANSMOMO_CLIENT_CLI_CLI_FLAGS_H_
