#include "mps_sim/scene/key_table.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace mps {

bool Range::contains(double v) const {
  const bool above_lo = lo_open ? v > lo : v >= lo;
  const bool below_hi = hi_open ? v < hi : v <= hi;
  return above_lo && below_hi;
}

std::string Range::text() const {
  const bool no_lo = std::isinf(lo), no_hi = std::isinf(hi);
  if (no_lo && no_hi) return "any number";
  if (no_hi) return std::string(lo_open ? "> " : ">= ") + format_number(lo);
  if (no_lo) return std::string(hi_open ? "< " : "<= ") + format_number(hi);
  return std::string("in ") + (lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) +
         (hi_open ? ")" : "]");
}

std::string format_number(double v) {
  char buffer[32];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
    if (std::strtod(buffer, nullptr) == v) break;
  }
  return buffer;
}

namespace {

// A cell of a markdown table: '|' would end it.
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace

void write_key_docs(std::ostream& out, const std::string& heading, const std::string& help,
                    const std::vector<KeyDoc>& keys) {
  out << heading << "\n\n";
  if (!help.empty()) out << help << "\n\n";
  if (keys.empty()) {
    out << "No keys.\n\n";
    return;
  }
  out << "| key | type | default | unit | range | description |\n";
  out << "|---|---|---|---|---|---|\n";
  for (const auto& k : keys) {
    std::string help_text = k.help;
    if (!k.condition.empty()) help_text += " (only with " + k.condition + ")";
    out << "| `" << k.name << "` | " << cell(k.type) << " | " << cell(k.default_text) << " | "
        << cell(k.unit) << " | " << cell(k.range) << " | " << cell(help_text) << " |\n";
  }
  out << "\n";
}

}  // namespace mps
