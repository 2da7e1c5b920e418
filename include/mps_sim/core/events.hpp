#pragma once
// Events the simulation reports (rollback, bleeding, burst, thread break...). Each carries a
// sequence number, so a consumer can tell that none was dropped.
#include <cstdint>
#include <string>
#include <vector>

#include "mps_sim/core/types.hpp"

namespace mps {

struct Event {
  std::uint64_t sequence = 0;
  double time = 0.0;
  std::string type;     // e.g. "rollback"
  std::string message;  // one human-readable line
  Vec3 position = Vec3::Zero();
  double value = 0.0;  // the event's number (bleeding: rate; wall_cut: bonds broken)
  double total = 0.0;  // a running total where the event has one (bleeding: cumulative volume)
};

class EventLog {
 public:
  const Event& emit(double time, std::string type, std::string message,
                    const Vec3& position = Vec3::Zero(), double value = 0.0, double total = 0.0);
  const std::vector<Event>& all() const { return events_; }
  std::uint64_t next_sequence() const { return events_.size(); }

 private:
  std::vector<Event> events_;
};

}  // namespace mps
