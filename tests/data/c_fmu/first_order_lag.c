/*
 * A minimal FMI 2.0 co-simulation FMU, independent of corrugation-fmu, for the host tests
 * (fmu/tests/host.rs): a first-order lag dx/dt = (u - x)/T.
 *
 * Each fmi2DoStep(t, h) advances x by one update with the input u held: explicit Euler
 * x += h (u - x)/T (method 1) or the exact exponential x = u + (x - u) exp(-h/T) (method 2).
 * For a constant u the results have closed forms: x_n = u + (x0 - u)(1 - h/T)^n and
 * x(t) = u + (x0 - u) exp(-t/T).
 *
 * The FMI 2.0 types are written out here (no headers needed), following section 2.1 of the
 * FMI 2.0 standard (fmi2TypesPlatform.h, fmi2FunctionTypes.h). The logger is called in the
 * ways a host meets in practice: "%s" with one string, a single integer conversion
 * ("%u"), a floating-point conversion ("%g", which our host logs unexpanded), and a plain
 * message without conversions.
 *
 * Build: gcc -shared -fPIC -O2 -o FirstOrderLag.so first_order_lag.c -lm
 * -DOMIT_FMI2DOSTEP leaves fmi2DoStep out (to test the host's missing-symbol error).
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char *fmi2String;
typedef char fmi2Byte;
#define fmi2True 1
#define fmi2False 0

typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef enum {
    fmi2DoStepStatus,
    fmi2PendingStatus,
    fmi2LastSuccessfulTime,
    fmi2Terminated
} fmi2StatusKind;

typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String,
                                   fmi2String, ...);
typedef void *(*fmi2CallbackAllocateMemory)(size_t, size_t);
typedef void (*fmi2CallbackFreeMemory)(void *);
typedef void (*fmi2StepFinished)(fmi2ComponentEnvironment, fmi2Status);

typedef struct {
    fmi2CallbackLogger logger;
    fmi2CallbackAllocateMemory allocateMemory;
    fmi2CallbackFreeMemory freeMemory;
    fmi2StepFinished stepFinished;
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

#define EXPORT __attribute__((visibility("default")))
#define GUID "{6c1f1f52-3a8e-4e0b-9d57-first-order-lag}"

enum { VR_T, VR_X0, VR_U, VR_X, VR_STEPS, VR_CLAMP, VR_LABEL, VR_METHOD, N_VR };
enum { INSTANTIATED, INITIALIZATION, STEPPING, TERMINATED };

typedef struct {
    fmi2CallbackFunctions cb;
    char name[128];
    int logging;
    int state;
    double T, x0, u, x, time;
    int steps, clamp, method;
    char label[256];
} Lag;

static void defaults(Lag *m) {
    m->T = 0.5;
    m->x0 = 0.0;
    m->u = 0.0;
    m->x = 0.0;
    m->time = 0.0;
    m->steps = 0;
    m->clamp = 0;
    m->method = 1;
    strcpy(m->label, "lag");
    m->state = INSTANTIATED;
}

static fmi2Status fail(Lag *m, const char *what) {
    m->cb.logger(m->cb.componentEnvironment, m->name, fmi2Error, "logStatusError", "%s", what);
    return fmi2Error;
}

static fmi2Status bad_vr(Lag *m, fmi2ValueReference vr) {
    m->cb.logger(m->cb.componentEnvironment, m->name, fmi2Error, "logStatusError",
                 "unknown value reference %u", vr);
    return fmi2Error;
}

static int fixed_locked(Lag *m) { return m->state == STEPPING || m->state == TERMINATED; }

EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
EXPORT const char *fmi2GetVersion(void) { return "2.0"; }

EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n,
                                      const fmi2String categories[]) {
    (void)n;
    (void)categories;
    ((Lag *)c)->logging = on;
    return fmi2OK;
}

EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid,
                                     fmi2String resources, const fmi2CallbackFunctions *cb,
                                     fmi2Boolean visible, fmi2Boolean loggingOn) {
    (void)resources;
    (void)visible;
    if (!cb || !cb->logger || !cb->allocateMemory || !cb->freeMemory) return NULL;
    if (type != fmi2CoSimulation) {
        cb->logger(cb->componentEnvironment, name, fmi2Error, "logStatusError", "%s",
                   "FirstOrderLag is a co-simulation FMU only");
        return NULL;
    }
    if (!guid || strcmp(guid, GUID) != 0) {
        char text[256];
        snprintf(text, sizeof text, "wrong GUID %s (expected %s)", guid ? guid : "(null)", GUID);
        cb->logger(cb->componentEnvironment, name, fmi2Error, "logStatusError", "%s", text);
        return NULL;
    }
    Lag *m = (Lag *)cb->allocateMemory(1, sizeof(Lag));
    if (!m) return NULL;
    m->cb = *cb;
    snprintf(m->name, sizeof m->name, "%s", name ? name : "");
    m->logging = loggingOn;
    defaults(m);
    if (m->logging)
        m->cb.logger(m->cb.componentEnvironment, m->name, fmi2OK, "logEvents",
                     "instantiated (plain message, no conversions)");
    return m;
}

EXPORT void fmi2FreeInstance(fmi2Component c) {
    Lag *m = (Lag *)c;
    if (m) m->cb.freeMemory(m);
}

EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined,
                                      fmi2Real tolerance, fmi2Real startTime,
                                      fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    (void)toleranceDefined;
    (void)tolerance;
    (void)stopTimeDefined;
    (void)stopTime;
    ((Lag *)c)->time = startTime;
    return fmi2OK;
}

EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    ((Lag *)c)->state = INITIALIZATION;
    return fmi2OK;
}

EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Lag *m = (Lag *)c;
    if (!(m->T > 0.0)) {
        /* a floating-point conversion: a non-variadic host logger shows it unexpanded */
        m->cb.logger(m->cb.componentEnvironment, m->name, fmi2Error, "logStatusError",
                     "time constant T = %g must be > 0", m->T);
        return fmi2Error;
    }
    m->x = m->x0;
    m->steps = 0;
    m->state = STEPPING;
    return fmi2OK;
}

EXPORT fmi2Status fmi2Terminate(fmi2Component c) {
    Lag *m = (Lag *)c;
    m->state = TERMINATED;
    if (m->logging)
        m->cb.logger(m->cb.componentEnvironment, m->name, fmi2OK, "logEvents", "%s",
                     "terminated");
    return fmi2OK;
}

EXPORT fmi2Status fmi2Reset(fmi2Component c) {
    defaults((Lag *)c);
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                              fmi2Real value[]) {
    Lag *m = (Lag *)c;
    for (size_t i = 0; i < n; i++) {
        switch (vr[i]) {
        case VR_T: value[i] = m->T; break;
        case VR_X0: value[i] = m->x0; break;
        case VR_U: value[i] = m->u; break;
        case VR_X: value[i] = m->state == STEPPING || m->state == TERMINATED ? m->x : m->x0; break;
        default: return bad_vr(m, vr[i]);
        }
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                 fmi2Integer value[]) {
    Lag *m = (Lag *)c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == VR_STEPS) value[i] = m->steps;
        else if (vr[i] == VR_METHOD) value[i] = m->method;
        else return bad_vr(m, vr[i]);
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                 fmi2Boolean value[]) {
    Lag *m = (Lag *)c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == VR_CLAMP) value[i] = m->clamp ? fmi2True : fmi2False;
        else return bad_vr(m, vr[i]);
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                fmi2String value[]) {
    Lag *m = (Lag *)c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == VR_LABEL) value[i] = m->label;
        else return bad_vr(m, vr[i]);
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                              const fmi2Real value[]) {
    Lag *m = (Lag *)c;
    for (size_t i = 0; i < n; i++) {
        if ((vr[i] == VR_T || vr[i] == VR_X0) && fixed_locked(m))
            return fail(m, "T and x0 are fixed parameters: set them before initialization");
        switch (vr[i]) {
        case VR_T: m->T = value[i]; break;
        case VR_X0: m->x0 = value[i]; break;
        case VR_U: m->u = value[i]; break;
        case VR_X: return fail(m, "x is an output: it cannot be set");
        default: return bad_vr(m, vr[i]);
        }
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                 const fmi2Integer value[]) {
    Lag *m = (Lag *)c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != VR_METHOD) return bad_vr(m, vr[i]);
        if (fixed_locked(m)) return fail(m, "method is fixed: set it before initialization");
        if (value[i] != 1 && value[i] != 2) return fail(m, "method must be 1 (euler) or 2 (exact)");
        m->method = value[i];
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                 const fmi2Boolean value[]) {
    Lag *m = (Lag *)c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != VR_CLAMP) return bad_vr(m, vr[i]);
        if (fixed_locked(m)) return fail(m, "clampNegative is fixed");
        m->clamp = value[i] != fmi2False;
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                const fmi2String value[]) {
    Lag *m = (Lag *)c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != VR_LABEL) return bad_vr(m, vr[i]);
        if (fixed_locked(m)) return fail(m, "label is fixed");
        snprintf(m->label, sizeof m->label, "%s", value[i] ? value[i] : "");
    }
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) {
    (void)s;
    return fail((Lag *)c, "fmi2GetFMUstate is not supported");
}
EXPORT fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) {
    (void)s;
    return fail((Lag *)c, "fmi2SetFMUstate is not supported");
}
EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) {
    (void)s;
    return fail((Lag *)c, "fmi2FreeFMUstate is not supported");
}
EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *size) {
    (void)s;
    (void)size;
    return fail((Lag *)c, "fmi2SerializedFMUstateSize is not supported");
}
EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) {
    (void)s;
    (void)b;
    (void)n;
    return fail((Lag *)c, "fmi2SerializeFMUstate is not supported");
}
EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n,
                                          fmi2FMUstate *s) {
    (void)b;
    (void)n;
    (void)s;
    return fail((Lag *)c, "fmi2DeSerializeFMUstate is not supported");
}
EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[],
                                               size_t nu, const fmi2ValueReference k[], size_t nk,
                                               const fmi2Real dk[], fmi2Real du[]) {
    (void)u;
    (void)nu;
    (void)k;
    (void)nk;
    (void)dk;
    (void)du;
    return fail((Lag *)c, "fmi2GetDirectionalDerivative is not supported");
}
EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                              size_t n, const fmi2Integer order[],
                                              const fmi2Real value[]) {
    (void)vr;
    (void)n;
    (void)order;
    (void)value;
    return fail((Lag *)c, "fmi2SetRealInputDerivatives is not supported");
}
EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                               size_t n, const fmi2Integer order[],
                                               fmi2Real value[]) {
    (void)vr;
    (void)n;
    (void)order;
    (void)value;
    return fail((Lag *)c, "fmi2GetRealOutputDerivatives is not supported");
}

#ifndef OMIT_FMI2DOSTEP
EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noPrior) {
    (void)noPrior;
    Lag *m = (Lag *)c;
    if (m->state != STEPPING) return fail(m, "fmi2DoStep called before initialization");
    if (!(h > 0.0)) {
        char text[128];
        snprintf(text, sizeof text, "communication step size must be > 0, got %g", h);
        return fail(m, text);
    }
    if (m->method == 2) m->x = m->u + (m->x - m->u) * exp(-h / m->T);
    else m->x += h * (m->u - m->x) / m->T;
    if (m->clamp && m->x < 0.0) m->x = 0.0;
    m->steps += 1;
    m->time = t + h;
    return fmi2OK;
}
#endif

EXPORT fmi2Status fmi2CancelStep(fmi2Component c) {
    return fail((Lag *)c, "fmi2CancelStep: no asynchronous step to cancel");
}
EXPORT fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
    (void)c;
    (void)s;
    *value = fmi2OK;
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    Lag *m = (Lag *)c;
    if (s != fmi2LastSuccessfulTime) return fail(m, "only fmi2LastSuccessfulTime is a Real status");
    *value = m->time;
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s,
                                       fmi2Integer *value) {
    (void)s;
    (void)value;
    return fail((Lag *)c, "no Integer status");
}
EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s,
                                       fmi2Boolean *value) {
    Lag *m = (Lag *)c;
    if (s != fmi2Terminated) return fail(m, "only fmi2Terminated is a Boolean status");
    *value = fmi2False;
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) {
    (void)s;
    (void)value;
    return fail((Lag *)c, "no String status");
}
