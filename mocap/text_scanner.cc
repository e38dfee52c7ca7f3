// text_scanner.cc: tokenizer and from_chars-based number parsing.
#include "mocap/text_scanner.h"

#include <charconv>
#include <cmath>

namespace transmomo::mocap {
namespace {

bool IsSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

}  // namespace

bool ParseDouble(absl::string_view token, double* value) {
  if (token.empty()) return false;
  const char* begin = token.data();
  const char* end = begin + token.size();
  if (*begin == '+') ++begin;  // from_chars rejects a leading '+'
  double v = 0.0;
  auto [ptr, ec] = std::from_chars(begin, end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

bool ParseInt(absl::string_view token, int* value) {
  if (token.empty()) return false;
  const char* begin = token.data();
  const char* end = begin + token.size();
  if (*begin == '+') ++begin;
  int v = 0;
  auto [ptr, ec] = std::from_chars(begin, end, v);
  if (ec != std::errc() || ptr != end) return false;
  *value = v;
  return true;
}

void TextScanner::SkipSpaces(bool cross_lines) {
  while (pos_ < text_.size() && IsSpace(text_[pos_])) {
    if (text_[pos_] == '\n') {
      if (!cross_lines) return;
      ++line_;
    }
    ++pos_;
  }
}

absl::string_view TextScanner::NextToken() {
  SkipSpaces(/*cross_lines=*/true);
  const size_t start = pos_;
  while (pos_ < text_.size() && !IsSpace(text_[pos_])) ++pos_;
  token_line_ = line_;
  return text_.substr(start, pos_ - start);
}

absl::string_view TextScanner::PeekToken() {
  const size_t saved_pos = pos_;
  const int saved_line = line_;
  const int saved_token_line = token_line_;
  absl::string_view token = NextToken();
  pos_ = saved_pos;
  line_ = saved_line;
  token_line_ = saved_token_line;
  return token;
}

absl::string_view TextScanner::NextTokenOnLine() {
  SkipSpaces(/*cross_lines=*/false);
  const size_t start = pos_;
  while (pos_ < text_.size() && !IsSpace(text_[pos_])) ++pos_;
  if (pos_ > start) token_line_ = line_;
  return text_.substr(start, pos_ - start);
}

absl::string_view TextScanner::RestOfLine() {
  SkipSpaces(/*cross_lines=*/false);
  const size_t start = pos_;
  while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  size_t end = pos_;
  while (end > start && IsSpace(text_[end - 1])) --end;
  if (pos_ < text_.size()) {
    ++pos_;  // consume '\n'
    ++line_;
  }
  return text_.substr(start, end - start);
}

bool TextScanner::AtEnd() {
  SkipSpaces(/*cross_lines=*/true);
  return pos_ >= text_.size();
}

}  // namespace transmomo::mocap
