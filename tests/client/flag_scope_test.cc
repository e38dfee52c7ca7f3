// The CLI's per-command flags (client/cli/flag_scope.h): the names a command line gives, and a
// flag that the command would ignore refused with the commands that read it.
#include "client/cli/flag_scope.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "absl/strings/match.h"

namespace transmomo::testing {
namespace {

using client::CheckFlagsOf;
using client::FlagsGiven;

TEST(FlagScopeTest, FlagsGivenReadsEverySpelling) {
  const std::vector<std::string> args = {
      "retarget",        "dance.json",    "--target",  "walker.json",
      "-method=decoder", "--clip-fps=25", "--noquiet", "--nojson",
      "--yaw",           "-1.5",          "--",        "--views"};
  const std::vector<std::string> want = {"target", "method", "clip_fps", "noquiet",
                                         "json",   "yaw",    "1.5"};
  // --noquiet stays: the table knows no "quiet" (every command's); "-1.5" is a value, named
  // "1.5", which no flag is; nothing after "--" counts.
  EXPECT_EQ(FlagsGiven(args), want);
}

TEST(FlagScopeTest, EachCommandTakesItsOwnFlags) {
  EXPECT_TRUE(CheckFlagsOf("retarget", {"target", "method", "view", "yaw", "out", "layout",
                                        "smoothing", "panel_width", "overwrite"})
                  .ok());
  EXPECT_TRUE(CheckFlagsOf("render", {"actor", "width", "height", "format", "yaws",
                                      "render_deadline_ms", "out"})
                  .ok());
  EXPECT_TRUE(CheckFlagsOf("video", {"views", "steps", "target", "panel_height"}).ok());
  EXPECT_TRUE(CheckFlagsOf("bench", {"target", "callers", "calls", "mix", "json"}).ok());
  EXPECT_TRUE(CheckFlagsOf("bench", {"actor", "render_deadline_ms", "render_frames"}).ok());
  EXPECT_TRUE(CheckFlagsOf("actor", {"overwrite", "page_size", "person", "out"}).ok());
  EXPECT_TRUE(CheckFlagsOf("convert", {"out", "clip_width", "layout", "sheet_frames"}).ok());
  EXPECT_TRUE(CheckFlagsOf("decode", {"yaw", "out"}).ok());
  // Every command's flags, and flags the table does not know (Abseil's), pass everywhere.
  for (const char* command : {"health", "encode", "convert", "shake"}) {
    EXPECT_TRUE(
        CheckFlagsOf(command, {"server", "deadline_ms", "api_key", "tls_ca", "quiet", "flagfile"})
            .ok())
        << command;
  }
}

TEST(FlagScopeTest, AFlagTheCommandWouldIgnoreIsRefusedWithItsReaders) {
  const absl::Status s = CheckFlagsOf("retarget", {"target", "views"});
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(s.message(), "--views is not an option of retarget (it is read by: video)");
  const absl::Status width = CheckFlagsOf("retarget", {"width"});
  EXPECT_TRUE(absl::StrContains(width.message(), "--width is not an option of retarget")) << width;
  EXPECT_FALSE(CheckFlagsOf("health", {"target"}).ok());
  EXPECT_FALSE(CheckFlagsOf("convert", {"smoothing"}).ok()) << "convert sends nothing";
  EXPECT_FALSE(CheckFlagsOf("bench", {"method"}).ok()) << "bench always uses the decoder";
  EXPECT_FALSE(CheckFlagsOf("shake", {"out"}).ok()) << "shake prints one line on stdout";
  EXPECT_FALSE(CheckFlagsOf("encode", {"overwrite"}).ok());
  const absl::Status json = CheckFlagsOf("render", FlagsGiven({"--nojson"}));
  EXPECT_EQ(json.message(), "--json is not an option of render (it is read by: bench)");
}

}  // namespace
}  // namespace transmomo::testing
