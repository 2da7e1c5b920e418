#include "mps_sim/core/events.hpp"

namespace mps {

const Event& EventLog::emit(double time, std::string type, std::string message,
                            const Vec3& position, double value, double total) {
  Event e;
  e.sequence = events_.size();
  e.time = time;
  e.type = std::move(type);
  e.message = std::move(message);
  e.position = position;
  e.value = value;
  e.total = total;
  events_.push_back(std::move(e));
  return events_.back();
}

}  // namespace mps
