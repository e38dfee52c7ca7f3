// The regression replay of the libFuzzer targets (fuzz/), for the normal build: feeds every
// file of a folder, in name order, to the target's LLVMFuzzerTestOneInput, without libFuzzer or
// sanitizers, so ctest catches a regression of a past crasher (an abort, a failed FUZZ_CHECK or
// an exception) without clang. The file name says what the target must make of the input:
//   ok-*   accepted (a valid input),
//   bad-*  refused (a hand-made invalid input),
//   other  (crash-*, found by the fuzzer) only must not crash.
// Usage: fuzz_replay_<target> FOLDER. Exit 1 when the folder has no file or an outcome differs.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz/fuzz_support.h"

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  using transmomo::fuzz::Outcome;
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s FOLDER\n", argv[0]);
    return 2;
  }
  std::vector<fs::path> files;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(argv[1], ec)) {
    if (e.is_regular_file()) files.push_back(e.path());
  }
  if (ec) {
    std::fprintf(stderr, "cannot list %s: %s\n", argv[1], ec.message().c_str());
    return 1;
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::fprintf(stderr, "%s: no regression inputs\n", argv[1]);
    return 1;
  }
  int wrong = 0;
  for (const fs::path& path : files) {
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    transmomo::fuzz::last_outcome = Outcome::kNone;
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    const Outcome got = transmomo::fuzz::last_outcome;
    const std::string name = path.filename().string();
    const char* said = got == Outcome::kAccepted  ? "accepted"
                       : got == Outcome::kRefused ? "refused"
                                                  : "no outcome";
    bool as_expected = got != Outcome::kNone;
    if (name.rfind("ok-", 0) == 0) as_expected = got == Outcome::kAccepted;
    if (name.rfind("bad-", 0) == 0) as_expected = got == Outcome::kRefused;
    std::printf("%s %s (%zu bytes): %s\n", as_expected ? "ok  " : "FAIL", name.c_str(),
                bytes.size(), said);
    if (!as_expected) ++wrong;
  }
  std::printf("%zu inputs, %d with the wrong outcome\n", files.size(), wrong);
  return wrong == 0 ? 0 : 1;
}
