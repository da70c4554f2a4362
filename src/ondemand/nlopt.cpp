// NLopt's functions that omnibench calls (nlopt.h), each forwarding to libnlopt's own, which the
// first call loads (omni/ondemand/library.hpp).
#include <nlopt.h>

#include "omni/ondemand/library.hpp"

extern "C" {

nlopt_opt nlopt_create(nlopt_algorithm algorithm, unsigned n) {
  static auto* const real = omni::ondemand::nlopt().function<decltype(nlopt_create)>("nlopt_create");
  return real(algorithm, n);
}

void nlopt_destroy(nlopt_opt opt) {
  static auto* const real = omni::ondemand::nlopt().function<decltype(nlopt_destroy)>("nlopt_destroy");
  real(opt);
}

nlopt_result nlopt_optimize(nlopt_opt opt, double* x, double* opt_f) {
  static auto* const real = omni::ondemand::nlopt().function<decltype(nlopt_optimize)>("nlopt_optimize");
  return real(opt, x, opt_f);
}

nlopt_result nlopt_set_min_objective(nlopt_opt opt, nlopt_func f, void* f_data) {
  static auto* const real =
      omni::ondemand::nlopt().function<decltype(nlopt_set_min_objective)>("nlopt_set_min_objective");
  return real(opt, f, f_data);
}

nlopt_result nlopt_set_lower_bounds(nlopt_opt opt, const double* lb) {
  static auto* const real =
      omni::ondemand::nlopt().function<decltype(nlopt_set_lower_bounds)>("nlopt_set_lower_bounds");
  return real(opt, lb);
}

nlopt_result nlopt_set_upper_bounds(nlopt_opt opt, const double* ub) {
  static auto* const real =
      omni::ondemand::nlopt().function<decltype(nlopt_set_upper_bounds)>("nlopt_set_upper_bounds");
  return real(opt, ub);
}

nlopt_result nlopt_set_stopval(nlopt_opt opt, double stopval) {
  static auto* const real = omni::ondemand::nlopt().function<decltype(nlopt_set_stopval)>("nlopt_set_stopval");
  return real(opt, stopval);
}

nlopt_result nlopt_set_ftol_rel(nlopt_opt opt, double tol) {
  static auto* const real = omni::ondemand::nlopt().function<decltype(nlopt_set_ftol_rel)>("nlopt_set_ftol_rel");
  return real(opt, tol);
}

nlopt_result nlopt_set_xtol_rel(nlopt_opt opt, double tol) {
  static auto* const real = omni::ondemand::nlopt().function<decltype(nlopt_set_xtol_rel)>("nlopt_set_xtol_rel");
  return real(opt, tol);
}

nlopt_result nlopt_set_maxeval(nlopt_opt opt, int maxeval) {
  static auto* const real = omni::ondemand::nlopt().function<decltype(nlopt_set_maxeval)>("nlopt_set_maxeval");
  return real(opt, maxeval);
}

nlopt_result nlopt_set_initial_step(nlopt_opt opt, const double* dx) {
  static auto* const real =
      omni::ondemand::nlopt().function<decltype(nlopt_set_initial_step)>("nlopt_set_initial_step");
  return real(opt, dx);
}

}  // extern "C"
