#pragma once
// RAII owners for the GSL C handles used by the dynamics stages, and a scoped
// switch that turns GSL's abort-on-error handler into exceptions.
#include <gsl/gsl_errno.h>
#include <gsl/gsl_rng.h>

#include <memory>

namespace tidalfrag::dynamics {

struct GslRngDeleter {
  void operator()(gsl_rng* r) const { gsl_rng_free(r); }
};
using GslRng = std::unique_ptr<gsl_rng, GslRngDeleter>;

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
