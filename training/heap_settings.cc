// glibc allocator settings for training; see heap_settings.h.
#include "training/heap_settings.h"

#include <unistd.h>

#include <cstdlib>
#include <cstring>

namespace transmomo {
namespace {

struct Setting {
  const char* name;
  const char* value;
};
constexpr Setting kSettings[] = {
    {"MALLOC_MMAP_THRESHOLD_", "1073741824"},  // blocks under 1 GB come from the heap
    {"MALLOC_TRIM_THRESHOLD_", "1073741824"},  // up to 1 GB free at the top stays there
    {"MALLOC_TOP_PAD_", "268435456"},          // the heap grows 256 MB at a time
};

}  // namespace

bool TrainingHeapSettingsInEffect() {
  for (const Setting& s : kSettings) {
    const char* v = std::getenv(s.name);
    if (v == nullptr || std::strcmp(v, s.value) != 0) return false;
  }
  return true;
}

bool RestartWithTrainingHeapSettings(char** argv) {
  if (TrainingHeapSettingsInEffect()) return true;
  if (const char* off = std::getenv("TRANSMOMO_DEFAULT_HEAP"); off != nullptr && off[0] == '1') {
    return false;  // asked for glibc's defaults (A/B measurements)
  }
  for (const Setting& s : kSettings) setenv(s.name, s.value, /*overwrite=*/1);
  execv("/proc/self/exe", argv);
  return false;  // exec failed: go on with the defaults (the variables stay set for children)
}

}  // namespace transmomo
