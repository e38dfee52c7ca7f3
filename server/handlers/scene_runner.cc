// A scene plan run on the engine; see scene_runner.h.
#include "server/handlers/scene_runner.h"

#include <utility>

#include "pose/part_transfer.h"

namespace transmomo::server {

absl::StatusOr<std::vector<ScenePersonResult>> RunScene(const Engine& engine, const ScenePlan& plan,
                                                        const CallContext& call) {
  SceneSpec spec;
  spec.method = plan.method;
  for (const ScenePersonPlan& p : plan.people) {
    const SceneTargetPlan& t = plan.targets[p.target];
    transmomo::ScenePerson person;
    person.source = p.source.rows();
    if (t.is_inline()) {
      person.target_pose = t.clip.rows();
    } else {
      person.target_codes = &t.codes;
    }
    spec.people.push_back(person);
  }
  auto outcomes = engine.RetargetScene(spec, call);
  if (!outcomes.ok()) return outcomes.status();
  std::vector<ScenePersonResult> results;
  for (size_t k = 0; k < plan.people.size(); ++k) {
    const ScenePersonPlan& p = plan.people[k];
    const SceneTargetPlan& t = plan.targets[p.target];
    ScenePersonResult r;
    r.track = p.track;
    r.first_frame = p.first_frame;
    r.decoded = std::move((*outcomes)[k].decoded);
    r.source_cleaning = p.source.cleaning;
    if (t.is_inline()) r.target_cleaning = t.clip.cleaning;
    r.actor_id = t.actor_id;
    const float hand_size = t.is_inline() ? pose::HandSize(t.clip.parts()) : t.codes.hand_size;
    if (const formats::BodyParts parts = p.source.parts(); !parts.empty()) {
      r.parts = pose::TransferParts(parts, p.source.xy.data(), r.decoded.joints2d.data(),
                                    r.decoded.frames, {hand_size});
    }
    results.push_back(std::move(r));
  }
  return results;
}

}  // namespace transmomo::server
