#pragma once
// A CSV file written row by row and flushed, so it is complete whenever the run stops.
#include <fstream>
#include <string>
#include <vector>

namespace mps {

class CsvWriter {
 public:
  CsvWriter(const std::string& path, const std::vector<std::string>& header);
  void row(const std::vector<double>& values);
  void row_text(const std::vector<std::string>& values);

 private:
  std::string path_;
  std::ofstream out_;
};

}  // namespace mps
