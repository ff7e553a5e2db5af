/* A hand-written FMI 2.0 co-simulation FMU that exports only the functions it supports, as OMSimulator's test
 * FMUs and other hand-written ones do: no FMU-state functions, no directional derivatives, no input or output
 * derivatives, no asynchronous steps, no status queries. y = k x with x' = u, stepped exactly (x += u h).
 * Value references: 0 u (input), 1 y (output), 2 k (parameter). */
#include <stdlib.h>

typedef void *fmi2Component;
typedef unsigned int fmi2ValueReference;
typedef unsigned int fmi2Status;
typedef int fmi2Boolean;
typedef const char *fmi2String;
enum { fmi2OK = 0, fmi2Error = 3 };

typedef struct {
    double u, k, x;
} Instance;

static fmi2Status check(fmi2Component c, const fmi2ValueReference vr[], size_t nvr) {
    for (size_t i = 0; i < nvr; i++)
        if (vr[i] > 2) return fmi2Error;
    return c ? fmi2OK : fmi2Error;
}

const char *fmi2GetTypesPlatform(void) { return "default"; }
const char *fmi2GetVersion(void) { return "2.0"; }
fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) { return fmi2OK; }

fmi2Component fmi2Instantiate(fmi2String name, int type, fmi2String guid, fmi2String resources,
                              const void *callbacks, fmi2Boolean visible, fmi2Boolean logging) {
    Instance *i = calloc(1, sizeof(Instance));
    if (i) i->k = 1.0;
    return i;
}
void fmi2FreeInstance(fmi2Component c) { free(c); }
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean td, double tol, double start, fmi2Boolean sd,
                               double stop) { return fmi2OK; }
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { return fmi2OK; }
fmi2Status fmi2Terminate(fmi2Component c) { return fmi2OK; }
fmi2Status fmi2Reset(fmi2Component c) {
    Instance *i = c;
    i->u = 0; i->k = 1; i->x = 0;
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, double value[]) {
    Instance *i = c;
    if (check(c, vr, nvr)) return fmi2Error;
    for (size_t n = 0; n < nvr; n++)
        value[n] = vr[n] == 0 ? i->u : vr[n] == 1 ? i->k * i->x : i->k;
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const double value[]) {
    Instance *i = c;
    if (check(c, vr, nvr)) return fmi2Error;
    for (size_t n = 0; n < nvr; n++) {
        if (vr[n] == 0) i->u = value[n];
        else if (vr[n] == 2) i->k = value[n];
        else return fmi2Error;
    }
    return fmi2OK;
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, int value[]) {
    return nvr ? fmi2Error : fmi2OK;
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    return nvr ? fmi2Error : fmi2OK;
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    return nvr ? fmi2Error : fmi2OK;
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const int value[]) {
    return nvr ? fmi2Error : fmi2OK;
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
    return nvr ? fmi2Error : fmi2OK;
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]) {
    return nvr ? fmi2Error : fmi2OK;
}

fmi2Status fmi2DoStep(fmi2Component c, double t, double h, fmi2Boolean no_set_prior) {
    Instance *i = c;
    i->x += i->u * h;
    return fmi2OK;
}
