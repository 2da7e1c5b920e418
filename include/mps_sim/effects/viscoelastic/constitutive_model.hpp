#pragma once
// Constitutive models of the polymer stress tau_v (section 5 of the chapter), written as the
// ordinary differential equation d tau / dt = f(tau, L) of one material point, with the
// upper-convected derivative of Eq. 37, tau^ = d tau/dt - L tau - tau L^T, and D = (L + L^T)/2,
// L = grad u (Eq. 38). The viscoelastic effect (a later step) integrates this at every particle;
// homogeneous flows (start-up shear, uniaxial extension) test each model on its own.
#include <Eigen/Core>
#include <memory>
#include <string>

namespace mps {

using Mat3 = Eigen::Matrix3d;

class ConstitutiveModel {
 public:
  virtual ~ConstitutiveModel() = default;
  virtual std::string name() const = 0;
  // d tau / dt for the stress tau under the velocity gradient L.
  virtual Mat3 rate(const Mat3& tau, const Mat3& L) const = 0;
  virtual double relaxation_time() const = 0;
  virtual double polymer_viscosity() const = 0;  // mu0
  // The polymer modulus G = mu0 / lambda, which maps stress to conformation, tau = G (c - I).
  double modulus() const { return polymer_viscosity() / relaxation_time(); }
};

// Upper-convected Maxwell: tau + lambda tau^ = 2 mu0 D (the common limit of both models).
class UpperConvectedMaxwell : public ConstitutiveModel {
 public:
  UpperConvectedMaxwell(double lambda, double mu0) : lambda_(lambda), mu0_(mu0) {}
  std::string name() const override { return "ucm"; }
  Mat3 rate(const Mat3& tau, const Mat3& L) const override;
  double relaxation_time() const override { return lambda_; }
  double polymer_viscosity() const override { return mu0_; }

 private:
  double lambda_, mu0_;
};

// Eq. 35: tau + lambda tau^ + alpha lambda / mu0 tau.tau = 2 mu0 D.
class GiesekusModel : public ConstitutiveModel {
 public:
  GiesekusModel(double lambda, double alpha, double mu0)
      : lambda_(lambda), alpha_(alpha), mu0_(mu0) {}
  std::string name() const override { return "giesekus"; }
  Mat3 rate(const Mat3& tau, const Mat3& L) const override;
  double relaxation_time() const override { return lambda_; }
  double polymer_viscosity() const override { return mu0_; }

 private:
  double lambda_, alpha_, mu0_;
};

// Eq. 36: tau + lambda tau^ + 2 zeta lambda / (3 G) (D : tau)(tau + G I) = 2 mu0 D.
class LarsonModel : public ConstitutiveModel {
 public:
  LarsonModel(double lambda, double zeta, double G, double mu0)
      : lambda_(lambda), zeta_(zeta), G_(G), mu0_(mu0) {}
  std::string name() const override { return "larson"; }
  Mat3 rate(const Mat3& tau, const Mat3& L) const override;
  double relaxation_time() const override { return lambda_; }
  double polymer_viscosity() const override { return mu0_; }

 private:
  double lambda_, zeta_, G_, mu0_;
};

// The third model (the chapter's future work asks for one that spins longer): linear
// Phan-Thien-Tanner (Phan-Thien & Tanner 1977, with xi = 0),
//   f tau + lambda tau^ = 2 mu0 D,  f = 1 + epsilon lambda / mu0 tr(tau).
// Its steady extensional viscosity grows like 1/epsilon at high strain rates, far above
// Giesekus' (bounded by about 2 mu0 / alpha): a thread strain-hardens and thins slowly.
class PhanThienTannerModel : public ConstitutiveModel {
 public:
  PhanThienTannerModel(double lambda, double epsilon, double mu0)
      : lambda_(lambda), epsilon_(epsilon), mu0_(mu0) {}
  std::string name() const override { return "ptt"; }
  Mat3 rate(const Mat3& tau, const Mat3& L) const override;
  double relaxation_time() const override { return lambda_; }
  double polymer_viscosity() const override { return mu0_; }

 private:
  double lambda_, epsilon_, mu0_;
};

// One classical Runge-Kutta (RK4) step of d tau/dt = model.rate(tau, L) with L held constant.
Mat3 rk4_step(const ConstitutiveModel& model, const Mat3& tau, const Mat3& L, double dt);

// tau(t_end) from tau = 0 in the homogeneous flow L, by RK4 with n_steps steps.
Mat3 homogeneous_stress(const ConstitutiveModel& model, const Mat3& L, double t_end, int n_steps);

}  // namespace mps
