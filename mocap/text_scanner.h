// text_scanner.h: a fast, allocation-free scanner over a whole text file held
// in memory, with 1-based line numbers for error messages. Used by the BVH and
// ASF/AMC parsers. Numbers are parsed with std::from_chars (locale-independent;
// accepts "1", "-0", ".5", "1e-3"; rejects NaN/Inf).
#ifndef TRANSMOMO_MOCAP_TEXT_SCANNER_H_
#define TRANSMOMO_MOCAP_TEXT_SCANNER_H_

#include <cstddef>

#include "absl/strings/string_view.h"

namespace transmomo::mocap {

// Parses the whole token as a finite double / int. Returns false otherwise.
bool ParseDouble(absl::string_view token, double* value);
bool ParseInt(absl::string_view token, int* value);

class TextScanner {
 public:
  explicit TextScanner(absl::string_view text) : text_(text) {}

  // Next whitespace-separated token (may cross lines); empty at end of text.
  absl::string_view NextToken();
  // Like NextToken but does not advance.
  absl::string_view PeekToken();
  // Next token only if it is on the current line; empty (and no advance) if
  // the rest of the line is blank.
  absl::string_view NextTokenOnLine();
  // The rest of the current line, whitespace-trimmed; advances past the '\n'.
  absl::string_view RestOfLine();
  // True once only whitespace remains.
  bool AtEnd();
  // 1-based line number of the scanner position (the line of the last token
  // returned, or of the next one after a newline was skipped).
  int line() const { return line_; }
  // Line number of the last token returned by NextToken/NextTokenOnLine.
  int token_line() const { return token_line_; }
  // The unread rest of the text (starts on line()).
  absl::string_view Remaining() const { return text_.substr(pos_); }

 private:
  void SkipSpaces(bool cross_lines);

  absl::string_view text_;
  size_t pos_ = 0;
  int line_ = 1;
  int token_line_ = 1;
};

}  // namespace transmomo::mocap

#endif  // TRANSMOMO_MOCAP_TEXT_SCANNER_H_
