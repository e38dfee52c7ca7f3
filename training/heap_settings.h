// Allocator settings for a training process. A training step allocates and frees the same
// large activations every step (the decoder's batch of 6 x 64 windows is 25-50 MB per layer).
// glibc hands blocks above its mmap threshold back to the kernel on free and trims the heap's
// top, so every step page-faults most of its activations in again. Three glibc tunables keep
// freed blocks in the heap for the next step instead: MALLOC_MMAP_THRESHOLD_ (1 GB),
// MALLOC_TRIM_THRESHOLD_ (1 GB), MALLOC_TOP_PAD_ (256 MB); their gain on BM_TrainStep is in
// docs/performance.md ("The heap"). glibc reads them when the process starts; the
// same values set later with mallopt() gave only about half the gain, so a training binary
// re-executes itself once with them set. The cost: the process keeps its peak heap. Not for the
// server (small allocations; its soak test measures memory with glibc's defaults).
#ifndef TRANSMOMO_TRAINING_HEAP_SETTINGS_H_
#define TRANSMOMO_TRAINING_HEAP_SETTINGS_H_

namespace transmomo {

// True when this process started with the settings above.
bool TrainingHeapSettingsInEffect();

// Unless they are in effect: sets them in the environment and replaces this process with a
// fresh run of the same binary and arguments (execv of /proc/self/exe; does not return). Returns
// true when they are in effect, false (the process goes on with glibc's defaults) when the exec
// failed or TRANSMOMO_DEFAULT_HEAP=1 asks for the defaults. Call first in main.
bool RestartWithTrainingHeapSettings(char** argv);

}  // namespace transmomo

#endif  // TRANSMOMO_TRAINING_HEAP_SETTINGS_H_
