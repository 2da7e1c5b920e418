#include "mps_sim/io/csv_writer.hpp"

#include <iomanip>
#include <stdexcept>

namespace mps {

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& header)
    : path_(path), out_(path) {
  if (!out_) throw std::runtime_error(path + ": cannot write CSV file");
  row_text(header);
}

void CsvWriter::row(const std::vector<double>& values) {
  out_ << std::setprecision(10);
  for (std::size_t k = 0; k < values.size(); ++k) out_ << (k ? "," : "") << values[k];
  out_ << '\n' << std::flush;
}

void CsvWriter::row_text(const std::vector<std::string>& values) {
  for (std::size_t k = 0; k < values.size(); ++k) out_ << (k ? "," : "") << values[k];
  out_ << '\n' << std::flush;
}

}  // namespace mps
