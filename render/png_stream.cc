// In-order parallel PNG frames; see png_stream.h.
#include "render/png_stream.h"

#include <algorithm>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "render/png.h"

namespace transmomo::render {

absl::Status StreamPngFrames(int64_t frames, const PngStreamOptions& options,
                             const DrawFrameFn& draw, const WriteFrameFn& write) {
  if (frames <= 0) return absl::OkStatus();
  const int threads = static_cast<int>(std::min<int64_t>(std::max(1, options.threads), frames));
  if (threads == 1) {
    cv::Mat image;
    std::string png;
    for (int64_t t = 0; t < frames; ++t) {
      draw(t, &image);
      if (auto s = EncodePngTo(image, &png); !s.ok()) return s;
      if (auto s = write(t, &png); !s.ok()) return s;
    }
    return absl::OkStatus();
  }

  // Frame t is encoded into slots[t % window]. A worker claims frame t only once frame
  // t - window has been written (t < written + window), so a slot has one owner at a time:
  // the worker until `ready`, then the writer until it clears `ready`.
  const int window = std::max(options.window, threads);
  struct Slot {
    std::string png;
    absl::Status status;
    bool ready = false;
  };
  std::vector<Slot> slots(window);
  std::mutex mu;
  std::condition_variable frame_ready, slot_free;
  int64_t next = 0, written = 0;  // guarded by mu
  bool stop = false;              // guarded by mu

  const auto work = [&] {
    cv::Mat image;
    for (;;) {
      int64_t t;
      {
        std::unique_lock<std::mutex> lock(mu);
        slot_free.wait(lock, [&] { return stop || next >= frames || next < written + window; });
        if (stop || next >= frames) return;
        t = next++;
      }
      draw(t, &image);
      Slot& slot = slots[t % window];
      absl::Status s = EncodePngTo(image, &slot.png);
      {
        std::lock_guard<std::mutex> lock(mu);
        slot.status = std::move(s);
        slot.ready = true;
      }
      frame_ready.notify_one();  // only the writer waits on it
    }
  };
  std::vector<std::thread> workers;
  workers.reserve(threads);
  for (int i = 0; i < threads; ++i) workers.emplace_back(work);

  absl::Status result;
  for (int64_t t = 0; t < frames; ++t) {
    Slot& slot = slots[t % window];
    {
      std::unique_lock<std::mutex> lock(mu);
      frame_ready.wait(lock, [&] { return slot.ready; });
    }
    if (!slot.status.ok()) {
      result = slot.status;
      break;
    }
    if (auto s = write(t, &slot.png); !s.ok()) {
      result = std::move(s);
      break;
    }
    {
      std::lock_guard<std::mutex> lock(mu);
      slot.ready = false;
      written = t + 1;
    }
    slot_free.notify_all();
  }
  {
    std::lock_guard<std::mutex> lock(mu);
    stop = true;
  }
  slot_free.notify_all();
  for (std::thread& w : workers) w.join();
  return result;
}

}  // namespace transmomo::render
