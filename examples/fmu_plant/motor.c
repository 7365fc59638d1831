/* A DC motor as an FMI 2.0 Model Exchange FMU, for examples/fmu_plant (docs/fmi.md): the plant of
 * examples/dc_motor without friction, exported the way a Modelica or Simulink tool would, for dobcsim to run DOBC on.
 *
 *   θ̇ = ω,   ω̇ = −(b/J) ω + (K_t/J) u        J = 0.01 kg m², b = 0.1 N m s, K_t = 0.05 N m/A (parameters)
 *   states θ [rad], ω [rad/s]; input u [A] (dobcsim drives it with u + d); θ(0) = 0.5 rad, ω(0) = 0
 *
 * The FMI 2.0 declarations below are written from the standard's text (FMI 2.0.4, sections 2.1 and 3.2); this file
 * includes no header of dobcsim's or anyone's FMI headers. Only Model Exchange is offered (modelDescription.xml). */
#include <stdlib.h>
#include <string.h>

typedef void* fmi2Component;
typedef void* fmi2ComponentEnvironment;
typedef void* fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char* fmi2String;
typedef char fmi2Byte;
#define fmi2True 1
#define fmi2False 0
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
typedef void* (*fmi2CallbackAllocateMemory)(size_t, size_t);
typedef void (*fmi2CallbackFreeMemory)(void*);
typedef void (*fmi2StepFinished)(fmi2ComponentEnvironment, fmi2Status);
typedef struct {
  const fmi2CallbackLogger logger;
  const fmi2CallbackAllocateMemory allocateMemory;
  const fmi2CallbackFreeMemory freeMemory;
  const fmi2StepFinished stepFinished;
  const fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;
typedef struct {
  fmi2Boolean newDiscreteStatesNeeded;
  fmi2Boolean terminateSimulation;
  fmi2Boolean nominalsOfContinuousStatesChanged;
  fmi2Boolean valuesOfContinuousStatesChanged;
  fmi2Boolean nextEventTimeDefined;
  fmi2Real nextEventTime;
} fmi2EventInfo;

#define EXPORT __attribute__((visibility("default")))
#define GUID "{6f1c2b9e-2d4a-4f0e-9a51-0d5c3e7b8a21}"

/* Value references (modelDescription.xml): 0 time, 1 θ, 2 der(θ), 3 ω, 4 der(ω), 5 u, 6 J, 7 b, 8 K_t. */
enum { VR_TIME, VR_THETA, VR_DTHETA, VR_OMEGA, VR_DOMEGA, VR_U, VR_J, VR_B, VR_KT, VR_COUNT };

typedef struct {
  double v[VR_COUNT];
  fmi2CallbackFunctions cb;
  char* name;
} Motor;

static void derivatives(Motor* m) {
  m->v[VR_DTHETA] = m->v[VR_OMEGA];
  m->v[VR_DOMEGA] = -(m->v[VR_B] / m->v[VR_J]) * m->v[VR_OMEGA] + (m->v[VR_KT] / m->v[VR_J]) * m->v[VR_U];
}

static fmi2Status fail(Motor* m, const char* message) {
  if (m != NULL && m->cb.logger != NULL) m->cb.logger(m->cb.componentEnvironment, m->name, fmi2Error, "logStatusError", "%s", message);
  return fmi2Error;
}

EXPORT const char* fmi2GetTypesPlatform(void) { return "default"; }
EXPORT const char* fmi2GetVersion(void) { return "2.0"; }

EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String location,
                                     const fmi2CallbackFunctions* functions, fmi2Boolean visible, fmi2Boolean logging) {
  (void)location;
  (void)visible;
  (void)logging;
  if (functions == NULL || type != fmi2ModelExchange || guid == NULL || strcmp(guid, GUID) != 0) return NULL;
  Motor* m = calloc(1, sizeof(Motor));
  if (m == NULL) return NULL;
  memcpy((void*)&m->cb, functions, sizeof(fmi2CallbackFunctions));
  m->name = strdup(name != NULL ? name : "motor");
  m->v[VR_THETA] = 0.5;
  m->v[VR_J] = 0.01;
  m->v[VR_B] = 0.1;
  m->v[VR_KT] = 0.05;
  derivatives(m);
  return m;
}

EXPORT void fmi2FreeInstance(fmi2Component c) {
  Motor* m = c;
  if (m == NULL) return;
  free(m->name);
  free(m);
}

EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String categories[]) {
  (void)c; (void)on; (void)n; (void)categories;
  return fmi2OK;
}
EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tol_defined, fmi2Real tol, fmi2Real start,
                                      fmi2Boolean stop_defined, fmi2Real stop) {
  (void)tol_defined; (void)tol; (void)stop_defined; (void)stop;
  ((Motor*)c)->v[VR_TIME] = start;
  return fmi2OK;
}
EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
  Motor* m = c;
  if (!(m->v[VR_J] > 0)) return fail(m, "J must be positive");
  derivatives(m);
  return fmi2OK;
}
EXPORT fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2Reset(fmi2Component c) { (void)c; return fmi2OK; }

EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
  Motor* m = c;
  derivatives(m);
  for (size_t i = 0; i < n; ++i) {
    if (vr[i] >= VR_COUNT) return fail(m, "unknown value reference");
    value[i] = m->v[vr[i]];
  }
  return fmi2OK;
}
EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
  Motor* m = c;
  for (size_t i = 0; i < n; ++i) {
    if (vr[i] >= VR_COUNT || vr[i] == VR_DTHETA || vr[i] == VR_DOMEGA || vr[i] == VR_TIME) return fail(m, "not settable");
    m->v[vr[i]] = value[i];
  }
  return fmi2OK;
}
EXPORT fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer value[]) {
  (void)vr; (void)value;
  return n == 0 ? fmi2OK : fail(c, "no Integer variables");
}
EXPORT fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer value[]) {
  (void)vr; (void)value;
  return n == 0 ? fmi2OK : fail(c, "no Integer variables");
}
EXPORT fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean value[]) {
  (void)vr; (void)value;
  return n == 0 ? fmi2OK : fail(c, "no Boolean variables");
}
EXPORT fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean value[]) {
  (void)vr; (void)value;
  return n == 0 ? fmi2OK : fail(c, "no Boolean variables");
}
EXPORT fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String value[]) {
  (void)vr; (void)value;
  return n == 0 ? fmi2OK : fail(c, "no String variables");
}
EXPORT fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String value[]) {
  (void)vr; (void)value;
  return n == 0 ? fmi2OK : fail(c, "no String variables");
}

/* Model Exchange (FMI 2.0, section 3.2): no events; the continuous states are [θ, ω]. */
EXPORT fmi2Status fmi2EnterEventMode(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo* info) {
  (void)c;
  memset(info, 0, sizeof *info);
  return fmi2OK;
}
EXPORT fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean no_set_prior, fmi2Boolean* enter_event_mode,
                                              fmi2Boolean* terminate) {
  (void)c; (void)no_set_prior;
  *enter_event_mode = fmi2False;
  *terminate = fmi2False;
  return fmi2OK;
}
EXPORT fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time) {
  ((Motor*)c)->v[VR_TIME] = time;
  return fmi2OK;
}
EXPORT fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
  Motor* m = c;
  if (nx != 2) return fail(m, "2 continuous states");
  m->v[VR_THETA] = x[0];
  m->v[VR_OMEGA] = x[1];
  return fmi2OK;
}
EXPORT fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
  Motor* m = c;
  if (nx != 2) return fail(m, "2 continuous states");
  x[0] = m->v[VR_THETA];
  x[1] = m->v[VR_OMEGA];
  return fmi2OK;
}
EXPORT fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real dx[], size_t nx) {
  Motor* m = c;
  if (nx != 2) return fail(m, "2 continuous states");
  derivatives(m);
  dx[0] = m->v[VR_DTHETA];
  dx[1] = m->v[VR_DOMEGA];
  return fmi2OK;
}
EXPORT fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real indicators[], size_t ni) {
  (void)indicators;
  return ni == 0 ? fmi2OK : fail(c, "no event indicators");
}
EXPORT fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real nominals[], size_t nx) {
  (void)c;
  for (size_t i = 0; i < nx; ++i) nominals[i] = 1.0;
  return fmi2OK;
}
