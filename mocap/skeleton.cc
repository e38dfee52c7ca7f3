// skeleton.cc: hierarchy queries (lookup, ancestry, chains, path lengths).
#include "mocap/skeleton.h"

#include <algorithm>

#include "absl/strings/str_join.h"

namespace transmomo::mocap {

int Skeleton::FindJoint(absl::string_view name) const {
  for (int i = 0; i < num_joints(); ++i) {
    if (joints[i].name == name) return i;
  }
  return -1;
}

bool Skeleton::IsAncestor(int ancestor, int joint) const {
  if (ancestor < 0 || joint < 0) return false;
  for (int j = joints[joint].parent; j >= 0; j = joints[j].parent) {
    if (j == ancestor) return true;
  }
  return false;
}

std::vector<int> Skeleton::ChainBelow(int ancestor, int joint) const {
  std::vector<int> chain;
  if (!IsAncestor(ancestor, joint)) return chain;
  for (int j = joint; j != ancestor; j = joints[j].parent) chain.push_back(j);
  std::reverse(chain.begin(), chain.end());
  return chain;
}

double Skeleton::TreePathLength(int a, int b) const {
  // Mark a's ancestors (a included), then climb from b to the first marked one.
  std::vector<char> on_a_path(joints.size(), 0);
  for (int j = a; j >= 0; j = joints[j].parent) on_a_path[j] = 1;
  double length = 0.0;
  int lca = b;
  for (; lca >= 0 && !on_a_path[lca]; lca = joints[lca].parent) length += Norm(joints[lca].offset);
  for (int j = a; j >= 0 && j != lca; j = joints[j].parent) length += Norm(joints[j].offset);
  return length;
}

std::vector<int> Skeleton::Children(int joint) const {
  std::vector<int> children;
  for (int i = joint + 1; i < num_joints(); ++i) {
    if (joints[i].parent == joint) children.push_back(i);
  }
  return children;
}

std::string Skeleton::JointNamesForError() const {
  std::vector<absl::string_view> names;
  for (const Joint& j : joints) {
    if (!j.is_end_site) names.push_back(j.name);
  }
  return absl::StrJoin(names, ", ");
}

}  // namespace transmomo::mocap
