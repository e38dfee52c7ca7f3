// bvh_reader.cc: BVH hierarchy/motion parsing and channel -> transform
// conversion. See bvh_reader.h for the conventions.
#include "mocap/bvh_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <optional>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"
#include "mocap/file_util.h"
#include "mocap/text_scanner.h"

namespace transmomo::mocap {
namespace {

// Each channel and its name as BVH files write it (they are read in any case).
constexpr std::pair<BvhChannel, absl::string_view> kChannelNames[] = {
    {BvhChannel::kXposition, "Xposition"}, {BvhChannel::kYposition, "Yposition"},
    {BvhChannel::kZposition, "Zposition"}, {BvhChannel::kXrotation, "Xrotation"},
    {BvhChannel::kYrotation, "Yrotation"}, {BvhChannel::kZrotation, "Zrotation"},
};

std::optional<BvhChannel> ChannelFromName(absl::string_view name) {
  for (const auto& [c, n] : kChannelNames) {
    if (absl::EqualsIgnoreCase(name, n)) return c;
  }
  return std::nullopt;
}

bool IsPosition(BvhChannel c) {
  return c == BvhChannel::kXposition || c == BvhChannel::kYposition || c == BvhChannel::kZposition;
}
// 0 = X, 1 = Y, 2 = Z for both position and rotation channels.
int AxisOf(BvhChannel c) {
  switch (c) {
    case BvhChannel::kXposition:
    case BvhChannel::kXrotation:
      return 0;
    case BvhChannel::kYposition:
    case BvhChannel::kYrotation:
      return 1;
    default:
      return 2;
  }
}

class BvhParser {
 public:
  BvhParser(absl::string_view text, absl::string_view source) : scanner_(text), source_(source) {}

  absl::StatusOr<BvhData> Parse() {
    absl::string_view tok = scanner_.NextToken();
    if (!absl::EqualsIgnoreCase(tok, "HIERARCHY")) {
      return Error(scanner_.token_line(), absl::StrCat("expected 'HIERARCHY', found '", tok, "'"));
    }
    tok = scanner_.NextToken();
    if (!absl::EqualsIgnoreCase(tok, "ROOT")) {
      return Error(scanner_.token_line(), absl::StrCat("expected 'ROOT', found '", tok, "'"));
    }
    if (absl::Status s = ParseNamedJoint(/*parent=*/-1); !s.ok()) return s;
    tok = scanner_.NextToken();
    if (absl::EqualsIgnoreCase(tok, "ROOT")) {
      return Error(scanner_.token_line(), "a second ROOT hierarchy is not supported");
    }
    if (!absl::EqualsIgnoreCase(tok, "MOTION")) {
      return Error(scanner_.token_line(),
                   absl::StrCat("expected 'MOTION' after the hierarchy, found '", tok, "'"));
    }
    if (absl::Status s = ParseMotion(); !s.ok()) return s;
    return std::move(data_);
  }

 private:
  absl::Status Error(int line, absl::string_view what) const {
    return absl::InvalidArgumentError(absl::StrCat(source_, ":", line, ": ", what));
  }

  // After ROOT/JOINT: the rest of the line is the name (may contain spaces,
  // may end with the opening brace).
  absl::Status ParseNamedJoint(int parent) {
    const int line = scanner_.line();
    absl::string_view name = scanner_.RestOfLine();
    bool brace_consumed = false;
    if (absl::ConsumeSuffix(&name, "{")) {
      brace_consumed = true;
      name = absl::StripTrailingAsciiWhitespace(name);
    }
    if (name.empty()) return Error(line, "expected a joint name after ROOT/JOINT");
    return ParseJointBody(parent, std::string(name), /*is_end_site=*/false, line, brace_consumed);
  }

  // An OFFSET or CHANNELS `section` of `joint` at `line` (*seen: whether it had one, set once
  // read): refused when it had one already or its children came first.
  absl::Status ParseSection(const std::string& section, bool* seen, bool has_children, int line,
                            BvhJoint* joint) {
    if (*seen) return Error(line, absl::StrCat("second ", section, " in '", joint->name, "'"));
    if (has_children) {
      return Error(line, absl::StrCat(section, " of '", joint->name, "' after its children"));
    }
    absl::Status s = section == "OFFSET" ? ParseOffset(joint) : ParseChannels(joint);
    *seen = s.ok();
    return s;
  }

  // The 3 numbers after OFFSET.
  absl::Status ParseOffset(BvhJoint* joint) {
    Vec3 v;
    for (int k = 0; k < 3; ++k) {
      absl::string_view num = scanner_.NextToken();
      if (!ParseDouble(num, &v[k])) {
        return Error(scanner_.token_line(),
                     absl::StrCat("OFFSET of '", joint->name,
                                  "': expected 3 finite numbers, found '", num, "'"));
      }
    }
    joint->offset = v;
    return absl::OkStatus();
  }

  // The count and names after CHANNELS (0..6 distinct channels).
  absl::Status ParseChannels(BvhJoint* joint) {
    absl::string_view count_tok = scanner_.NextToken();
    int count = 0;
    if (!ParseInt(count_tok, &count) || count < 0 || count > 6) {
      return Error(scanner_.token_line(), absl::StrCat("CHANNELS: expected a channel count 0..6, "
                                                       "found '",
                                                       count_tok, "'"));
    }
    bool seen[6] = {false, false, false, false, false, false};
    for (int k = 0; k < count; ++k) {
      absl::string_view ch_tok = scanner_.NextToken();
      std::optional<BvhChannel> ch = ChannelFromName(ch_tok);
      if (!ch.has_value()) {
        return Error(
            scanner_.token_line(),
            absl::StrCat("CHANNELS of '", joint->name, "': expected channel ", k + 1, " of ", count,
                         " (Xposition Yposition Zposition Xrotation Yrotation "
                         "Zrotation), found '",
                         ch_tok, "'"));
      }
      if (seen[static_cast<int>(*ch)]) {
        return Error(scanner_.token_line(),
                     absl::StrCat("CHANNELS of '", joint->name, "': duplicate '", ch_tok, "'"));
      }
      seen[static_cast<int>(*ch)] = true;
      joint->channels.push_back(*ch);
    }
    data_.num_channels += count;
    return absl::OkStatus();
  }

  absl::Status ParseJointBody(int parent, std::string name, bool is_end_site, int open_line,
                              bool brace_consumed) {
    if (!brace_consumed) {
      absl::string_view tok = scanner_.NextToken();
      if (tok != "{") {
        return Error(scanner_.token_line(),
                     absl::StrCat("expected '{' after '", name, "', found '", tok, "'"));
      }
    }
    const int index = static_cast<int>(data_.joints.size());
    data_.joints.push_back(BvhJoint{});
    {
      BvhJoint& j = data_.joints.back();
      j.name = std::move(name);
      j.parent = parent;
      j.is_end_site = is_end_site;
      j.first_channel = data_.num_channels;
    }
    bool has_offset = false;
    bool has_channels = false;
    bool has_children = false;
    auto joint = [&]() -> BvhJoint& { return data_.joints[index]; };
    while (true) {
      absl::string_view tok = scanner_.NextToken();
      const int line = scanner_.token_line();
      if (tok.empty()) {
        return Error(line, absl::StrCat("unexpected end of file: joint '", joint().name,
                                        "' opened at line ", open_line, " is missing '}'"));
      }
      if (absl::EqualsIgnoreCase(tok, "OFFSET")) {
        absl::Status s = ParseSection("OFFSET", &has_offset, has_children, line, &joint());
        if (!s.ok()) return s;
      } else if (absl::EqualsIgnoreCase(tok, "CHANNELS")) {
        if (is_end_site) return Error(line, "an End Site cannot have CHANNELS");
        absl::Status s = ParseSection("CHANNELS", &has_channels, has_children, line, &joint());
        if (!s.ok()) return s;
      } else if (absl::EqualsIgnoreCase(tok, "JOINT")) {
        if (is_end_site) return Error(line, "an End Site cannot have child joints");
        if (!has_offset || !has_channels) {
          return Error(line, absl::StrCat("joint '", joint().name,
                                          "' needs OFFSET and CHANNELS before its children"));
        }
        has_children = true;
        if (absl::Status s = ParseNamedJoint(index); !s.ok()) return s;
      } else if (absl::EqualsIgnoreCase(tok, "End")) {
        if (is_end_site) return Error(line, "an End Site cannot have children");
        absl::string_view rest = scanner_.RestOfLine();
        bool brace = false;
        if (absl::ConsumeSuffix(&rest, "{")) {
          brace = true;
          rest = absl::StripTrailingAsciiWhitespace(rest);
        }
        if (!absl::EqualsIgnoreCase(rest, "Site")) {
          return Error(line, absl::StrCat("expected 'End Site', found 'End ", rest, "'"));
        }
        if (!has_offset || !has_channels) {
          return Error(line, absl::StrCat("joint '", joint().name,
                                          "' needs OFFSET and CHANNELS before its End Site"));
        }
        has_children = true;
        if (absl::Status s = ParseJointBody(index, absl::StrCat(joint().name, "_End"),
                                            /*is_end_site=*/true, line, brace);
            !s.ok()) {
          return s;
        }
      } else if (tok == "}") {
        if (!has_offset) {
          return Error(line, absl::StrCat("'", joint().name, "' (opened at line ", open_line,
                                          ") has no OFFSET"));
        }
        if (!is_end_site && !has_channels) {
          return Error(line, absl::StrCat("joint '", joint().name, "' (opened at line ", open_line,
                                          ") has no CHANNELS"));
        }
        return absl::OkStatus();
      } else {
        return Error(line, absl::StrCat("unexpected '", tok, "' in '", joint().name,
                                        "'; expected OFFSET, CHANNELS, JOINT, End Site or '}'"));
      }
    }
  }

  // "Frames: N" and "Frame Time: T", then exactly N rows of num_channels values.
  absl::Status ParseMotion() {
    absl::string_view tok = scanner_.NextToken();
    absl::string_view value_tok;
    if (absl::EqualsIgnoreCase(tok, "Frames:")) {
      value_tok = scanner_.NextTokenOnLine();
    } else if (absl::StartsWithIgnoreCase(tok, "Frames:")) {
      value_tok = tok.substr(7);
    } else {
      return Error(scanner_.token_line(), absl::StrCat("expected 'Frames:', found '", tok, "'"));
    }
    if (!ParseInt(value_tok, &data_.num_frames) || data_.num_frames < 0) {
      return Error(scanner_.token_line(),
                   absl::StrCat("expected a frame count after 'Frames:', found '", value_tok, "'"));
    }
    tok = scanner_.NextToken();
    if (!absl::EqualsIgnoreCase(tok, "Frame")) {
      return Error(scanner_.token_line(),
                   absl::StrCat("expected 'Frame Time:', found '", tok, "'"));
    }
    tok = scanner_.NextTokenOnLine();
    if (absl::EqualsIgnoreCase(tok, "Time:")) {
      value_tok = scanner_.NextTokenOnLine();
    } else if (absl::StartsWithIgnoreCase(tok, "Time:")) {
      value_tok = tok.substr(5);
    } else {
      return Error(scanner_.line(),
                   absl::StrCat("expected 'Frame Time:', found 'Frame ", tok, "'"));
    }
    if (!ParseDouble(value_tok, &data_.frame_time_s) || data_.frame_time_s <= 0) {
      return Error(scanner_.line(), absl::StrCat("expected a positive frame time (seconds) after "
                                                 "'Frame Time:', found '",
                                                 value_tok, "'"));
    }
    if (absl::string_view rest = scanner_.RestOfLine(); !rest.empty()) {
      return Error(scanner_.line() - 1,
                   absl::StrCat("unexpected '", rest, "' after the frame time"));
    }
    if (data_.num_frames > 0 && data_.num_channels == 0) {
      return Error(scanner_.line(), "frames given but the hierarchy declares no channels");
    }
    return ParseRows(scanner_.Remaining(), scanner_.line());
  }

  absl::Status ParseRows(absl::string_view rows, int line) {
    const int nc = data_.num_channels;
    // Each value takes at least 2 bytes ("0 "): a huge 'Frames:' must not reserve more than the
    // rows can hold (it is refused below, as a row count mismatch).
    data_.values.reserve(std::min(static_cast<size_t>(data_.num_frames) * nc, rows.size() / 2 + 1));
    const char* p = rows.data();
    const char* const end = p + rows.size();
    int frame = 0;
    auto is_blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f'; };
    for (; p < end; ++line) {
      const char* eol = static_cast<const char*>(std::memchr(p, '\n', end - p));
      if (eol == nullptr) eol = end;
      const char* q = p;
      while (q < eol && is_blank(*q)) ++q;
      if (q < eol) {
        if (frame == data_.num_frames) {
          return Error(line, absl::StrCat("more frame rows than 'Frames: ", data_.num_frames, "'"));
        }
        int count = 0;
        while (q < eol) {
          const char* start = q;
          if (*q == '+') ++q;
          double v = 0.0;
          auto [ptr, ec] = std::from_chars(q, eol, v);
          if (ec != std::errc() || (ptr < eol && !is_blank(*ptr)) || !std::isfinite(v)) {
            const char* tok_end = start;
            while (tok_end < eol && !is_blank(*tok_end)) ++tok_end;
            return Error(line, absl::StrCat("frame ", frame, ": value ", count + 1,
                                            " is not a finite number: '",
                                            absl::string_view(start, tok_end - start), "'"));
          }
          if (count == nc) {
            return Error(
                line, absl::StrCat("frame ", frame, " has more than the ", nc, " values declared"));
          }
          data_.values.push_back(v);
          ++count;
          q = ptr;
          while (q < eol && is_blank(*q)) ++q;
        }
        if (count != nc) {
          return Error(line, absl::StrCat("frame ", frame, " has ", count, " values, expected ", nc,
                                          " (the CHANNELS total)"));
        }
        ++frame;
      }
      p = eol + 1;
    }
    if (frame != data_.num_frames) {
      return Error(
          line, absl::StrCat("'Frames: ", data_.num_frames, "' but only ", frame, " frame rows"));
    }
    return absl::OkStatus();
  }

  TextScanner scanner_;
  absl::string_view source_;
  BvhData data_;
};

struct JointChannels {
  std::vector<std::pair<int, int>> rotations;  // (axis, column), file order
  std::vector<std::pair<int, int>> positions;  // (axis, column)
  bool replace = true;                         // position mode, resolved
};

}  // namespace

absl::string_view BvhChannelName(BvhChannel channel) {
  for (const auto& [c, n] : kChannelNames) {
    if (c == channel) return n;
  }
  return "?";
}

absl::StatusOr<BvhData> ParseBvh(absl::string_view text, absl::string_view source_name) {
  return BvhParser(text, source_name).Parse();
}

absl::StatusOr<BvhData> ReadBvhFile(const std::string& path) {
  absl::StatusOr<std::string> text = ReadFileToString(path);
  if (!text.ok()) return text.status();
  return ParseBvh(*text, path);
}

absl::StatusOr<MotionClip> BvhToMotionClip(const BvhData& bvh, PositionChannelMode mode) {
  const int nj = static_cast<int>(bvh.joints.size());
  const int nc = bvh.num_channels;
  const int nf = bvh.num_frames;
  if (nj == 0) return absl::InvalidArgumentError("BVH has no joints");
  if (bvh.values.size() != static_cast<size_t>(nf) * nc) {
    return absl::InvalidArgumentError("BVH value count does not match frames x channels");
  }
  MotionClip clip;
  clip.num_frames = nf;
  clip.frame_time_s = bvh.frame_time_s;
  clip.info.file_frame_time_s = bvh.frame_time_s;
  clip.skeleton.joints.reserve(nj);
  std::vector<JointChannels> chans(nj);
  for (int j = 0; j < nj; ++j) {
    const BvhJoint& bj = bvh.joints[j];
    clip.skeleton.joints.push_back(Joint{bj.name, bj.parent, bj.offset, bj.is_end_site});
    for (size_t k = 0; k < bj.channels.size(); ++k) {
      const int column = bj.first_channel + static_cast<int>(k);
      if (column >= nc) return absl::InvalidArgumentError("BVH channel column out of range");
      auto& list = IsPosition(bj.channels[k]) ? chans[j].positions : chans[j].rotations;
      list.emplace_back(AxisOf(bj.channels[k]), column);
    }
  }
  // Resolve the position-channel mode (see PositionChannelMode::kAuto).
  bool replace = mode != PositionChannelMode::kAddToOffset;
  if (mode == PositionChannelMode::kAuto && nf > 0) {
    // Mean channel value of joint j on `axis` over all frames.
    auto mean_of = [&](int column) {
      double sum = 0.0;
      for (int f = 0; f < nf; ++f) sum += bvh.values[static_cast<size_t>(f) * nc + column];
      return sum / nf;
    };
    int votes_replace = 0;
    int votes_add = 0;
    for (int j = 1; j < nj; ++j) {
      if (chans[j].positions.empty()) continue;
      Vec3 mean;
      Vec3 masked;  // OFFSET restricted to the axes that have a channel
      for (const auto& [axis, column] : chans[j].positions) {
        mean[axis] = mean_of(column);
        masked[axis] = bvh.joints[j].offset[axis];
      }
      const double len = Norm(masked);
      if (len < 1e-9) continue;
      (Dot(mean, masked) / (len * len) > 0.5 ? votes_replace : votes_add) += 1;
    }
    if (votes_replace + votes_add > 0) {
      replace = votes_replace >= votes_add;
    } else if (!chans[0].positions.empty()) {
      // Root only: decide on its axis with the largest OFFSET component.
      int best_axis = -1;
      int best_column = -1;
      for (const auto& [axis, column] : chans[0].positions) {
        if (best_axis < 0 ||
            std::abs(bvh.joints[0].offset[axis]) > std::abs(bvh.joints[0].offset[best_axis])) {
          best_axis = axis;
          best_column = column;
        }
      }
      const double o = bvh.joints[0].offset[best_axis];
      if (std::abs(o) > 1e-9) replace = mean_of(best_column) / o > 0.5;
    }
  }
  for (JointChannels& jc : chans) jc.replace = replace;
  clip.rotations.resize(static_cast<size_t>(nf) * nj);
  clip.translations.resize(static_cast<size_t>(nf) * nj);
  for (int f = 0; f < nf; ++f) {
    const double* row = bvh.values.data() + static_cast<size_t>(f) * nc;
    Mat3* rot = &clip.rotations[static_cast<size_t>(f) * nj];
    Vec3* trans = &clip.translations[static_cast<size_t>(f) * nj];
    for (int j = 0; j < nj; ++j) {
      const JointChannels& jc = chans[j];
      Mat3 r;
      for (const auto& [axis, column] : jc.rotations) r = r * RotationAboutAxis(axis, row[column]);
      rot[j] = r;
      Vec3 t = bvh.joints[j].offset;
      for (const auto& [axis, column] : jc.positions) {
        t[axis] = jc.replace ? row[column] : t[axis] + row[column];
      }
      trans[j] = t;
    }
  }
  return clip;
}

}  // namespace transmomo::mocap
