#pragma once
// Small ODEs with closed-form solutions for the integrator tests (shared by integrator_*_test.cpp).
//
//   HarmonicOscillator  x'' = -omega^2 x            x(t) = x0 cos(omega t) + v0/omega sin(omega t)
//   DampedOscillator    x'' + 2 zeta omega x' + omega^2 x = 0 (zeta < 1), closed form below
//   Pendulum            theta'' = -(g/L) sin(theta), energy E = L^2 theta'^2 / 2 - g L cos(theta)
//   QuadraticBlowUp     x' = x^2, x(0) = 1: x(t) = 1 / (1 - t), a singularity at t = 1

#include <Eigen/Core>
#include <cmath>
#include <string>

#include "rfe/dynamic_system.h"

namespace rfekit::rfe::test {

class HarmonicOscillator final : public OdeSystem {
 public:
  explicit HarmonicOscillator(double omega) : omega_(omega) {}
  int StateSize() const override { return 2; }
  bool Derivative(double /*t*/, Eigen::Ref<const Eigen::VectorXd> x,
                  Eigen::Ref<Eigen::VectorXd> xdot) override {
    xdot[0] = x[1];
    xdot[1] = -omega_ * omega_ * x[0];
    return true;
  }
  std::string StateName(int i) const override { return i == 0 ? "position" : "velocity"; }
  bool HasJacobian() const override { return true; }
  bool Jacobian(double /*t*/, Eigen::Ref<const Eigen::VectorXd> /*x*/,
                Eigen::Ref<Eigen::MatrixXd> j) override {
    j << 0.0, 1.0, -omega_ * omega_, 0.0;
    return true;
  }
  // Closed form from x(0) = x0.
  Eigen::Vector2d Exact(double t, const Eigen::Vector2d& x0) const {
    const double c = std::cos(omega_ * t), s = std::sin(omega_ * t);
    return {x0[0] * c + x0[1] / omega_ * s, -x0[0] * omega_ * s + x0[1] * c};
  }

 private:
  double omega_;
};

class DampedOscillator final : public OdeSystem {
 public:
  DampedOscillator(double omega, double zeta) : omega_(omega), zeta_(zeta) {}
  int StateSize() const override { return 2; }
  bool Derivative(double /*t*/, Eigen::Ref<const Eigen::VectorXd> x,
                  Eigen::Ref<Eigen::VectorXd> xdot) override {
    xdot[0] = x[1];
    xdot[1] = -2.0 * zeta_ * omega_ * x[1] - omega_ * omega_ * x[0];
    return true;
  }
  // x(t) = e^(-zeta omega t) (x0 cos(wd t) + (v0 + zeta omega x0)/wd sin(wd t)),
  // wd = omega sqrt(1 - zeta^2).
  Eigen::Vector2d Exact(double t, const Eigen::Vector2d& x0) const {
    const double sigma = zeta_ * omega_;
    const double wd = omega_ * std::sqrt(1.0 - zeta_ * zeta_);
    const double b = (x0[1] + sigma * x0[0]) / wd;
    const double e = std::exp(-sigma * t), c = std::cos(wd * t), s = std::sin(wd * t);
    const double x = e * (x0[0] * c + b * s);
    const double v = -sigma * x + e * (-x0[0] * wd * s + b * wd * c);
    return {x, v};
  }

 private:
  double omega_, zeta_;
};

class Pendulum final : public OdeSystem {
 public:
  Pendulum(double g, double length) : g_(g), l_(length) {}
  int StateSize() const override { return 2; }
  bool Derivative(double /*t*/, Eigen::Ref<const Eigen::VectorXd> x,
                  Eigen::Ref<Eigen::VectorXd> xdot) override {
    xdot[0] = x[1];
    xdot[1] = -(g_ / l_) * std::sin(x[0]);
    return true;
  }
  // Energy per unit mass, J/kg.
  double Energy(Eigen::Ref<const Eigen::VectorXd> x) const {
    return 0.5 * l_ * l_ * x[1] * x[1] - g_ * l_ * std::cos(x[0]);
  }

 private:
  double g_, l_;
};

class QuadraticBlowUp final : public OdeSystem {
 public:
  int StateSize() const override { return 1; }
  bool Derivative(double /*t*/, Eigen::Ref<const Eigen::VectorXd> x,
                  Eigen::Ref<Eigen::VectorXd> xdot) override {
    xdot[0] = x[0] * x[0];
    return true;
  }
  std::string StateName(int /*i*/) const override { return "blow_up"; }
};

}  // namespace rfekit::rfe::test
