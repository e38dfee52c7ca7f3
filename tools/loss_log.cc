// CSV loss log and its PNG plot; see loss_log.h.
#include "tools/loss_log.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "model/safetensors.h"

namespace transmomo {

LossLog::LossLog(std::string path, std::vector<std::string> columns, long keep_up_to)
    : path_(std::move(path)), columns_(std::move(columns)) {
  std::ifstream in(path_);
  std::string line;
  if (!std::getline(in, line)) {
    Rewrite().IgnoreError();  // a new (or empty) file starts with the header
    return;
  }
  std::vector<std::string> header = absl::StrSplit(line, ',');
  bool first_is_row = false;
  if (header.empty() || header[0] != "step") {
    // Written before the header fix: rows only, in this column order (columns are only ever
    // appended to the list), so the cells map by position.
    header = {"step"};
    header.insert(header.end(), columns_.begin(), columns_.end());
    first_is_row = true;
  }
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < header.size(); ++i) index[header[i]] = i;
  while (first_is_row || std::getline(in, line)) {
    first_is_row = false;
    std::vector<std::string> cells = absl::StrSplit(line, ',');
    if (cells.empty() || cells[0].empty()) continue;
    const long step = std::stol(cells[0]);
    if (step > keep_up_to) continue;
    std::vector<double> values;
    for (const auto& c : columns_) {
      auto it = index.find(c);
      values.push_back(it != index.end() && it->second < cells.size() && !cells[it->second].empty()
                           ? std::stod(cells[it->second])
                           : std::numeric_limits<double>::quiet_NaN());
    }
    rows_.emplace_back(step, std::move(values));
  }
  in.close();
  Rewrite().IgnoreError();  // normalizes the file to the kept rows
}

absl::Status LossLog::Rewrite() const {
  std::ostringstream out;
  out << "step," << absl::StrJoin(columns_, ",") << "\n";
  for (const auto& [step, values] : rows_) {
    out << step;
    for (double v : values) {
      out << ',';
      if (!std::isnan(v)) out << v;
    }
    out << '\n';
  }
  return WriteFileAtomically(path_, out.str());
}

absl::Status LossLog::Append(long step, const std::map<std::string, double>& values) {
  std::vector<double> row;
  for (const auto& c : columns_) {
    auto it = values.find(c);
    row.push_back(it == values.end() ? std::numeric_limits<double>::quiet_NaN() : it->second);
  }
  rows_.emplace_back(step, row);
  std::ofstream out(path_, std::ios::app);
  if (!out) return absl::UnavailableError(absl::StrCat("cannot append to ", path_));
  out << step;
  for (double v : row) {
    out << ',';
    if (!std::isnan(v)) out << v;
  }
  out << '\n';
  return out ? absl::OkStatus() : absl::UnavailableError(absl::StrCat("cannot write ", path_));
}

absl::Status LossLog::Plot(const std::string& png_path,
                           const std::vector<std::string>& columns) const {
  const int w = 900, h = 480, left = 70, right = 160, top = 20, bottom = 50;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  if (rows_.empty()) return absl::FailedPreconditionError("no rows to plot");
  long max_step = 1;
  double lo = std::numeric_limits<double>::max(), hi = -lo;
  std::vector<size_t> idx;
  for (const auto& c : columns) {
    for (size_t i = 0; i < columns_.size(); ++i) if (columns_[i] == c) idx.push_back(i);
  }
  for (const auto& [step, values] : rows_) {
    max_step = std::max(max_step, step);
    for (size_t i : idx) {
      if (values[i] > 0 && std::isfinite(values[i])) {
        lo = std::min(lo, std::log10(values[i]));
        hi = std::max(hi, std::log10(values[i]));
      }
    }
  }
  if (lo > hi) return absl::FailedPreconditionError("nothing positive to plot");
  lo = std::floor(lo);
  hi = std::ceil(hi + 1e-9);
  auto px = [&](double step) { return left + (w - left - right) * step / max_step; };
  auto py = [&](double v) { return top + (h - top - bottom) * (hi - std::log10(v)) / (hi - lo); };
  cv::rectangle(img, {left, top}, {w - right, h - bottom}, cv::Scalar(0, 0, 0));
  for (double e = lo; e <= hi; e += 1) {
    const int y = static_cast<int>(py(std::pow(10, e)));
    cv::line(img, {left, y}, {w - right, y}, cv::Scalar(220, 220, 220));
    cv::putText(img, absl::StrCat("1e", static_cast<int>(e)), {5, y + 4}, cv::FONT_HERSHEY_SIMPLEX,
                0.45, cv::Scalar(0, 0, 0));
  }
  cv::putText(img, absl::StrCat("step (max ", max_step, ")"), {w / 2 - 60, h - 15},
              cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0));
  const cv::Scalar colours[] = {{200, 0, 0}, {0, 150, 0}, {0, 0, 220}, {150, 0, 150},
                                {0, 150, 150}, {120, 120, 0}, {60, 60, 60}};
  for (size_t c = 0; c < idx.size(); ++c) {
    const cv::Scalar colour = colours[c % 7];
    cv::Point prev(-1, -1);
    for (const auto& [step, values] : rows_) {
      const double v = values[idx[c]];
      if (!(v > 0) || !std::isfinite(v)) continue;
      cv::Point p(static_cast<int>(px(step)), static_cast<int>(py(v)));
      if (prev.x >= 0) cv::line(img, prev, p, colour, 1, cv::LINE_AA);
      prev = p;
    }
    cv::putText(img, columns[c], {w - right + 10, top + 20 + 20 * static_cast<int>(c)},
                cv::FONT_HERSHEY_SIMPLEX, 0.5, colour);
  }
  std::vector<uchar> png;
  if (!cv::imencode(".png", img, png)) return absl::InternalError("PNG encoding failed");
  return WriteFileAtomically(png_path, std::string(png.begin(), png.end()));
}

}  // namespace transmomo
