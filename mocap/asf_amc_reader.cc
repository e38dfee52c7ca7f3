// asf_amc_reader.cc: line-based ASF/AMC parsing and Acclaim FK conversion.
// See asf_amc_reader.h for the conventions.
#include "mocap/asf_amc_reader.h"

#include <algorithm>
#include <optional>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "mocap/file_util.h"
#include "mocap/text_scanner.h"

namespace transmomo::mocap {
namespace {

// Calls fn(line_number, tokens) for every non-blank, non-comment line; stops
// at the first error.
template <typename Fn>
absl::Status ForEachLine(absl::string_view text, Fn fn) {
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++line_number;
    line = absl::StripAsciiWhitespace(line);
    if (line.empty() || line[0] == '#') continue;
    std::vector<absl::string_view> tokens =
        absl::StrSplit(line, absl::ByAnyChar(" \t\r"), absl::SkipEmpty());
    if (absl::Status s = fn(line_number, tokens); !s.ok()) return s;
  }
  return absl::OkStatus();
}

std::optional<AsfDof> DofFromName(absl::string_view name) {
  static constexpr std::pair<absl::string_view, AsfDof> kNames[] = {
      {"rx", AsfDof::kRx}, {"ry", AsfDof::kRy}, {"rz", AsfDof::kRz}, {"tx", AsfDof::kTx},
      {"ty", AsfDof::kTy}, {"tz", AsfDof::kTz}, {"l", AsfDof::kL},
  };
  for (const auto& [n, d] : kNames) {
    if (absl::EqualsIgnoreCase(name, n)) return d;
  }
  return std::nullopt;
}

bool IsRotation(AsfDof d) { return d == AsfDof::kRx || d == AsfDof::kRy || d == AsfDof::kRz; }
int AxisOf(AsfDof d) {
  switch (d) {
    case AsfDof::kRx:
    case AsfDof::kTx:
      return 0;
    case AsfDof::kRy:
    case AsfDof::kTy:
      return 1;
    default:
      return 2;
  }
}

// "XYZ" -> rotation with X applied first: Rz(a.z) * Ry(a.y) * Rx(a.x).
Mat3 AxisRotation(const Vec3& angles_deg, absl::string_view order) {
  Mat3 r;
  for (char c : order) {
    const int axis = absl::ascii_tolower(c) - 'x';
    r = RotationAboutAxis(axis, angles_deg[axis]) * r;
  }
  return r;
}

bool IsAxisOrder(absl::string_view order) {
  if (order.size() != 3) return false;
  bool seen[3] = {false, false, false};
  for (char c : order) {
    const int axis = absl::ascii_tolower(c) - 'x';
    if (axis < 0 || axis > 2 || seen[axis]) return false;
    seen[axis] = true;
  }
  return true;
}

class AsfParser {
 public:
  explicit AsfParser(absl::string_view source) : source_(source) {}

  absl::StatusOr<AsfSkeleton> Parse(absl::string_view text) {
    absl::Status s = ForEachLine(text, [this](int line, const std::vector<absl::string_view>& t) {
      return HandleLine(line, t);
    });
    if (!s.ok()) return s;
    if (in_bone_)
      return Error(last_line_, "':bonedata' ends inside a 'begin' block (missing 'end')");
    if (asf_.bones.empty()) return Error(last_line_, "no bones in ':bonedata'");
    return Order();
  }

 private:
  enum class Section { kNone, kUnits, kDocumentation, kRoot, kBonedata, kHierarchy, kOther };

  absl::Status Error(int line, absl::string_view what) const {
    return absl::InvalidArgumentError(absl::StrCat(source_, ":", line, ": ", what));
  }

  absl::Status ParseNumbers(int line, const std::vector<absl::string_view>& t, size_t first,
                            size_t count, double* out) {
    if (t.size() < first + count) {
      return Error(line, absl::StrCat("'", t[0], "' expects ", count, " numbers"));
    }
    for (size_t k = 0; k < count; ++k) {
      if (!ParseDouble(t[first + k], &out[k])) {
        return Error(line,
                     absl::StrCat("'", t[0], "': expected a number, found '", t[first + k], "'"));
      }
    }
    return absl::OkStatus();
  }

  absl::Status HandleLine(int line, const std::vector<absl::string_view>& t) {
    last_line_ = line;
    if (t[0][0] == ':') {
      const std::string key = absl::AsciiStrToLower(t[0].substr(1));
      if (section_ == Section::kBonedata && in_bone_) {
        return Error(line, absl::StrCat("'", t[0], "' inside a bone 'begin' block"));
      }
      if (key == "units")
        section_ = Section::kUnits;
      else if (key == "documentation")
        section_ = Section::kDocumentation;
      else if (key == "root")
        section_ = Section::kRoot;
      else if (key == "bonedata")
        section_ = Section::kBonedata;
      else if (key == "hierarchy")
        section_ = Section::kHierarchy;
      else
        section_ = Section::kOther;  // :version, :name, ... (values on the same line)
      return absl::OkStatus();
    }
    const std::string key = absl::AsciiStrToLower(t[0]);
    switch (section_) {
      case Section::kNone:
        return Error(line, absl::StrCat("unexpected '", t[0], "' before any ':' section"));
      case Section::kDocumentation:
      case Section::kOther:
        return absl::OkStatus();
      case Section::kUnits:
        return HandleUnits(line, key, t);
      case Section::kRoot:
        return HandleRoot(line, key, t);
      case Section::kBonedata:
        return HandleBone(line, key, t);
      case Section::kHierarchy:
        return HandleHierarchy(line, key, t);
    }
    return absl::OkStatus();
  }

  absl::Status HandleUnits(int line, const std::string& key,
                           const std::vector<absl::string_view>& t) {
    if (t.size() < 2) return Error(line, absl::StrCat("':units' entry '", t[0], "' has no value"));
    if (key == "mass") return ParseNumbers(line, t, 1, 1, &asf_.mass_unit);
    if (key == "length") {
      if (absl::Status s = ParseNumbers(line, t, 1, 1, &asf_.length_unit); !s.ok()) return s;
      if (asf_.length_unit <= 0) return Error(line, "':units length' must be positive");
      return absl::OkStatus();
    }
    if (key == "angle") {
      const std::string v = absl::AsciiStrToLower(t[1]);
      if (v == "deg" || v == "degree" || v == "degrees")
        asf_.angles_in_degrees = true;
      else if (v == "rad" || v == "radian" || v == "radians")
        asf_.angles_in_degrees = false;
      else
        return Error(line, absl::StrCat("':units angle' must be deg or rad, found '", t[1], "'"));
      return absl::OkStatus();
    }
    return absl::OkStatus();  // other unit entries are irrelevant to FK
  }

  absl::Status HandleRoot(int line, const std::string& key,
                          const std::vector<absl::string_view>& t) {
    if (key == "order") {
      asf_.root_order.clear();
      for (size_t k = 1; k < t.size(); ++k) {
        std::optional<AsfDof> d = DofFromName(t[k]);
        if (!d.has_value() || *d == AsfDof::kL) {
          return Error(line,
                       absl::StrCat("root order: expected TX TY TZ RX RY RZ, found '", t[k], "'"));
        }
        asf_.root_order.push_back(*d);
      }
      return absl::OkStatus();
    }
    if (key == "axis") {
      if (t.size() != 2 || !IsAxisOrder(t[1])) {
        return Error(line, "root axis: expected an order such as XYZ");
      }
      asf_.root_axis_order = std::string(t[1]);
      return absl::OkStatus();
    }
    double v[3];
    if (key == "position" || key == "orientation") {
      if (absl::Status s = ParseNumbers(line, t, 1, 3, v); !s.ok()) return s;
      Vec3& target = key == "position" ? asf_.root_position : asf_.root_orientation;
      target = {v[0], v[1], v[2]};
      if (key == "orientation" && !asf_.angles_in_degrees) target = kDegreesPerRadian * target;
      return absl::OkStatus();
    }
    return Error(line, absl::StrCat("unknown ':root' entry '", t[0], "'"));
  }

  absl::Status HandleBone(int line, const std::string& key,
                          const std::vector<absl::string_view>& t) {
    if (key == "begin") {
      if (in_bone_) return Error(line, "'begin' inside a bone block");
      in_bone_ = true;
      bone_ = AsfBone{};
      bone_.axis_order = "XYZ";
      has_direction_ = has_length_ = false;
      bone_line_ = line;
      return absl::OkStatus();
    }
    if (!in_bone_) return Error(line, absl::StrCat("expected 'begin', found '", t[0], "'"));
    if (key == "end") {
      in_bone_ = false;
      if (bone_.name.empty())
        return Error(line, absl::StrCat("bone at line ", bone_line_, " has no name"));
      if (!has_direction_ || !has_length_) {
        return Error(line, absl::StrCat("bone '", bone_.name, "' needs direction and length"));
      }
      for (const AsfBone& b : asf_.bones) {
        if (b.name == bone_.name)
          return Error(line, absl::StrCat("duplicate bone '", bone_.name, "'"));
      }
      if (bone_.name == "root") return Error(line, "a bone cannot be named 'root'");
      asf_.bones.push_back(std::move(bone_));
      return absl::OkStatus();
    }
    if (t[0][0] == '(') return absl::OkStatus();  // continuation of "limits"
    double v[3];
    if (key == "id") {
      if (t.size() < 2 || !ParseInt(t[1], &bone_.id)) return Error(line, "id: expected an integer");
    } else if (key == "name") {
      if (t.size() != 2) return Error(line, "name: expected one word");
      bone_.name = std::string(t[1]);
    } else if (key == "direction") {
      if (absl::Status s = ParseNumbers(line, t, 1, 3, v); !s.ok()) return s;
      Vec3 d{v[0], v[1], v[2]};
      const double n = Norm(d);
      if (n < 1e-12) return Error(line, "direction must be non-zero");
      bone_.direction = (1.0 / n) * d;
      has_direction_ = true;
    } else if (key == "length") {
      if (absl::Status s = ParseNumbers(line, t, 1, 1, &bone_.length); !s.ok()) return s;
      if (bone_.length < 0) return Error(line, "length must be >= 0");
      has_length_ = true;
    } else if (key == "axis") {
      if (absl::Status s = ParseNumbers(line, t, 1, 3, v); !s.ok()) return s;
      bone_.axis = {v[0], v[1], v[2]};
      if (!asf_.angles_in_degrees) bone_.axis = kDegreesPerRadian * bone_.axis;
      if (t.size() >= 5) {
        if (!IsAxisOrder(t[4])) return Error(line, absl::StrCat("axis: bad order '", t[4], "'"));
        bone_.axis_order = std::string(t[4]);
      }
    } else if (key == "dof") {
      for (size_t k = 1; k < t.size(); ++k) {
        std::optional<AsfDof> d = DofFromName(t[k]);
        if (!d.has_value()) {
          return Error(line, absl::StrCat("dof: expected rx ry rz tx ty tz l, found '", t[k], "'"));
        }
        bone_.dofs.push_back(*d);
      }
    } else if (key == "limits" || key == "bodymass" || key == "cofmass") {
      // Joint limits and masses do not affect FK.
    } else {
      return Error(line, absl::StrCat("unknown bone entry '", t[0], "'"));
    }
    return absl::OkStatus();
  }

  absl::Status HandleHierarchy(int line, const std::string& key,
                               const std::vector<absl::string_view>& t) {
    if (key == "begin" || key == "end") return absl::OkStatus();
    std::vector<std::string> children;
    for (size_t k = 1; k < t.size(); ++k) children.emplace_back(t[k]);
    hierarchy_.push_back({std::string(t[0]), std::move(children), line});
    return absl::OkStatus();
  }

  // Depth-first order from the root following ":hierarchy"; sets parents.
  absl::StatusOr<AsfSkeleton> Order() {
    std::vector<int> parent_of(asf_.bones.size(), -2);              // -2 = not yet attached
    std::vector<std::vector<int>> children(asf_.bones.size() + 1);  // slot 0 = root
    for (const HierarchyLine& h : hierarchy_) {
      int p = 0;
      if (h.parent != "root") {
        const int b = asf_.FindBone(h.parent);
        if (b < 0) return Error(h.line, absl::StrCat("hierarchy: unknown bone '", h.parent, "'"));
        p = b + 1;
      }
      for (const std::string& c : h.children) {
        const int b = asf_.FindBone(c);
        if (b < 0) return Error(h.line, absl::StrCat("hierarchy: unknown bone '", c, "'"));
        if (parent_of[b] != -2) {
          return Error(h.line, absl::StrCat("hierarchy: bone '", c, "' has two parents"));
        }
        parent_of[b] = p - 1;
        children[p].push_back(b);
      }
    }
    AsfSkeleton out = asf_;
    out.bones.clear();
    std::vector<int> new_index(asf_.bones.size(), -1);
    std::vector<std::pair<int, int>> stack;  // (old bone index, new parent index)
    for (auto it = children[0].rbegin(); it != children[0].rend(); ++it) stack.push_back({*it, -1});
    while (!stack.empty()) {
      auto [b, parent] = stack.back();
      stack.pop_back();
      if (new_index[b] >= 0) return Error(last_line_, "hierarchy has a cycle");
      new_index[b] = static_cast<int>(out.bones.size());
      out.bones.push_back(asf_.bones[b]);
      out.bones.back().parent = parent;
      const auto& ch = children[b + 1];
      for (auto it = ch.rbegin(); it != ch.rend(); ++it) stack.push_back({*it, new_index[b]});
    }
    std::vector<std::string> orphans;
    for (size_t b = 0; b < asf_.bones.size(); ++b) {
      if (new_index[b] < 0) orphans.push_back(asf_.bones[b].name);
    }
    if (!orphans.empty()) {
      return absl::InvalidArgumentError(absl::StrCat(
          source_,
          ": bones not connected to the root in ':hierarchy': ", absl::StrJoin(orphans, ", ")));
    }
    return out;
  }

  struct HierarchyLine {
    std::string parent;
    std::vector<std::string> children;
    int line;
  };

  absl::string_view source_;
  AsfSkeleton asf_;
  Section section_ = Section::kNone;
  bool in_bone_ = false;
  AsfBone bone_;
  bool has_direction_ = false;
  bool has_length_ = false;
  int bone_line_ = 0;
  int last_line_ = 0;
  std::vector<HierarchyLine> hierarchy_;
};

}  // namespace

int AsfSkeleton::FindBone(absl::string_view name) const {
  for (size_t i = 0; i < bones.size(); ++i) {
    if (bones[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

absl::StatusOr<AsfSkeleton> ParseAsf(absl::string_view text, absl::string_view source_name) {
  return AsfParser(source_name).Parse(text);
}

absl::StatusOr<AsfSkeleton> ReadAsfFile(const std::string& path) {
  absl::StatusOr<std::string> text = ReadFileToString(path);
  if (!text.ok()) return text.status();
  return ParseAsf(*text, path);
}

absl::StatusOr<AmcMotion> ParseAmc(absl::string_view text, const AsfSkeleton& asf,
                                   absl::string_view source_name) {
  AmcMotion amc;
  amc.angles_in_degrees = asf.angles_in_degrees;
  const int num_segments = static_cast<int>(asf.bones.size()) + 1;
  std::vector<int> dof_count(num_segments);
  dof_count[0] = static_cast<int>(asf.root_order.size());
  for (size_t b = 0; b < asf.bones.size(); ++b)
    dof_count[b + 1] = static_cast<int>(asf.bones[b].dofs.size());
  amc.column_of_segment.resize(num_segments);
  for (int s = 0; s < num_segments; ++s) {
    amc.column_of_segment[s] = amc.values_per_frame;
    amc.values_per_frame += dof_count[s];
  }
  auto error = [&](int line, absl::string_view what) {
    return absl::InvalidArgumentError(absl::StrCat(source_name, ":", line, ": ", what));
  };
  int last_frame_number = 0;
  std::vector<char> seen(num_segments, 0);
  absl::Status status =
      ForEachLine(text, [&](int line, const std::vector<absl::string_view>& t) -> absl::Status {
        if (t[0][0] == ':') {
          if (amc.num_frames > 0)
            return error(line, absl::StrCat("'", t[0], "' after the first frame"));
          if (absl::EqualsIgnoreCase(t[0], ":DEGREES")) amc.angles_in_degrees = true;
          if (absl::EqualsIgnoreCase(t[0], ":RADIANS")) amc.angles_in_degrees = false;
          return absl::OkStatus();
        }
        int frame_number = 0;
        if (t.size() == 1 && ParseInt(t[0], &frame_number)) {
          // int64_t: the frame after INT_MAX must not overflow.
          if (amc.num_frames > 0 && frame_number != int64_t{last_frame_number} + 1) {
            return error(line,
                         absl::StrCat("expected frame number ", int64_t{last_frame_number} + 1,
                                      ", found ", frame_number));
          }
          last_frame_number = frame_number;
          ++amc.num_frames;
          amc.values.resize(static_cast<size_t>(amc.num_frames) * amc.values_per_frame, 0.0);
          std::fill(seen.begin(), seen.end(), 0);
          return absl::OkStatus();
        }
        if (amc.num_frames == 0) {
          return error(line, absl::StrCat("expected a frame number, found '", t[0], "'"));
        }
        int segment = 0;
        if (t[0] != "root") {
          const int b = asf.FindBone(t[0]);
          if (b < 0)
            return error(line, absl::StrCat("unknown segment '", t[0], "' (not in the ASF)"));
          segment = b + 1;
        }
        if (seen[segment])
          return error(line, absl::StrCat("segment '", t[0], "' twice in a frame"));
        seen[segment] = 1;
        if (static_cast<int>(t.size()) - 1 != dof_count[segment]) {
          return error(line,
                       absl::StrCat("segment '", t[0], "' has ", t.size() - 1,
                                    " values, the ASF declares ", dof_count[segment], " dofs"));
        }
        double* out = &amc.values[static_cast<size_t>(amc.num_frames - 1) * amc.values_per_frame +
                                  amc.column_of_segment[segment]];
        for (size_t k = 1; k < t.size(); ++k) {
          if (!ParseDouble(t[k], &out[k - 1])) {
            return error(line,
                         absl::StrCat("segment '", t[0], "': '", t[k], "' is not a finite number"));
          }
        }
        return absl::OkStatus();
      });
  if (!status.ok()) return status;
  return amc;
}

absl::StatusOr<AmcMotion> ReadAmcFile(const std::string& path, const AsfSkeleton& asf) {
  absl::StatusOr<std::string> text = ReadFileToString(path);
  if (!text.ok()) return text.status();
  return ParseAmc(*text, asf, path);
}

absl::StatusOr<MotionClip> AsfAmcToMotionClip(const AsfSkeleton& asf, const AmcMotion& amc,
                                              double frame_time_s) {
  if (Norm(asf.root_position) > 1e-9 || Norm(asf.root_orientation) > 1e-9) {
    return absl::UnimplementedError("ASF with a non-zero root position/orientation");
  }
  for (const AsfBone& b : asf.bones) {
    for (AsfDof d : b.dofs) {
      if (!IsRotation(d)) {
        return absl::UnimplementedError(
            absl::StrCat("ASF bone '", b.name, "' has a translation/length dof"));
      }
    }
  }
  if (frame_time_s <= 0) return absl::InvalidArgumentError("frame time must be positive");
  const int nb = static_cast<int>(asf.bones.size());
  MotionClip clip;
  clip.num_frames = amc.num_frames;
  clip.frame_time_s = frame_time_s;
  clip.info.file_frame_time_s = frame_time_s;
  clip.info.meters_per_unit = asf.meters_per_unit();
  Skeleton& sk = clip.skeleton;
  sk.joints.push_back(Joint{"root", -1, Vec3{}, false});
  for (const AsfBone& b : asf.bones) {
    Joint j;
    j.name = b.name;
    j.parent = b.parent < 0 ? 0 : b.parent + 1;
    if (b.parent >= 0) j.offset = asf.bones[b.parent].length * asf.bones[b.parent].direction;
    sk.joints.push_back(std::move(j));
  }
  std::vector<char> has_child(nb, 0);
  for (const AsfBone& b : asf.bones) {
    if (b.parent >= 0) has_child[b.parent] = 1;
  }
  for (int b = 0; b < nb; ++b) {
    if (!has_child[b]) {
      sk.joints.push_back(Joint{absl::StrCat(asf.bones[b].name, "_End"), b + 1,
                                asf.bones[b].length * asf.bones[b].direction, true});
    }
  }
  const int nj = sk.num_joints();
  std::vector<Mat3> axis(nb), axis_inv(nb);
  for (int b = 0; b < nb; ++b) {
    axis[b] = AxisRotation(asf.bones[b].axis, asf.bones[b].axis_order);
    axis_inv[b] = Transpose(axis[b]);
  }
  const double to_deg = amc.angles_in_degrees ? 1.0 : kDegreesPerRadian;
  clip.rotations.resize(static_cast<size_t>(clip.num_frames) * nj);
  clip.translations.resize(static_cast<size_t>(clip.num_frames) * nj);
  for (int f = 0; f < clip.num_frames; ++f) {
    const double* row = &amc.values[static_cast<size_t>(f) * amc.values_per_frame];
    Mat3* rot = &clip.rotations[static_cast<size_t>(f) * nj];
    Vec3* trans = &clip.translations[static_cast<size_t>(f) * nj];
    for (int j = 0; j < nj; ++j) trans[j] = sk.joints[j].offset;
    // Root: M from the rotation dofs (first listed applied first), T as given.
    Mat3 m;
    Vec3 t;
    const double* root_values = row + amc.column_of_segment[0];
    for (size_t k = 0; k < asf.root_order.size(); ++k) {
      const AsfDof d = asf.root_order[k];
      if (IsRotation(d)) {
        m = RotationAboutAxis(AxisOf(d), root_values[k] * to_deg) * m;
      } else {
        t[AxisOf(d)] = root_values[k];
      }
    }
    rot[0] = m;
    trans[0] = t;
    for (int b = 0; b < nb; ++b) {
      const AsfBone& bone = asf.bones[b];
      const double* v = row + amc.column_of_segment[b + 1];
      Mat3 mb;
      for (size_t k = 0; k < bone.dofs.size(); ++k) {
        mb = RotationAboutAxis(AxisOf(bone.dofs[k]), v[k] * to_deg) * mb;
      }
      rot[b + 1] = axis[b] * mb * axis_inv[b];
    }
  }
  return clip;
}

}  // namespace transmomo::mocap
