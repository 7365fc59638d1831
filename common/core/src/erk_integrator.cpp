#include "dobcsim/sim/erk_integrator.h"

#include <arkode/arkode.h>
#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>

namespace dobcsim::sim {
namespace {
struct ContextDeleter { void operator()(SUNContext c) const { SUNContext_Free(&c); } };
struct VectorDeleter { void operator()(N_Vector v) const { N_VDestroy(v); } };
struct ErkDeleter { void operator()(void* mem) const { ERKStepFree(&mem); } };

std::string flag_name(int flag) {
  char* name = ERKStepGetReturnFlagName(flag);
  std::string out = name != nullptr ? name : std::to_string(flag);
  std::free(name);
  return out;
}
}  // namespace

struct ErkIntegrator::Impl {
  Eigen::Index n;
  Rhs rhs;
  std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter> ctx;
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> y;
  std::unique_ptr<void, ErkDeleter> mem;
  std::exception_ptr rhs_error;
  std::string last_message;
  double t = 0.0;
  long evaluations = 0;

  static int rhs_callback(realtype t, N_Vector z, N_Vector zdot, void* user) noexcept {
    auto* self = static_cast<Impl*>(user);
    try {
      const Eigen::Map<const Eigen::VectorXd> zin(N_VGetArrayPointer(z), self->n);
      Eigen::Map<Eigen::VectorXd> zout(N_VGetArrayPointer(zdot), self->n);
      self->rhs(t, zin, zout);
      ++self->evaluations;
      if (!zout.allFinite()) throw std::runtime_error("the right-hand side is not finite at t = " + std::to_string(t));
      return 0;
    } catch (...) {
      self->rhs_error = std::current_exception();
      return -1;  // unrecoverable: ARKODE stops and advance_to() rethrows
    }
  }

  static void error_callback(int, const char* module, const char* function, char* msg, void* user) noexcept {
    auto* self = static_cast<Impl*>(user);
    try {
      self->last_message = std::string(module) + "::" + function + ": " + msg;
    } catch (...) {
    }
  }

  void check(int flag, const char* what) const {
    if (flag < 0) {
      throw std::runtime_error(std::string("ARKODE ") + what + " failed: " + flag_name(flag) +
                               (last_message.empty() ? "" : " (" + last_message + ")"));
    }
  }
};

ErkIntegrator::ErkIntegrator(Eigen::Index dimension, Rhs rhs, IntegratorOptions options) : impl_(std::make_unique<Impl>()) {
  if (dimension <= 0) throw std::invalid_argument("ARKODE: dimension must be positive");
  if (options.method != IntegrationMethod::Dopri5) throw std::invalid_argument("ARKODE ERKStep: the method must be dopri5");
  if (!(options.rtol > 0.0) || !(options.atol > 0.0)) throw std::invalid_argument("ARKODE: tolerances must be > 0");
  auto& im = *impl_;
  im.n = dimension;
  im.rhs = std::move(rhs);
  SUNContext raw_ctx = nullptr;
  if (SUNContext_Create(nullptr, &raw_ctx) != 0) throw std::runtime_error("SUNContext_Create failed");
  im.ctx.reset(raw_ctx);
  im.y.reset(N_VNew_Serial(static_cast<sunindextype>(dimension), im.ctx.get()));
  if (!im.y) throw std::runtime_error("N_VNew_Serial failed");
  N_VConst(0.0, im.y.get());
  im.mem.reset(ERKStepCreate(&Impl::rhs_callback, 0.0, im.y.get(), im.ctx.get()));
  if (!im.mem) throw std::runtime_error("ERKStepCreate failed");
  void* mem = im.mem.get();
  im.check(ERKStepSetErrHandlerFn(mem, &Impl::error_callback, &im), "SetErrHandlerFn");
  im.check(ERKStepSetUserData(mem, &im), "SetUserData");
  im.check(ERKStepSetTableNum(mem, ARKODE_DORMAND_PRINCE_7_4_5), "SetTableNum");
  im.check(ERKStepSStolerances(mem, options.rtol, options.atol), "SStolerances");
  im.check(ERKStepSetMaxNumSteps(mem, options.max_steps), "SetMaxNumSteps");
}

ErkIntegrator::~ErkIntegrator() {
  if (impl_) {  // the stepper before the vector and the context it refers to
    impl_->mem.reset();
    impl_->y.reset();
    impl_->ctx.reset();
  }
}

Eigen::Index ErkIntegrator::dimension() const { return impl_->n; }
double ErkIntegrator::time() const { return impl_->t; }
long ErkIntegrator::rhs_evaluations() const { return impl_->evaluations; }

void ErkIntegrator::reset(double t0, const Eigen::Ref<const Eigen::VectorXd>& z0) {
  auto& im = *impl_;
  if (z0.size() != im.n) throw std::invalid_argument("ARKODE reset: state has the wrong size");
  if (!z0.allFinite()) throw std::runtime_error("ARKODE reset: initial state is not finite");
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(im.y.get()), im.n) = z0;
  im.check(ERKStepReset(im.mem.get(), t0, im.y.get()), "Reset");
  im.t = t0;
}

Eigen::Map<const Eigen::VectorXd> ErkIntegrator::advance_to(double t1) {
  auto& im = *impl_;
  if (!(t1 > im.t)) throw std::invalid_argument("ARKODE advance_to: t1 must be after the current time");
  im.rhs_error = nullptr;
  im.last_message.clear();
  im.check(ERKStepSetStopTime(im.mem.get(), t1), "SetStopTime");
  realtype reached = im.t;
  const int flag = ERKStepEvolve(im.mem.get(), t1, im.y.get(), &reached, ARK_NORMAL);
  if (im.rhs_error) std::rethrow_exception(im.rhs_error);
  im.check(flag, "integration");
  im.t = reached;
  return Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(im.y.get()), im.n);
}

}  // namespace dobcsim::sim
