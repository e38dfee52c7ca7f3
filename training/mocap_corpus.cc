// Mocap folders -> training clips; see mocap_corpus.h.
#include "training/mocap_corpus.h"

#include <set>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "mocap/clip_loader.h"

namespace transmomo {

absl::StatusOr<std::vector<Clip3d>> LoadMocapCorpus(const std::vector<std::string>& folders,
                                                    const std::vector<std::string>& exclude,
                                                    CorpusReport* report) {
  std::vector<Clip3d> clips;
  std::set<std::string> seen;
  for (const auto& folder : folders) {
    auto files = mocap::ListClipFiles(folder);
    if (!files.ok()) return files.status();
    for (const auto& path : *files) {
      bool skip = false;
      for (const auto& pattern : exclude)
        skip |= !pattern.empty() && path.find(pattern) != std::string::npos;
      if (skip) continue;
      ++report->files;
      auto clip = mocap::LoadClip15(path);
      if (!clip.ok()) {
        report->failures.push_back(absl::StrCat(path, ": ", clip.status().message()));
        continue;
      }
      const std::string key = clip->performer + "/" + clip->name;
      if (!seen.insert(key).second) {
        report->duplicates.push_back(path);
        continue;
      }
      Clip3d c;
      c.name = path;
      c.performer = clip->performer;
      c.skeleton_id = clip->skeleton_id;
      c.frames = clip->num_frames;
      c.xyz = std::move(clip->positions);
      clips.push_back(std::move(c));
      ++report->loaded;
    }
  }
  if (clips.empty()) {
    return absl::NotFoundError(
        absl::StrCat("no motion-capture clip could be loaded from ", absl::StrJoin(folders, ", ")));
  }
  return clips;
}

}  // namespace transmomo
