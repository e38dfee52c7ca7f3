// The CLI's scene request and its result; see scene_request.h.
#include "client/cli/scene_request.h"

#include <algorithm>
#include <filesystem>
#include <utility>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "client/cli/command_support.h"
#include "client/cli/proto_json.h"
#include "formats/file_io.h"
#include "formats/tar_archive.h"
#include "formats/transmomo_json.h"
#include "proto/wire/keypoint_clip_wire.h"

namespace transmomo::client {
namespace {

namespace fs = std::filesystem;

absl::Status Bad(const std::string& message) { return absl::InvalidArgumentError(message); }

// The source as the server reads it: a file's bytes, or an OpenPose folder's frame files as a
// tar (by name; the reader orders them by frame number).
absl::StatusOr<v1::KeypointFile> SourceFile(const InputOptions& input, const std::string& path) {
  v1::KeypointFile file;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    std::vector<std::pair<std::string, std::string>> frames;
    for (fs::directory_iterator it(path, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      if (!it->is_regular_file() || it->path().extension() != ".json" || name[0] == '.') continue;
      auto bytes = formats::ReadFileBytes(it->path().string());
      if (!bytes.ok()) return bytes.status();
      frames.emplace_back(name, *std::move(bytes));
    }
    if (ec) return absl::UnavailableError(absl::StrCat("cannot list ", path, ": ", ec.message()));
    if (frames.empty()) return Bad(absl::StrCat(path, ": no *.json frame files"));
    std::sort(frames.begin(), frames.end());
    auto tar = formats::WriteTarArchive(frames);
    if (!tar.ok()) return tar.status();
    file.set_content(*std::move(tar));
    file.set_format(v1::KEYPOINT_FILE_FORMAT_OPENPOSE);
  } else {
    auto bytes = formats::ReadFileBytes(path);
    if (!bytes.ok()) return bytes.status();
    file.set_content(*std::move(bytes));
  }
  file.set_name(fs::path(path).filename().string());
  file.set_width(input.width);
  file.set_height(input.height);
  file.set_fps(input.fps);
  return file;
}

// One --targets item (CLIP or actor:ID) as a target; `what` names it in errors.
absl::Status SetTarget(const InputOptions& input, absl::string_view item, const std::string& what,
                       v1::SceneTarget* target) {
  if (item.empty()) return Bad(absl::StrCat(what, " is empty; give a clip or actor:ID"));
  if (absl::ConsumePrefix(&item, "actor:")) {
    if (item.empty()) return Bad(absl::StrCat(what, ": actor: needs an ID"));
    target->set_actor_id(std::string(item));
    return absl::OkStatus();
  }
  auto clip = LoadSequence(input, std::string(item));
  if (!clip.ok()) return clip.status();
  *target->mutable_target_sequence() = *std::move(clip);
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<v1::RetargetSceneRequest> BuildSceneRequest(const RetargetOptions& o,
                                                           const std::string& source) {
  if (!o.view.empty() || o.yaw != 0) {
    return Bad("--view and --yaw are not for a scene: everyone keeps their own view");
  }
  if (o.input.person != 0) {
    return Bad("--person is not for a scene, which takes everyone: name people in --targets");
  }
  const int given = !o.target.empty() + !o.actor.empty() + !o.targets.empty();
  if (given != 1) {
    return Bad(
        "a scene needs one of --target CLIP, --actor ID (one body for everyone) and "
        "--targets LIST");
  }
  v1::RetargetSceneRequest req;
  auto file = SourceFile(o.input, source);
  if (!file.ok()) return file.status();
  *req.mutable_source_file() = *std::move(file);
  if (!o.actor.empty()) req.add_targets()->set_actor_id(o.actor);
  if (!o.target.empty()) {
    if (auto s = SetTarget(o.input, o.target, "--target", req.add_targets()); !s.ok()) return s;
  }
  if (!o.targets.empty()) {
    int i = 0;
    for (absl::string_view item : absl::StrSplit(o.targets, ',')) {
      const std::string what = absl::StrCat("--targets item ", i++, " (\"", item, "\")");
      v1::SceneTarget* target = req.add_targets();
      if (const size_t eq = item.find('='); eq != absl::string_view::npos) {
        int track = 0;
        if (!absl::SimpleAtoi(item.substr(0, eq), &track) || track < 0) {
          return Bad(absl::StrCat(what, ": the track before '=' must be a number (0, 1, ...)"));
        }
        target->add_tracks(track);
        item.remove_prefix(eq + 1);
      }
      if (auto s = SetTarget(o.input, item, what, target); !s.ok()) return s;
    }
  }
  auto method = MethodOf(o.method);
  if (!method.ok()) return method.status();
  req.set_method(*method);
  if (auto s = SetCleaning(o.cleaning, &req); !s.ok()) return s;
  return req;
}

formats::KeypointClip SceneClip(const v1::RetargetSceneResponse& resp, bool normalized) {
  formats::KeypointClip scene;
  scene.layout = formats::KeypointLayout::kTransmomo15;
  scene.frames = resp.frames();
  scene.width = resp.width();
  scene.height = resp.height();
  scene.fps = resp.fps();
  scene.data.assign(static_cast<size_t>(scene.frames) * 15 * 3, 0.f);  // everyone holds them
  scene.normalized_input = normalized;
  for (const v1::ScenePerson& p : resp.people()) {
    formats::KeypointClip one =
        KeypointClipFromProto(p.has_whole_body() ? p.whole_body() : p.joints2d());
    one.normalized_input = normalized;
    scene.people.push_back(
        {p.track(), p.first_frame(), p.first_frame() + one.frames - 1, one.frames});
    scene.everyone.push_back(std::move(one));
  }
  return scene;
}

nlohmann::json SceneJson(const v1::RetargetSceneResponse& resp) {
  nlohmann::json j = {{"format", "transmomo.scene/1"},
                      {"model_version", resp.model_version()},
                      {"method", MethodName(resp.method())},
                      {"frames", resp.frames()},
                      {"width", resp.width()},
                      {"height", resp.height()},
                      {"fps", resp.fps()}};
  j["tracks"] = nlohmann::json::array();
  for (const v1::SceneTrack& t : resp.tracks()) {
    j["tracks"].push_back({{"track", t.track()},
                           {"first_frame", t.first_frame()},
                           {"last_frame", t.last_frame()},
                           {"seen_frames", t.seen_frames()}});
  }
  j["people"] = nlohmann::json::array();
  for (const v1::ScenePerson& p : resp.people()) {
    nlohmann::json person = {{"track", p.track()}, {"first_frame", p.first_frame()}};
    if (!p.actor_id().empty()) person["actor_id"] = p.actor_id();
    person["source_cleaning"] = CleaningJson(p.source_cleaning());
    person["keypoints"] = formats::TransmomoJson(
        KeypointClipFromProto(p.has_whole_body() ? p.whole_body() : p.joints2d()));
    j["people"].push_back(std::move(person));
  }
  j["left_out"] = nlohmann::json::array();
  for (const v1::LeftOutPerson& l : resp.left_out()) {
    j["left_out"].push_back({{"track", l.track()}, {"reason", l.reason()}});
  }
  return j;
}

}  // namespace transmomo::client
