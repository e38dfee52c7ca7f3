// The trainer's loss log: a CSV file (one row per logged step, columns "step" then loss
// names) that survives resumes (rows after the resumed step are dropped), and its plot as a PNG.
#ifndef TRANSMOMO_TOOLS_LOSS_LOG_H_
#define TRANSMOMO_TOOLS_LOSS_LOG_H_

#include <map>
#include <string>
#include <vector>

#include "absl/status/status.h"

namespace transmomo {

class LossLog {
 public:
  // Opens `path`, keeping existing rows with step <= keep_up_to (all columns are fixed by
  // `columns`; a file with other columns is rewritten with these), and writes the header.
  // A file without a header line (written by older builds) is read as rows in the order of
  // `columns`.
  LossLog(std::string path, std::vector<std::string> columns, long keep_up_to);

  absl::Status Append(long step, const std::map<std::string, double>& values);
  // Draws the given columns against the step, log-scaled, into a PNG.
  absl::Status Plot(const std::string& png_path, const std::vector<std::string>& columns) const;

 private:
  absl::Status Rewrite() const;

  std::string path_;
  std::vector<std::string> columns_;
  std::vector<std::pair<long, std::vector<double>>> rows_;
};

}  // namespace transmomo

#endif  // TRANSMOMO_TOOLS_LOSS_LOG_H_
