#pragma once
// RAII owners for the GSL C handles used by the dynamics stages, and a scoped
// switch that turns GSL's abort-on-error handler into exceptions.
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <memory>

namespace tidalfrag::dynamics {

// One owner for any GSL object: GslHandle<gsl_rng, gsl_rng_free> frees with its
// library's own function.
template <class T, void (*Free)(T*)>
struct GslFree {
  void operator()(T* p) const {
    if (p) Free(p);
  }
};
template <class T, void (*Free)(T*)>
using GslHandle = std::unique_ptr<T, GslFree<T, Free>>;

using GslRng = GslHandle<gsl_rng, gsl_rng_free>;
using GslIntegrationWorkspace = GslHandle<gsl_integration_workspace, gsl_integration_workspace_free>;
using GslOdeDriver = GslHandle<gsl_odeiv2_driver, gsl_odeiv2_driver_free>;
using GslDiscreteTable = GslHandle<gsl_ran_discrete_t, gsl_ran_discrete_free>;

// A reproducible generator (mt19937) seeded from the scene; `stream` separates
// independent draws (one per ISO) so results do not depend on the thread count.
GslRng make_rng(unsigned long seed, unsigned long stream = 0);

// While alive, GSL errors return status codes instead of calling abort(); the
// callers turn non-success codes into exceptions with context.
class GslErrorsAsStatus {
 public:
  GslErrorsAsStatus() : previous_(gsl_set_error_handler_off()) {}
  ~GslErrorsAsStatus() { gsl_set_error_handler(previous_); }
  GslErrorsAsStatus(const GslErrorsAsStatus&) = delete;
  GslErrorsAsStatus& operator=(const GslErrorsAsStatus&) = delete;

 private:
  gsl_error_handler_t* previous_;
};

}  // namespace tidalfrag::dynamics
