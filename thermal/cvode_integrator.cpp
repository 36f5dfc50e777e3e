#include "thermal/cvode_integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <numeric>
#include <sstream>

#include "core/constants.hpp"

namespace tidalfrag::thermal {

namespace {
// CVodeGetReturnFlagName returns a malloc'd string that the caller frees (LeakSanitizer).
std::string return_flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string s = name ? name : "unknown flag";
  std::free(name);
  return s;
}
}  // namespace

struct CvodeIntegrator::Handles {
  SUNContext context = nullptr;
  N_Vector y = nullptr;
  N_Vector atol = nullptr;
  SUNMatrix jacobian = nullptr;
  SUNLinearSolver linear_solver = nullptr;
  void* cvode = nullptr;
  OdeSystem* system = nullptr;
  std::exception_ptr pending;    // exception thrown inside a callback
  std::string last_message;      // from CVODE's error handler
  std::size_t n = 0;

  ~Handles() {
    if (cvode) CVodeFree(&cvode);
    if (linear_solver) SUNLinSolFree(linear_solver);
    if (jacobian) SUNMatDestroy(jacobian);
    if (atol) N_VDestroy(atol);
    if (y) N_VDestroy(y);
    if (context) SUNContext_Free(&context);
  }
};

namespace {

class BandSink final : public JacobianSink {
 public:
  explicit BandSink(SUNMatrix J) : J_(J) {}
  void set(std::size_t row, std::size_t col, double value) override {
    SM_ELEMENT_B(J_, static_cast<sunindextype>(row), static_cast<sunindextype>(col)) = value;
  }

 private:
  SUNMatrix J_;
};

class DenseSink final : public JacobianSink {
 public:
  explicit DenseSink(SUNMatrix J) : J_(J) {}
  void set(std::size_t row, std::size_t col, double value) override {
    SM_ELEMENT_D(J_, static_cast<sunindextype>(row), static_cast<sunindextype>(col)) = value;
  }
  bool dense() const override { return true; }

 private:
  SUNMatrix J_;
};

}  // namespace

// Exception barrier: nothing may unwind through CVODE's C frames. Each callback
// parks a thrown exception in Handles::pending and reports an unrecoverable
// failure (-1); advance() rethrows it. A non-finite derivative or an UnphysicalTrialState
// is a recoverable failure (+1), so CVODE retries with a smaller step instead of
// propagating NaN or giving up on one bad Newton iterate.
static int rhs_callback(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto* h = static_cast<CvodeIntegrator::Handles*>(user);
  try {
    h->system->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    const double* d = N_VGetArrayPointer(ydot);
    for (std::size_t i = 0; i < h->n; ++i)
      if (!std::isfinite(d[i])) return 1;  // recoverable: CVODE retries with a smaller step
    return 0;
  } catch (const UnphysicalTrialState&) {
    return 1;  // recoverable: a smaller step keeps the Newton iterate physical
  } catch (...) {
    h->pending = std::current_exception();
    return -1;
  }
}

static int jacobian_callback(sunrealtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix J, void* user,
                             N_Vector, N_Vector, N_Vector) {
  auto* h = static_cast<CvodeIntegrator::Handles*>(user);
  try {
    SUNMatZero(J);
    if (SUNMatGetID(J) == SUNMATRIX_DENSE) {
      DenseSink sink(J);
      h->system->jacobian(t, N_VGetArrayPointer(y), sink);
    } else {
      BandSink sink(J);
      h->system->jacobian(t, N_VGetArrayPointer(y), sink);
    }
    return 0;
  } catch (...) {
    h->pending = std::current_exception();
    return -1;
  }
}

static int root_callback(sunrealtype t, N_Vector y, sunrealtype* g, void* user) {
  auto* h = static_cast<CvodeIntegrator::Handles*>(user);
  try {
    h->system->roots(t, N_VGetArrayPointer(y), g);
    return 0;
  } catch (...) {
    h->pending = std::current_exception();
    return -1;
  }
}

static void error_handler(int /*code*/, const char* module, const char* function, char* msg,
                          void* user) {
  auto* h = static_cast<CvodeIntegrator::Handles*>(user);
  h->last_message = std::string(module ? module : "") + "::" + (function ? function : "") + ": " +
                    (msg ? msg : "");
}

CvodeIntegrator::CvodeIntegrator(OdeSystem& system, double t0, const std::vector<double>& y0,
                                 const SolverSettings& settings)
    : system_(system), h_(std::make_unique<Handles>()), y_(y0), t_(t0), t_stop_set_(NAN),
      max_steps_(settings.max_steps) {
  const std::size_t n = system.size();
  if (y0.size() != n || settings.atol.size() != n)
    throw std::invalid_argument("CvodeIntegrator: initial state and atol must have the system size");
  if (!(settings.rtol > 0.0) || settings.rtol >= 1.0)
    throw std::invalid_argument("CvodeIntegrator: rtol must be in (0, 1)");
  for (double a : settings.atol)
    if (!(a > 0.0)) throw std::invalid_argument("CvodeIntegrator: atol must be positive");
  h_->system = &system;
  h_->n = n;
  const auto N = static_cast<sunindextype>(n);
  check("SUNContext_Create", SUNContext_Create(nullptr, &h_->context));
  h_->y = N_VNew_Serial(N, h_->context);
  h_->atol = N_VNew_Serial(N, h_->context);
  if (!h_->y || !h_->atol) fail("N_VNew_Serial", CV_MEM_FAIL);
  std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(h_->y));
  std::copy(settings.atol.begin(), settings.atol.end(), N_VGetArrayPointer(h_->atol));
  h_->cvode = CVodeCreate(CV_BDF, h_->context);
  if (!h_->cvode) fail("CVodeCreate", CV_MEM_FAIL);
  check("CVodeSetErrHandlerFn", CVodeSetErrHandlerFn(h_->cvode, error_handler, h_.get()));
  check("CVodeInit", CVodeInit(h_->cvode, rhs_callback, t0, h_->y));
  check("CVodeSetUserData", CVodeSetUserData(h_->cvode, h_.get()));
  check("CVodeSVtolerances", CVodeSVtolerances(h_->cvode, settings.rtol, h_->atol));
  if (system.dense_jacobian()) {
    h_->jacobian = SUNDenseMatrix(N, N, h_->context);
    if (!h_->jacobian) fail("SUNDenseMatrix", CV_MEM_FAIL);
    h_->linear_solver = SUNLinSol_Dense(h_->y, h_->jacobian, h_->context);
    if (!h_->linear_solver) fail("SUNLinSol_Dense", CV_MEM_FAIL);
  } else {
    h_->jacobian = SUNBandMatrix(N, static_cast<sunindextype>(system.upper_bandwidth()),
                                 static_cast<sunindextype>(system.lower_bandwidth()), h_->context);
    if (!h_->jacobian) fail("SUNBandMatrix", CV_MEM_FAIL);
    h_->linear_solver = SUNLinSol_Band(h_->y, h_->jacobian, h_->context);
    if (!h_->linear_solver) fail("SUNLinSol_Band", CV_MEM_FAIL);
  }
  check("CVodeSetLinearSolver", CVodeSetLinearSolver(h_->cvode, h_->linear_solver, h_->jacobian));
  check("CVodeSetJacFn", CVodeSetJacFn(h_->cvode, jacobian_callback));
  check("CVodeSetMaxOrd", CVodeSetMaxOrd(h_->cvode, settings.max_order));
  check("CVodeSetMaxNumSteps", CVodeSetMaxNumSteps(h_->cvode, 100000));
  const std::size_t nroots = system.root_count();
  roots_found_.assign(nroots, 0);
  if (nroots > 0) {
    check("CVodeRootInit", CVodeRootInit(h_->cvode, static_cast<int>(nroots), root_callback));
    std::vector<int> dirs = system.root_directions();
    if (!dirs.empty()) {
      if (dirs.size() != nroots) throw std::invalid_argument("CvodeIntegrator: root_directions size");
      check("CVodeSetRootDirection", CVodeSetRootDirection(h_->cvode, dirs.data()));
    }
    check("CVodeSetNoInactiveRootWarn", CVodeSetNoInactiveRootWarn(h_->cvode));
  }
}

CvodeIntegrator::~CvodeIntegrator() = default;

void CvodeIntegrator::check(const char* where, int flag) {
  if (flag < 0) fail(where, flag);
}

void CvodeIntegrator::fail(const char* where, int flag) {
  std::ostringstream m;
  double t = t_;
  if (h_->cvode) {
    sunrealtype tc = t_;
    if (CVodeGetCurrentTime(h_->cvode, &tc) == CV_SUCCESS) t = tc;
  }
  m << "thermal solver: " << where << " failed at t = " << t << " s (" << t / constants::day
    << " d) with " << return_flag_name(flag) << " (" << flag << ")";
  if (!h_->last_message.empty()) m << "; CVODE says: " << h_->last_message;
  if (h_->cvode && h_->y) {
    N_Vector ele = N_VClone(h_->y), ewt = N_VClone(h_->y);
    if (ele && ewt && CVodeGetEstLocalErrors(h_->cvode, ele) == CV_SUCCESS &&
        CVodeGetErrWeights(h_->cvode, ewt) == CV_SUCCESS) {
      const double* e = N_VGetArrayPointer(ele);
      const double* w = N_VGetArrayPointer(ewt);
      std::vector<std::size_t> idx(h_->n);
      std::iota(idx.begin(), idx.end(), 0);
      const std::size_t k = std::min<std::size_t>(3, h_->n);
      std::partial_sort(idx.begin(), idx.begin() + k, idx.end(), [&](std::size_t a, std::size_t b) {
        return std::abs(e[a] * w[a]) > std::abs(e[b] * w[b]);
      });
      m << "; largest weighted local errors:";
      for (std::size_t j = 0; j < k; ++j)
        m << (j ? "," : "") << " " << system_.component_name(idx[j]) << " = "
          << std::abs(e[idx[j]] * w[idx[j]]);
    }
    if (ele) N_VDestroy(ele);
    if (ewt) N_VDestroy(ewt);
  }
  m << ". Try a looser rtol/atol, a coarser first_cell, or check the scene's orbit and material.";
  throw SolverError(m.str(), t, flag);
}

CvodeIntegrator::Event CvodeIntegrator::advance(double t_stop) {
  const auto start = std::chrono::steady_clock::now();
  if (t_stop != t_stop_set_) {
    check("CVodeSetStopTime", CVodeSetStopTime(h_->cvode, t_stop));
    t_stop_set_ = t_stop;
  }
  long steps = 0;
  CVodeGetNumSteps(h_->cvode, &steps);
  if (steps >= max_steps_) {
    h_->last_message = "more than " + std::to_string(max_steps_) +
                       " steps (raise thermal.solver.max_steps if the run really needs them, or shorten the span)";
    fail("CVode", CV_TOO_MUCH_WORK);
  }
  sunrealtype t = t_;
  const int flag = CVode(h_->cvode, t_stop, h_->y, &t, CV_ONE_STEP);
  wall_time_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (h_->pending) {
    std::exception_ptr e = h_->pending;
    h_->pending = nullptr;
    std::rethrow_exception(e);
  }
  if (flag < 0) fail("CVode", flag);
  t_ = t;
  const double* y = N_VGetArrayPointer(h_->y);
  std::copy(y, y + h_->n, y_.begin());
  if (flag == CV_ROOT_RETURN) {
    check("CVodeGetRootInfo", CVodeGetRootInfo(h_->cvode, roots_found_.data()));
    return Event::root;
  }
  if (flag == CV_TSTOP_RETURN) return Event::stop;
  return Event::step;
}

void CvodeIntegrator::interpolate(double t, double* y_out) const { dky(t, 0, y_out); }

void CvodeIntegrator::interpolate_derivative(double t, double* dydt_out) const { dky(t, 1, dydt_out); }

void CvodeIntegrator::dky(double t, int k, double* y_out) const {
  N_Vector out = N_VClone(h_->y);
  const int flag = CVodeGetDky(h_->cvode, t, k, out);
  if (flag < 0) {
    N_VDestroy(out);
    std::ostringstream m;
    m << "thermal solver: cannot interpolate at t = " << t << " s (" << return_flag_name(flag)
      << "); output times must lie inside the last step";
    throw SolverError(m.str(), t, flag);
  }
  const double* d = N_VGetArrayPointer(out);
  std::copy(d, d + h_->n, y_out);
  N_VDestroy(out);
}

SolverStatistics CvodeIntegrator::statistics() const {
  SolverStatistics s;
  CVodeGetNumSteps(h_->cvode, &s.steps);
  CVodeGetNumRhsEvals(h_->cvode, &s.rhs_evaluations);
  CVodeGetNumJacEvals(h_->cvode, &s.jacobian_evaluations);
  CVodeGetNumNonlinSolvIters(h_->cvode, &s.nonlinear_iterations);
  CVodeGetNumErrTestFails(h_->cvode, &s.error_test_failures);
  CVodeGetNumNonlinSolvConvFails(h_->cvode, &s.convergence_failures);
  CVodeGetNumGEvals(h_->cvode, &s.root_evaluations);
  s.wall_time = wall_time_;
  return s;
}

}  // namespace tidalfrag::thermal
