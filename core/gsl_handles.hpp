#pragma once
// RAII owners for GSL's C handles, and a scoped switch that turns GSL's abort-on-error
// handler off so a library error comes back as a status code (or NaN) that the caller
// turns into an exception with context, instead of killing the run. Header-only: a
// module that includes it links GSL itself (core does not).
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <memory>

namespace tidalfrag {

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

// While alive, GSL errors return status codes instead of calling abort(); every stage
// that calls GSL holds one for its run() (the handler is process-wide: set it before
// threads start).
class GslErrorsAsStatus {
 public:
  GslErrorsAsStatus() : previous_(gsl_set_error_handler_off()) {}
  ~GslErrorsAsStatus() { gsl_set_error_handler(previous_); }
  GslErrorsAsStatus(const GslErrorsAsStatus&) = delete;
  GslErrorsAsStatus& operator=(const GslErrorsAsStatus&) = delete;

 private:
  gsl_error_handler_t* previous_;
};

}  // namespace tidalfrag
