#pragma once
// Bleeding detector (section 6, "rupture and bleeding"): blood that leaves the vessel through a
// breach. An event detector in the pipeline, like thread_break: it adds no force.
//
// Outside the vessel: the lumen is what the wall's lining encloses, judged by the generalised
// winding number of the lining (Jacobson et al. 2013), which stays 1 inside a closed lining however
// it deforms, is 0 outside, and falls smoothly from 1 to 0 through a hole in it:
//  - the lining: the wall particles (of the elastic `wall`, and of any fixed walls `closed_by`
//    that close the lumen, e.g. a tube's end clamps) within re of blood at the start, each with
//    its reference outward normal N_i ~ sum_b w(|X_ib|) X_ib / |X_ib| (away from the blood);
//  - carried with the deformation as an area vector by Nanson's formula, s_i = J_i F_i^-T N_i,
//    F_i the wall's local deformation gradient by least squares over its reference neighbours
//    (wall particles j with |X_ij| < re): F_i = (sum_j w x_ij X_ij^T)(sum_j w X_ij X_ij^T)^-1.
//    Lining particles that lost more than half their bonds (`damage` > 0.5: the debris of a cut)
//    are no longer wall and drop out, which is what opens the lining at a breach;
//  - the winding number at x, w(x) = (1/w0) sum_i s_i . (x_i - x) / (S_d |x_i - x|^d)
//    (S_2 = 2 pi, S_3 = 4 pi: the flux of a point source at x through the lining), with w0 the
//    mean raw value over the blood at the start, so that w = 1 in the intact lumen (the lining is
//    one to two particle layers thick and its elements are not exactly l0 apart).
// A blood particle has leaked once w < `threshold` (default 0.25: it has passed the mouth of the
// breach). Leaking is a latch: once out, a particle stays counted (field `leaked` = 1; its last
// w is in `winding`) whatever it does next. Blood inside an intact lining keeps w near 1.
// Cost: (blood not yet leaked) x (lining particles) per step, fine for sections and small
// vessels; a large 3D vessel would want a tree (Barnes-Hut) for the sum.
//
// Volume: each particle stands for l0^d (m^3, m^2 in 2D). Events (value: rate, total: cumulative
// leaked volume; position: the centroid of the leaks in the rate window):
//  - bleeding_start at the first leak (or the first after a stop);
//  - bleeding_ongoing every `report_interval` s while bleeding;
//  - bleeding_stop when no particle leaked for `stop_after` s (rate 0).
// The rate is the volume leaked over the last report_interval, divided by it.
// Scene keys: docs/scene-reference.md, `type: bleeding`.
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "mps_sim/effects/effect.hpp"
#include "mps_sim/effects/pipeline.hpp"

namespace mps {

class Bleeding : public Effect {
 public:
  struct Settings {
    Index blood = -1;               // material index of the blood
    Index wall = -1;                // material index of the vessel wall
    std::vector<Index> closed_by;   // fixed walls that close the lumen
    double threshold = 0.25;        // winding number below which blood is outside
    double report_interval = 0.01;  // s
    double stop_after = 0.02;       // s
  };
  static constexpr const char* kLeaked = "leaked";           // 1 once a blood particle leaked
  static constexpr const char* kWallNormal = "wall_normal";  // reference outward normal N
  static constexpr const char* kWinding = "winding_number";  // w of the blood (last evaluated)

  Bleeding(World& world, Settings settings);
  // The bleeding detector of a pipeline (nullptr if the scene lists none).
  static const Bleeding* of(const Pipeline& pipeline);

  std::string name() const override { return "bleeding"; }
  void end_step(const EffectContext& ctx, EventLog& events) override;

  double leaked_volume() const { return leaked_volume_; }  // m^3 (m^2 in 2D), since the start
  std::size_t leaked_particles() const { return leaked_particles_; }
  bool bleeding() const { return bleeding_; }

 private:
  void reference_normals(World& world);
  // The lining's current area vectors s_i (zero off the lining).
  void lining_now(const EffectContext& ctx);
  static double raw_winding(const std::vector<Vec3>& x, const std::vector<Vec3>& s, const Vec3& q,
                            int d);

  struct Leak {
    double time;
    int count;
    Vec3 position_sum;
  };
  Settings settings_;
  double particle_volume_;
  std::vector<Vec3> area_;  // per particle, this step
  std::vector<Vec3> lining_x_, lining_s_;
  double w0_ = 1.0;
  std::vector<char> fresh_;  // per particle: leaked in this step
  std::deque<Leak> window_;  // leaks within the last report_interval
  double leaked_volume_ = 0.0;
  std::size_t leaked_particles_ = 0;
  bool bleeding_ = false;
  double last_leak_ = 0.0, last_report_ = 0.0;
  Vec3 last_position_ = Vec3::Zero();
};

}  // namespace mps
