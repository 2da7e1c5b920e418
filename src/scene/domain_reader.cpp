#include "domain_reader.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "mps_sim/scene/scene_keys.hpp"

namespace mps {

bool read_domain(const ParamReader& r, World& w) {
  if (!r.has("domain")) return false;
  const int d = w.dimension();
  const ParamReader dp = r.child("domain");
  BoxKeys box;
  domain_keys().read(dp, box, ReadContext{d});
  w.domain.min = box.min;
  w.domain.max = box.max;
  if (dp.has("periodic")) {
    for (const std::string& s : dp.names("periodic")) {
      if (s.size() != 1 || s[0] < 'x' || s[0] >= 'x' + d) dp.fail("periodic", "unknown axis " + s);
      w.domain.periodic[s[0] - 'x'] = true;
    }
  }
  return true;
}

Domain automatic_domain(const World& w, const Pipeline& pipeline,
                        const StabilitySettings& stability) {
  const int d = w.dimension();
  Vec3 lo = w.particles.position.front(), hi = lo;
  for (const auto& x : w.particles.position) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  const Vec3 size = hi - lo;
  Domain domain = w.domain;
  domain.min = lo - 3.0 * size;
  domain.max = hi + 3.0 * size;
  for (const auto& e : pipeline) {
    const Vec3 acceleration = e->uniform_acceleration();
    for (int a = 0; a < d; ++a) {
      const double g = acceleration[a];
      if (g == 0.0) continue;
      const double rise =
          std::min(stability.max_speed * stability.max_speed / (2.0 * std::abs(g)), 10.0 * size[a]);
      if (g < 0.0) domain.max[a] = std::max(domain.max[a], hi[a] + rise);
      if (g > 0.0) domain.min[a] = std::min(domain.min[a], lo[a] - rise);
    }
  }
  if (d == 2) domain.min.z() = domain.max.z() = 0.0;
  return domain;
}

}  // namespace mps
