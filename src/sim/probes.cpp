#include "mps_sim/sim/probes.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "mps_sim/mps/kernel.hpp"

namespace mps {

namespace {

const char* kAxes[] = {"x", "y", "z"};

// name_x, name_y (, name_z): the columns of a per-axis probe.
std::vector<std::string> axis_columns(const std::string& name, int dimension) {
  std::vector<std::string> c;
  c.reserve(dimension);
  for (int a = 0; a < dimension; ++a) c.push_back(name + "_" + kAxes[a]);
  return c;
}

class Extreme : public Probe {
 public:
  Extreme(std::string name, Index material, int axis, bool largest)
      : name_(std::move(name)), material_(material), axis_(axis), largest_(largest) {}
  std::vector<std::string> columns() const override { return {name_}; }
  void sample(const World& w, const Stepper&, const StepReport&,
              std::vector<double>& out) const override {
    double v = largest_ ? -std::numeric_limits<double>::infinity()
                        : std::numeric_limits<double>::infinity();
    const auto& p = w.particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.material[i] != material_) continue;
      v = largest_ ? std::max(v, p.position[i][axis_]) : std::min(v, p.position[i][axis_]);
    }
    out.push_back(std::isfinite(v) ? v : std::nan(""));
  }

 private:
  std::string name_;
  Index material_;
  int axis_;
  bool largest_;
};

class Centroid : public Probe {
 public:
  Centroid(std::string name, Index material, int dimension)
      : name_(std::move(name)), material_(material), d_(dimension) {}
  std::vector<std::string> columns() const override { return axis_columns(name_, d_); }
  void sample(const World& w, const Stepper&, const StepReport&,
              std::vector<double>& out) const override {
    Vec3 sum = Vec3::Zero();
    std::size_t count = 0;
    const auto& p = w.particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.material[i] != material_) continue;
      sum += p.position[i];
      ++count;
    }
    for (int a = 0; a < d_; ++a) out.push_back(count ? sum[a] / count : std::nan(""));
  }

 private:
  std::string name_;
  Index material_;
  int d_;
};

class PressureAt : public Probe {
 public:
  PressureAt(std::string name, const Vec3& point) : name_(std::move(name)), point_(point) {}
  std::vector<std::string> columns() const override { return {name_}; }
  // Weighted mean of the pressure of fluid and wall particles within re (Eq. 17 weight), the
  // usual way to read a pressure gauge in MPS.
  void sample(const World& w, const Stepper&, const StepReport&,
              std::vector<double>& out) const override {
    const auto& p = w.particles;
    const double re = w.re_number_density();
    double sw = 0.0, swp = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] == ParticleKind::Dummy) continue;
      const double r = w.domain.displacement(point_, p.position[i]).norm();
      const double wt = r < 1e-12 ? weight(1e-12 * re, re) : weight(r, re);
      sw += wt;
      swp += wt * p.pressure[i];
    }
    out.push_back(sw > 0.0 ? swp / sw : std::nan(""));
  }

 private:
  std::string name_;
  Vec3 point_;
};

class KineticEnergy : public Probe {
 public:
  KineticEnergy(std::string name, Index material) : name_(std::move(name)), material_(material) {}
  std::vector<std::string> columns() const override { return {name_}; }
  // Sum of 1/2 m u^2 with m = rho l0^d (J, or J/m in 2D).
  void sample(const World& w, const Stepper&, const StepReport&,
              std::vector<double>& out) const override {
    const auto& p = w.particles;
    const double vol = std::pow(w.spacing, w.dimension());
    double e = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!moves_freely(p.kind[i]) || (material_ >= 0 && p.material[i] != material_)) continue;
      e += 0.5 * w.materials[p.material[i]].density * vol * p.velocity[i].squaredNorm();
    }
    out.push_back(e);
  }

 private:
  std::string name_;
  Index material_;
};

class MaxDensityError : public Probe {
 public:
  explicit MaxDensityError(std::string name) : name_(std::move(name)) {}
  std::vector<std::string> columns() const override { return {name_}; }
  void sample(const World&, const Stepper&, const StepReport& last,
              std::vector<double>& out) const override {
    out.push_back(last.max_density_error);
  }

 private:
  std::string name_;
};

class ParticleCount : public Probe {
 public:
  ParticleCount(std::string name, Index material) : name_(std::move(name)), material_(material) {}
  std::vector<std::string> columns() const override { return {name_}; }
  void sample(const World& w, const Stepper&, const StepReport&,
              std::vector<double>& out) const override {
    out.push_back(static_cast<double>(
        std::count(w.particles.material.begin(), w.particles.material.end(), material_)));
  }

 private:
  std::string name_;
  Index material_;
};

class ToolWrench : public Probe {
 public:
  ToolWrench(std::string name, int tool, int dimension)
      : name_(std::move(name)), tool_(tool), d_(dimension) {}
  std::vector<std::string> columns() const override {
    std::vector<std::string> c;
    for (int a = 0; a < d_; ++a) c.push_back(name_ + "_f" + kAxes[a]);
    if (d_ == 2) {
      c.push_back(name_ + "_tz");
    } else {
      for (int a = 0; a < 3; ++a) c.push_back(name_ + "_t" + kAxes[a]);
    }
    return c;
  }
  // Force and torque on the tool, in the tool frame (sim/tool_wrench.hpp).
  void sample(const World& w, const Stepper&, const StepReport&,
              std::vector<double>& out) const override {
    const Wrench& wr = w.tools.tool(tool_).wrench;
    for (int a = 0; a < d_; ++a) out.push_back(wr.force[a]);
    if (d_ == 2) {
      out.push_back(wr.torque.z());
    } else {
      for (int a = 0; a < 3; ++a) out.push_back(wr.torque[a]);
    }
  }

 private:
  std::string name_;
  int tool_;
  int d_;
};

// The thread's neck (the spinnability scene): the least cross-section of a fluid between two
// tools. Along the axis from tool a's frame origin to tool b's, each of the material's particles
// spreads its volume l0^d over a triangle 2 l0 wide (area 1 per unit length, linear
// cloud-in-cell), and the fluid's cross-section A(s) is the sum, sampled every l0 / 4 from the
// fluid's first particle to its last (within the two origins); the least sample is the neck area
// (m^2 in 3D, m in 2D). The triangles of layers l0 apart add up to 1 everywhere between them, so
// a lattice block gives its exact cross-section (unit_thread_break) and the measure changes
// smoothly as the particles move (a box window instead counts whole layers: +-1 layer in 2). A
// gap of 2 l0 or more between two parts gives 0; inside a cup-shaped grip A is the fluid the cup
// holds. NaN when the fluid is shorter than l0 / 4.
class NeckArea : public Probe {
 public:
  NeckArea(std::string name, Index material, int tool_a, int tool_b)
      : name_(std::move(name)), material_(material), tool_a_(tool_a), tool_b_(tool_b) {}
  std::vector<std::string> columns() const override { return {name_}; }
  void sample(const World& w, const Stepper&, const StepReport&,
              std::vector<double>& out) const override {
    const auto& p = w.particles;
    const Vec3 origin = w.tools.tool(tool_a_).pose.position;
    const Vec3 to_b = w.tools.tool(tool_b_).pose.position - origin;
    const Vec3 axis = to_b.normalized();
    const auto along = [&](std::size_t i) { return (p.position[i] - origin).dot(axis); };
    const auto in_fluid = [&](std::size_t i) {
      return p.material[i] == material_ && moves_freely(p.kind[i]);
    };
    double lo = std::numeric_limits<double>::infinity();
    double hi = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (in_fluid(i)) lo = std::min(lo, along(i)), hi = std::max(hi, along(i));
    }
    lo = std::max(lo, 0.0), hi = std::min(hi, to_b.norm());
    const double l0 = w.spacing;
    const double step = 0.25 * l0;
    if (!(hi - lo >= step)) {
      out.push_back(std::nan(""));
      return;
    }
    const auto samples = static_cast<std::ptrdiff_t>(std::floor((hi - lo) / step)) + 1;
    area_.assign(static_cast<std::size_t>(samples), 0.0);
    const double volume_per_length = std::pow(l0, w.dimension()) / l0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!in_fluid(i)) continue;
      const double s = along(i) - lo;
      const auto first = std::max<std::ptrdiff_t>(0, std::ceil((s - l0) / step));
      const auto last = std::min<std::ptrdiff_t>(samples - 1, std::floor((s + l0) / step));
      for (std::ptrdiff_t k = first; k <= last; ++k) {
        area_[k] += volume_per_length * std::max(0.0, 1.0 - std::abs(s - k * step) / l0);
      }
    }
    out.push_back(*std::min_element(area_.begin(), area_.end()));
  }

 private:
  std::string name_;
  Index material_;
  int tool_a_, tool_b_;
  mutable std::vector<double> area_;  // scratch: A at the samples
};

// The largest displacement |x - x0| of a material's particles from where the scene put them (the
// peak deflection of a vessel wall), or with an axis the largest |x - x0| along it (a bulge).
class MaxDisplacement : public Probe {
 public:
  MaxDisplacement(std::string name, Index material, int axis)
      : name_(std::move(name)), material_(material), axis_(axis) {}
  std::vector<std::string> columns() const override { return {name_}; }
  void sample(const World& w, const Stepper&, const StepReport&,
              std::vector<double>& out) const override {
    const auto& p = w.particles;
    const auto& x0 = p.vector_field(kInitialPosition);
    double v = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.material[i] != material_) continue;
      const Vec3 u = w.domain.displacement(x0[i], p.position[i]);
      v = std::max(v, axis_ < 0 ? u.norm() : std::abs(u[axis_]));
    }
    out.push_back(v);
  }

 private:
  std::string name_;
  Index material_;
  int axis_;  // -1: the norm
};

// The mean velocity of a material (a bubble's rise velocity): one column per axis.
class MeanVelocity : public Probe {
 public:
  MeanVelocity(std::string name, Index material, int dimension)
      : name_(std::move(name)), material_(material), d_(dimension) {}
  std::vector<std::string> columns() const override { return axis_columns(name_, d_); }
  void sample(const World& w, const Stepper&, const StepReport&,
              std::vector<double>& out) const override {
    Vec3 sum = Vec3::Zero();
    int n = 0;
    for (std::size_t i = 0; i < w.particles.size(); ++i) {
      if (w.particles.material[i] != material_) continue;
      sum += w.particles.velocity[i];
      ++n;
    }
    for (int k = 0; k < d_; ++k) out.push_back(n > 0 ? sum[k] / n : std::nan(""));
  }

 private:
  std::string name_;
  Index material_;
  int d_;
};

// A shape measure of a material's particles: sqrt(largest / smallest eigenvalue) of the
// covariance of their positions (1 for a disc or sphere, 2 for an ellipse twice as long as wide).
class AspectRatio : public Probe {
 public:
  AspectRatio(std::string name, Index material, int dimension)
      : name_(std::move(name)), material_(material), d_(dimension) {}
  std::vector<std::string> columns() const override { return {name_}; }
  void sample(const World& w, const Stepper&, const StepReport&,
              std::vector<double>& out) const override {
    const auto& p = w.particles;
    Vec3 mean = Vec3::Zero();
    int n = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.material[i] != material_) continue;
      mean += p.position[i];
      ++n;
    }
    if (n < 3) {
      out.push_back(std::nan(""));
      return;
    }
    mean /= n;
    Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.material[i] != material_) continue;
      const Vec3 x = p.position[i] - mean;
      c += x * x.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(c);
    const Eigen::Vector3d& ev = eig.eigenvalues();  // ascending; in 2D the first is 0 (z)
    const double smallest = d_ == 2 ? ev[1] : ev[0];
    out.push_back(smallest > 0.0 ? std::sqrt(ev[2] / smallest) : std::nan(""));
  }

 private:
  std::string name_;
  Index material_;
  int d_;
};

}  // namespace

std::unique_ptr<Probe> extreme_coordinate_probe(std::string name, Index material, int axis,
                                                bool largest) {
  return std::make_unique<Extreme>(std::move(name), material, axis, largest);
}
std::unique_ptr<Probe> centroid_probe(std::string name, Index material, int dimension) {
  return std::make_unique<Centroid>(std::move(name), material, dimension);
}
std::unique_ptr<Probe> mean_velocity_probe(std::string name, Index material, int dimension) {
  return std::make_unique<MeanVelocity>(std::move(name), material, dimension);
}
std::unique_ptr<Probe> aspect_ratio_probe(std::string name, Index material, int dimension) {
  return std::make_unique<AspectRatio>(std::move(name), material, dimension);
}
std::unique_ptr<Probe> pressure_at_probe(std::string name, const Vec3& point) {
  return std::make_unique<PressureAt>(std::move(name), point);
}
std::unique_ptr<Probe> kinetic_energy_probe(std::string name, Index material) {
  return std::make_unique<KineticEnergy>(std::move(name), material);
}
std::unique_ptr<Probe> max_density_error_probe(std::string name) {
  return std::make_unique<MaxDensityError>(std::move(name));
}
std::unique_ptr<Probe> particle_count_probe(std::string name, Index material) {
  return std::make_unique<ParticleCount>(std::move(name), material);
}
std::unique_ptr<Probe> max_displacement_probe(std::string name, Index material, int axis) {
  return std::make_unique<MaxDisplacement>(std::move(name), material, axis);
}
std::unique_ptr<Probe> tool_wrench_probe(std::string name, int tool, int dimension) {
  return std::make_unique<ToolWrench>(std::move(name), tool, dimension);
}
std::unique_ptr<Probe> neck_area_probe(std::string name, Index material, int tool_a, int tool_b) {
  return std::make_unique<NeckArea>(std::move(name), material, tool_a, tool_b);
}

}  // namespace mps
