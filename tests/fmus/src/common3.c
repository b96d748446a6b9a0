/*
 * common3.c -- the FMI 3.0 Co-Simulation layer shared by all FMI 3 test FMUs.
 *
 * It implements every function of the FMI 3.0 C API on top of a model
 * (model.h): the Co-Simulation state machine (Instantiated -> Initialization
 * Mode -> Step Mode -> Terminated), checks of instantiation token, value
 * references, types, nValues and call order, owned copies of strings and
 * binaries, and FMU states. Everything the test FMUs do not offer (Model
 * Exchange, Scheduled Execution, Event Mode, clocks, derivatives, dependency
 * queries, ...) returns fmi3Error (or NULL) after logging why.
 *
 * -DMIMIC_OMIT_DOSTEP leaves fmi3DoStep out (the missing_function fixture).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mimic_fmi3.h"
#include "common.h"

typedef enum { M_INSTANTIATED, M_INITIALIZATION, M_STEP, M_TERMINATED, M_ERROR, M_FATAL } Mode;
static const char *const MODE_NAMES[] = {"Instantiated",  "Initialization Mode",
                                         "Step Mode",     "Terminated",
                                         "the error state (after fmi3Error)",
                                         "the fatal state (after fmi3Fatal)"};
#define IN(mode) (1u << (mode))
#define GET_MODES (IN(M_INITIALIZATION) | IN(M_STEP) | IN(M_TERMINATED) | IN(M_ERROR))
#define SET_MODES (IN(M_INSTANTIATED) | IN(M_INITIALIZATION) | IN(M_STEP))
#define STATE_MODES (IN(M_INSTANTIATED) | IN(M_INITIALIZATION) | IN(M_STEP) | IN(M_TERMINATED))

/* Log categories, in the order of LogLevel; declared in every modelDescription. */
static const char *const CATEGORIES[] = {"logEvents", "logStatusWarning", "logStatusError",
                                         "logStatusFatal"};
#define N_CATEGORIES 4
#define ALL_CATEGORIES 0xFu

enum { FLAG_TERMINATED = 1, FLAG_INITIALIZING = 2 }; /* saved in FMU states */

typedef struct {
    char *name;
    fmi3InstanceEnvironment env;
    fmi3LogMessageCallback logMessage;
    unsigned debug_categories; /* bit i: CATEGORIES[i] enabled for debug logging */
    Mode mode;
    bool stop_time_defined;
    double stop_time;
    bool terminated; /* terminateSimulation was returned: no further steps */
    ModelCtx ctx;
    void *m;
} Instance;

/* ---- logging ----------------------------------------------------------- */

void mimic_log(const ModelCtx *ctx, LogLevel level, const char *category, const char *fmt, ...) {
    static const fmi3Status STATUS[] = {fmi3OK, fmi3Warning, fmi3Error, fmi3Fatal};
    const Instance *inst = ctx->host;
    if (!inst || !inst->logMessage) return;
    const char *cat = category ? category : CATEGORIES[level];
    if (level == LOG_INFO) { /* debug messages obey fmi3SetDebugLogging */
        unsigned bit = ALL_CATEGORIES;
        for (unsigned i = 0; i < N_CATEGORIES; i++)
            if (strcmp(cat, CATEGORIES[i]) == 0) bit = 1u << i;
        if (!(inst->debug_categories & bit)) return;
    }
    char msg[1024];
    va_list ap;
    va_start(ap, fmt);
    mimic_vformat(msg, sizeof msg, fmt, ap);
    va_end(ap);
    inst->logMessage(inst->env, STATUS[level], cat, msg);
}

#define LOG_ERR(inst, ...) mimic_log(&(inst)->ctx, LOG_ERROR, NULL, __VA_ARGS__)

static fmi3Status fail(Instance *inst, const char *fmt, const char *fn) {
    LOG_ERR(inst, fmt, fn);
    return fmi3Error;
}

/* Call-order check: is fn allowed in the instance's current mode? */
static bool allowed(Instance *inst, const char *fn, unsigned modes) {
    if (modes & IN(inst->mode)) return true;
    LOG_ERR(inst, "%s: not allowed in %s", fn, MODE_NAMES[inst->mode]);
    return false;
}

static Phase phase_of(const Instance *inst) {
    switch (inst->mode) {
    case M_INSTANTIATED: return PHASE_INSTANTIATED;
    case M_INITIALIZATION: return PHASE_INITIALIZATION;
    case M_STEP: return PHASE_STEP;
    default: return PHASE_OTHER;
    }
}

static bool type_matches(VarType have, VarType want) {
    return have == want || (want == VT_INT64 && have == VT_ENUM);
}

/* Look up and check all value references; total number of values in *total. */
static bool check_vrs(Instance *inst, const char *fn, const fmi3ValueReference vrs[], size_t nvr,
                      VarType want, bool setting, size_t *total) {
    *total = 0;
    if (nvr > 0 && !vrs) {
        LOG_ERR(inst, "%s: valueReferences is NULL", fn);
        return false;
    }
    for (size_t i = 0; i < nvr; i++) {
        const VarDef *v = mimic_find(vrs[i]);
        if (!v) {
            LOG_ERR(inst, "%s: unknown value reference %u", fn, (unsigned)vrs[i]);
            return false;
        }
        if (!type_matches(v->type, want)) {
            LOG_ERR(inst, "%s: variable \"%s\" (value reference %u) is of type %s, not %s", fn,
                    v->name, (unsigned)v->vr, mimic_type_name(v->type), mimic_type_name(want));
            return false;
        }
        if (setting && !mimic_settable(v, phase_of(inst))) {
            LOG_ERR(inst, "%s: variable \"%s\" (value reference %u) is %s and cannot be set in %s",
                    fn, v->name, (unsigned)v->vr, mimic_role_name(v->role),
                    MODE_NAMES[inst->mode]);
            return false;
        }
        *total += v->count;
    }
    return true;
}

static bool check_n(Instance *inst, const char *fn, size_t nValues, size_t total) {
    if (nValues == total) return true;
    LOG_ERR(inst, "%s: nValues is %zu but the value references hold %zu values", fn, nValues,
            total);
    return false;
}

/* ---- get / set --------------------------------------------------------- */

static size_t elem_size(VarType t) {
    switch (t) {
    case VT_FLOAT32: return sizeof(float);
    case VT_FLOAT64: return sizeof(double);
    case VT_INT8: case VT_UINT8: return 1;
    case VT_INT16: case VT_UINT16: return 2;
    case VT_INT32: case VT_UINT32: return 4;
    case VT_INT64: case VT_UINT64: case VT_ENUM: return 8;
    case VT_BOOLEAN: return sizeof(bool);
    case VT_STRING: return sizeof(char *);
    default: return sizeof(Bytes);
    }
}

static fmi3Status get_values(fmi3Instance instance, const char *fn, const fmi3ValueReference vrs[],
                             size_t nvr, VarType want, void *values, size_t nValues) {
    Instance *inst = instance;
    size_t total;
    if (!inst) return fmi3Error;
    if (!allowed(inst, fn, GET_MODES) || !check_vrs(inst, fn, vrs, nvr, want, false, &total) ||
        !check_n(inst, fn, nValues, total))
        return fmi3Error;
    if (total > 0 && !values) return fail(inst, "%s: values is NULL", fn);
    char *out = values;
    for (size_t i = 0; i < nvr; i++) {
        const VarDef *v = mimic_find(vrs[i]);
        size_t n = v->count * elem_size(want);
        memcpy(out, v->role == ROLE_INDEPENDENT ? (void *)&inst->ctx.time : mimic_field(inst->m, v),
               n);
        out += n;
    }
    return fmi3OK;
}

static fmi3Status set_values(fmi3Instance instance, const char *fn, const fmi3ValueReference vrs[],
                             size_t nvr, VarType want, const void *values, size_t nValues) {
    Instance *inst = instance;
    size_t total;
    if (!inst) return fmi3Error;
    if (!allowed(inst, fn, SET_MODES) || !check_vrs(inst, fn, vrs, nvr, want, true, &total) ||
        !check_n(inst, fn, nValues, total))
        return fmi3Error;
    if (total > 0 && !values) return fail(inst, "%s: values is NULL", fn);
    const char *in = values;
    for (size_t i = 0; i < nvr; i++) {
        const VarDef *v = mimic_find(vrs[i]);
        if (want == VT_STRING) { /* the FMU keeps its own copies */
            for (size_t k = 0; k < v->count; k++, in += sizeof(char *)) {
                const char *s;
                memcpy(&s, in, sizeof s);
                if (!s) return fail(inst, "%s: a string value is NULL", fn);
                if (!mimic_set_string(&((char **)mimic_field(inst->m, v))[k], s))
                    return fail(inst, "%s: out of memory", fn);
            }
        } else {
            size_t n = v->count * elem_size(want);
            memcpy(mimic_field(inst->m, v), in, n);
            in += n;
        }
    }
    model_calculate(&inst->ctx, inst->m);
    return fmi3OK;
}

#define GETSET(Name, T, VT)                                                                  \
    fmi3Status fmi3Get##Name(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, \
                             T values[], size_t nValues) {                                 \
        return get_values(instance, "fmi3Get" #Name, vr, nvr, VT, values, nValues);          \
    }                                                                                        \
    fmi3Status fmi3Set##Name(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, \
                             const T values[], size_t nValues) {                           \
        return set_values(instance, "fmi3Set" #Name, vr, nvr, VT, values, nValues);          \
    }
GETSET(Float32, fmi3Float32, VT_FLOAT32)
GETSET(Float64, fmi3Float64, VT_FLOAT64)
GETSET(Int8, fmi3Int8, VT_INT8)
GETSET(UInt8, fmi3UInt8, VT_UINT8)
GETSET(Int16, fmi3Int16, VT_INT16)
GETSET(UInt16, fmi3UInt16, VT_UINT16)
GETSET(Int32, fmi3Int32, VT_INT32)
GETSET(UInt32, fmi3UInt32, VT_UINT32)
GETSET(Int64, fmi3Int64, VT_INT64) /* also Enumeration variables */
GETSET(UInt64, fmi3UInt64, VT_UINT64)
GETSET(Boolean, fmi3Boolean, VT_BOOLEAN)
GETSET(String, fmi3String, VT_STRING)

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                         size_t valueSizes[], fmi3Binary values[], size_t nValues) {
    Instance *inst = instance;
    size_t total, j = 0;
    if (!inst) return fmi3Error;
    if (!allowed(inst, "fmi3GetBinary", GET_MODES) ||
        !check_vrs(inst, "fmi3GetBinary", vr, nvr, VT_BINARY, false, &total) ||
        !check_n(inst, "fmi3GetBinary", nValues, total))
        return fmi3Error;
    if (total > 0 && (!values || !valueSizes))
        return fail(inst, "%s: values or valueSizes is NULL", "fmi3GetBinary");
    for (size_t i = 0; i < nvr; i++) {
        const VarDef *v = mimic_find(vr[i]);
        for (size_t k = 0; k < v->count; k++, j++) {
            const Bytes *b = &((Bytes *)mimic_field(inst->m, v))[k];
            values[j] = b->data;
            valueSizes[j] = b->size;
        }
    }
    return fmi3OK;
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                         const size_t valueSizes[], const fmi3Binary values[], size_t nValues) {
    Instance *inst = instance;
    size_t total, j = 0;
    if (!inst) return fmi3Error;
    if (!allowed(inst, "fmi3SetBinary", SET_MODES) ||
        !check_vrs(inst, "fmi3SetBinary", vr, nvr, VT_BINARY, true, &total) ||
        !check_n(inst, "fmi3SetBinary", nValues, total))
        return fmi3Error;
    if (total > 0 && (!values || !valueSizes))
        return fail(inst, "%s: values or valueSizes is NULL", "fmi3SetBinary");
    for (size_t i = 0; i < nvr; i++) {
        const VarDef *v = mimic_find(vr[i]);
        for (size_t k = 0; k < v->count; k++, j++) {
            if (!values[j] && valueSizes[j] > 0)
                return fail(inst, "%s: a binary value is NULL", "fmi3SetBinary");
            if (!mimic_set_bytes(&((Bytes *)mimic_field(inst->m, v))[k], values[j], valueSizes[j]))
                return fail(inst, "%s: out of memory", "fmi3SetBinary");
        }
    }
    model_calculate(&inst->ctx, inst->m);
    return fmi3OK;
}

/* ---- inquire version, logging ------------------------------------------ */

const char *fmi3GetVersion(void) { return "3.0"; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
    Instance *inst = instance;
    if (!inst) return fmi3Error;
    if (nCategories == 0) {
        inst->debug_categories = loggingOn ? ALL_CATEGORIES : 0;
        return fmi3OK;
    }
    if (!categories) return fail(inst, "%s: categories is NULL", "fmi3SetDebugLogging");
    for (size_t i = 0; i < nCategories; i++) {
        unsigned bit = 0;
        for (unsigned c = 0; c < N_CATEGORIES; c++)
            if (categories[i] && strcmp(categories[i], CATEGORIES[c]) == 0) bit = 1u << c;
        if (!bit) {
            LOG_ERR(inst, "fmi3SetDebugLogging: unknown log category \"%s\"",
                    categories[i] ? categories[i] : "(null)");
            return fmi3Error;
        }
        inst->debug_categories = loggingOn ? inst->debug_categories | bit
                                           : inst->debug_categories & ~bit;
    }
    return fmi3OK;
}

/* ---- creation and destruction ------------------------------------------ */

/* Report a failure before there is an instance. */
static void log_early(fmi3InstanceEnvironment env, fmi3LogMessageCallback logMessage,
                      const char *msg, const char *arg) {
    Instance tmp = {.env = env, .logMessage = logMessage};
    tmp.ctx.host = &tmp;
    LOG_ERR(&tmp, msg, arg);
}

fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
    fmi3Boolean earlyReturnAllowed, const fmi3ValueReference requiredIntermediateVariables[],
    size_t nRequiredIntermediateVariables, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback intermediateUpdate) {
    (void)resourcePath, (void)visible, (void)requiredIntermediateVariables,
        (void)intermediateUpdate;
    fmi3InstanceEnvironment env = instanceEnvironment;
    if (!instanceName || !instanceName[0]) {
        log_early(env, logMessage, "%s: instanceName is missing", "fmi3InstantiateCoSimulation");
        return NULL;
    }
    if (!instantiationToken || strcmp(instantiationToken, MIMIC_TOKEN) != 0) {
        log_early(env, logMessage,
                  "fmi3InstantiateCoSimulation: instantiationToken \"%s\" does not match "
                  "the one of " MIMIC_MODEL_IDENTIFIER " (" MIMIC_TOKEN ")",
                  instantiationToken ? instantiationToken : "(null)");
        return NULL;
    }
    if (eventModeUsed) {
        log_early(env, logMessage, "%s: eventModeUsed = true but the FMU has no Event Mode",
                  "fmi3InstantiateCoSimulation");
        return NULL;
    }
    if (nRequiredIntermediateVariables > 0) {
        log_early(env, logMessage, "%s: the FMU provides no intermediate update",
                  "fmi3InstantiateCoSimulation");
        return NULL;
    }
    Instance *inst = calloc(1, sizeof(Instance));
    if (inst) inst->name = malloc(strlen(instanceName) + 1);
    if (inst && inst->name) inst->m = mimic_model_new();
    if (!inst || !inst->name || !inst->m) {
        if (inst) free(inst->name);
        free(inst);
        log_early(env, logMessage, "%s: out of memory", "fmi3InstantiateCoSimulation");
        return NULL;
    }
    strcpy(inst->name, instanceName);
    inst->env = env;
    inst->logMessage = logMessage;
    inst->debug_categories = loggingOn ? ALL_CATEGORIES : 0;
    inst->mode = M_INSTANTIATED;
    inst->ctx.host = inst;
    inst->ctx.early_return_allowed = earlyReturnAllowed;
    return inst;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible,
                                          fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage) {
    (void)instanceName, (void)instantiationToken, (void)resourcePath, (void)visible,
        (void)loggingOn;
    log_early(instanceEnvironment, logMessage, "%s: " MIMIC_MODEL_IDENTIFIER
              " supports Co-Simulation only", "fmi3InstantiateModelExchange");
    return NULL;
}

fmi3Instance fmi3InstantiateScheduledExecution(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
    fmi3LockPreemptionCallback lockPreemption, fmi3UnlockPreemptionCallback unlockPreemption) {
    (void)instanceName, (void)instantiationToken, (void)resourcePath, (void)visible,
        (void)loggingOn, (void)clockUpdate, (void)lockPreemption, (void)unlockPreemption;
    log_early(instanceEnvironment, logMessage, "%s: " MIMIC_MODEL_IDENTIFIER
              " supports Co-Simulation only", "fmi3InstantiateScheduledExecution");
    return NULL;
}

void fmi3FreeInstance(fmi3Instance instance) {
    Instance *inst = instance;
    if (!inst) return;
    mimic_model_free(inst->m);
    free(inst->name);
    free(inst);
}

/* ---- initialization, termination, reset -------------------------------- */

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined,
                                       fmi3Float64 tolerance, fmi3Float64 startTime,
                                       fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    Instance *inst = instance;
    (void)toleranceDefined, (void)tolerance;
    if (!inst) return fmi3Error;
    if (!allowed(inst, "fmi3EnterInitializationMode", IN(M_INSTANTIATED))) return fmi3Error;
    if (!isfinite(startTime) || (stopTimeDefined && !(stopTime >= startTime))) {
        LOG_ERR(inst, "fmi3EnterInitializationMode: bad startTime %.17g / stopTime %.17g",
                startTime, stopTime);
        return fmi3Error;
    }
    inst->ctx.time = startTime;
    inst->stop_time_defined = stopTimeDefined;
    inst->stop_time = stopTime;
    inst->mode = M_INITIALIZATION;
    inst->ctx.initializing = true;
    model_calculate(&inst->ctx, inst->m);
    return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
    Instance *inst = instance;
    if (!inst) return fmi3Error;
    if (!allowed(inst, "fmi3ExitInitializationMode", IN(M_INITIALIZATION))) return fmi3Error;
    model_calculate(&inst->ctx, inst->m);
    inst->ctx.initializing = false;
    inst->mode = M_STEP; /* eventModeUsed is always false */
    return fmi3OK;
}

fmi3Status fmi3Terminate(fmi3Instance instance) {
    Instance *inst = instance;
    if (!inst) return fmi3Error;
    if (!allowed(inst, "fmi3Terminate", IN(M_STEP))) return fmi3Error;
    inst->mode = M_TERMINATED;
    return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance instance) {
    Instance *inst = instance;
    if (!inst) return fmi3Error;
    if (!allowed(inst, "fmi3Reset", ~IN(M_FATAL))) return fmi3Error;
    void *fresh = mimic_model_new();
    if (!fresh) return fail(inst, "%s: out of memory", "fmi3Reset");
    mimic_model_free(inst->m);
    inst->m = fresh;
    inst->mode = M_INSTANTIATED;
    inst->ctx.time = 0;
    inst->ctx.initializing = false;
    inst->terminated = false;
    inst->stop_time_defined = false;
    return fmi3OK;
}

/* ---- Co-Simulation ----------------------------------------------------- */

#ifndef MIMIC_OMIT_DOSTEP
fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
                      fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime) {
    Instance *inst = instance;
    const double t = currentCommunicationPoint, h = communicationStepSize;
    (void)noSetFMUStatePriorToCurrentPoint;
    if (!inst) return fmi3Error;
    if (!eventHandlingNeeded || !terminateSimulation || !earlyReturn || !lastSuccessfulTime)
        return fail(inst, "%s: an output argument is NULL", "fmi3DoStep");
    *eventHandlingNeeded = *terminateSimulation = *earlyReturn = false;
    *lastSuccessfulTime = inst->ctx.time;
    if (!allowed(inst, "fmi3DoStep", IN(M_STEP))) return fmi3Error;
    if (inst->terminated) {
        LOG_ERR(inst, "fmi3DoStep: the simulation was terminated at t=%.17g", inst->ctx.time);
        return fmi3Error;
    }
    const double tol = 1e-9 * fmax(1.0, fabs(t));
    if (!(h > 0) || !isfinite(h)) {
        LOG_ERR(inst, "fmi3DoStep: communicationStepSize must be > 0 but is %.17g", h);
        return fmi3Error;
    }
    if (!(fabs(t - inst->ctx.time) <= tol)) {
        LOG_ERR(inst, "fmi3DoStep: currentCommunicationPoint %.17g does not match the FMU's "
                "time %.17g", t, inst->ctx.time);
        return fmi3Error;
    }
    if (inst->stop_time_defined && t + h > inst->stop_time + tol) {
        LOG_ERR(inst, "fmi3DoStep: the step to %.17g goes past stopTime %.17g", t + h,
                inst->stop_time);
        return fmi3Error;
    }
    inst->ctx.time = t;
    double reached = t + h;
    switch (model_step(&inst->ctx, inst->m, h, &reached)) {
    case STEP_OK:
        inst->ctx.time = t + h;
        break;
    case STEP_EARLY_RETURN:
        inst->ctx.time = reached;
        *earlyReturn = true;
        break;
    case STEP_TERMINATE:
        inst->ctx.time = reached;
        inst->terminated = true;
        *terminateSimulation = true;
        break;
    case STEP_ERROR:
        inst->mode = M_ERROR;
        return fmi3Error;
    case STEP_FATAL:
        inst->mode = M_FATAL;
        return fmi3Fatal;
    }
    model_calculate(&inst->ctx, inst->m);
    *lastSuccessfulTime = inst->ctx.time;
    return fmi3OK;
}
#endif

/* ---- FMU state --------------------------------------------------------- */

static bool can_state(Instance *inst, const char *fn, bool serialize) {
    if (serialize ? MIMIC_CAN_SERIALIZE : MIMIC_CAN_GET_SET_STATE) return true;
    LOG_ERR(inst, "%s: not supported (%s=\"false\")", fn,
            serialize ? "canSerializeFMUState" : "canGetAndSetFMUState");
    return false;
}

static uint32_t flags_of(const Instance *inst) {
    return (inst->terminated ? FLAG_TERMINATED : 0) |
           (inst->ctx.initializing ? FLAG_INITIALIZING : 0);
}

fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    Instance *inst = instance;
    if (!inst) return fmi3Error;
    if (!can_state(inst, "fmi3GetFMUState", false) ||
        !allowed(inst, "fmi3GetFMUState", STATE_MODES))
        return fmi3Error;
    if (!FMUState) return fail(inst, "%s: FMUState is NULL", "fmi3GetFMUState");
    Snapshot *s = mimic_snapshot_new(inst->ctx.time, (int32_t)inst->mode, flags_of(inst), inst->m);
    if (!s) return fail(inst, "%s: out of memory", "fmi3GetFMUState");
    mimic_snapshot_free(*FMUState); /* a non-NULL state is overwritten */
    *FMUState = s;
    return fmi3OK;
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState) {
    Instance *inst = instance;
    const Snapshot *s = FMUState;
    if (!inst) return fmi3Error;
    if (!can_state(inst, "fmi3SetFMUState", false) ||
        !allowed(inst, "fmi3SetFMUState", STATE_MODES | IN(M_ERROR)))
        return fmi3Error;
    if (!s) return fail(inst, "%s: FMUState is NULL", "fmi3SetFMUState");
    void *m = mimic_model_clone(s->m);
    if (!m) return fail(inst, "%s: out of memory", "fmi3SetFMUState");
    mimic_model_free(inst->m);
    inst->m = m;
    inst->ctx.time = s->time;
    inst->mode = (Mode)s->mode;
    inst->terminated = (s->flags & FLAG_TERMINATED) != 0;
    inst->ctx.initializing = (s->flags & FLAG_INITIALIZING) != 0;
    return fmi3OK;
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    Instance *inst = instance;
    if (!inst) return fmi3Error;
    if (!can_state(inst, "fmi3FreeFMUState", false)) return fmi3Error;
    if (FMUState) {
        mimic_snapshot_free(*FMUState);
        *FMUState = NULL;
    }
    return fmi3OK;
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState,
                                      size_t *size) {
    Instance *inst = instance;
    if (!inst) return fmi3Error;
    if (!can_state(inst, "fmi3SerializedFMUStateSize", true)) return fmi3Error;
    if (!FMUState || !size)
        return fail(inst, "%s: FMUState or size is NULL", "fmi3SerializedFMUStateSize");
    *size = mimic_serialized_size(FMUState);
    return fmi3OK;
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState,
                                 fmi3Byte serializedState[], size_t size) {
    Instance *inst = instance;
    if (!inst) return fmi3Error;
    if (!can_state(inst, "fmi3SerializeFMUState", true)) return fmi3Error;
    if (!FMUState || !serializedState)
        return fail(inst, "%s: FMUState or serializedState is NULL", "fmi3SerializeFMUState");
    size_t need = mimic_serialized_size(FMUState);
    if (size != need) {
        LOG_ERR(inst, "fmi3SerializeFMUState: size is %zu but the state needs %zu bytes", size,
                need);
        return fmi3Error;
    }
    mimic_serialize(FMUState, serializedState);
    return fmi3OK;
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[],
                                   size_t size, fmi3FMUState *FMUState) {
    Instance *inst = instance;
    const char *why = "";
    if (!inst) return fmi3Error;
    if (!can_state(inst, "fmi3DeserializeFMUState", true)) return fmi3Error;
    if (!serializedState || !FMUState)
        return fail(inst, "%s: serializedState or FMUState is NULL", "fmi3DeserializeFMUState");
    Snapshot *s = mimic_deserialize(serializedState, size, &why);
    if (!s) {
        LOG_ERR(inst, "fmi3DeserializeFMUState: %s", why);
        return fmi3Error;
    }
    mimic_snapshot_free(*FMUState);
    *FMUState = s;
    return fmi3OK;
}

/* ---- everything the test FMUs do not support --------------------------- */

#define UNSUPPORTED(inst, fn, why)                                       \
    do {                                                                 \
        if (!(inst)) return fmi3Error;                                   \
        LOG_ERR((Instance *)(inst), "%s: not supported (%s)", fn, why);  \
        return fmi3Error;                                                \
    } while (0)

fmi3Status fmi3EnterEventMode(fmi3Instance instance) {
    UNSUPPORTED(instance, "fmi3EnterEventMode", "hasEventMode=\"false\"");
}
fmi3Status fmi3EnterStepMode(fmi3Instance instance) {
    UNSUPPORTED(instance, "fmi3EnterStepMode", "there is no Event Mode to leave");
}
fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference vr[],
                                    size_t nvr, const fmi3Int32 orders[], fmi3Float64 values[],
                                    size_t nValues) {
    (void)vr, (void)nvr, (void)orders, (void)values, (void)nValues;
    UNSUPPORTED(instance, "fmi3GetOutputDerivatives", "maxOutputDerivativeOrder=\"0\"");
}
fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                        fmi3Clock values[]) {
    (void)vr, (void)nvr, (void)values;
    UNSUPPORTED(instance, "fmi3GetClock", "the FMU has no clocks");
}
fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                        const fmi3Clock values[]) {
    (void)vr, (void)nvr, (void)values;
    UNSUPPORTED(instance, "fmi3SetClock", "the FMU has no clocks");
}
fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance,
                                               fmi3ValueReference valueReference,
                                               size_t *nDependencies) {
    (void)valueReference, (void)nDependencies;
    UNSUPPORTED(instance, "fmi3GetNumberOfVariableDependencies",
                "see ModelStructure in modelDescription.xml");
}
fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent,
                                       size_t elementIndicesOfDependent[],
                                       fmi3ValueReference independents[],
                                       size_t elementIndicesOfIndependents[],
                                       fmi3DependencyKind dependencyKinds[],
                                       size_t nDependencies) {
    (void)dependent, (void)elementIndicesOfDependent, (void)independents,
        (void)elementIndicesOfIndependents, (void)dependencyKinds, (void)nDependencies;
    UNSUPPORTED(instance, "fmi3GetVariableDependencies",
                "see ModelStructure in modelDescription.xml");
}
fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[],
                                        size_t nUnknowns, const fmi3ValueReference knowns[],
                                        size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
                                        fmi3Float64 sensitivity[], size_t nSensitivity) {
    (void)unknowns, (void)nUnknowns, (void)knowns, (void)nKnowns, (void)seed, (void)nSeed,
        (void)sensitivity, (void)nSensitivity;
    UNSUPPORTED(instance, "fmi3GetDirectionalDerivative", "providesDirectionalDerivatives=\"false\"");
}
fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[],
                                    size_t nUnknowns, const fmi3ValueReference knowns[],
                                    size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
                                    fmi3Float64 sensitivity[], size_t nSensitivity) {
    (void)unknowns, (void)nUnknowns, (void)knowns, (void)nKnowns, (void)seed, (void)nSeed,
        (void)sensitivity, (void)nSensitivity;
    UNSUPPORTED(instance, "fmi3GetAdjointDerivative", "providesAdjointDerivatives=\"false\"");
}
fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance) {
    UNSUPPORTED(instance, "fmi3EnterConfigurationMode", "the FMU has no structural parameters");
}
fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance) {
    UNSUPPORTED(instance, "fmi3ExitConfigurationMode", "the FMU has no structural parameters");
}
fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference vr[],
                                  size_t nvr, fmi3Float64 intervals[],
                                  fmi3IntervalQualifier qualifiers[]) {
    (void)vr, (void)nvr, (void)intervals, (void)qualifiers;
    UNSUPPORTED(instance, "fmi3GetIntervalDecimal", "the FMU has no clocks");
}
fmi3Status fmi3GetIntervalFraction(fmi3Instance instance, const fmi3ValueReference vr[],
                                   size_t nvr, fmi3UInt64 counters[], fmi3UInt64 resolutions[],
                                   fmi3IntervalQualifier qualifiers[]) {
    (void)vr, (void)nvr, (void)counters, (void)resolutions, (void)qualifiers;
    UNSUPPORTED(instance, "fmi3GetIntervalFraction", "the FMU has no clocks");
}
fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                               fmi3Float64 shifts[]) {
    (void)vr, (void)nvr, (void)shifts;
    UNSUPPORTED(instance, "fmi3GetShiftDecimal", "the FMU has no clocks");
}
fmi3Status fmi3GetShiftFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                fmi3UInt64 counters[], fmi3UInt64 resolutions[]) {
    (void)vr, (void)nvr, (void)counters, (void)resolutions;
    UNSUPPORTED(instance, "fmi3GetShiftFraction", "the FMU has no clocks");
}
fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference vr[],
                                  size_t nvr, const fmi3Float64 intervals[]) {
    (void)vr, (void)nvr, (void)intervals;
    UNSUPPORTED(instance, "fmi3SetIntervalDecimal", "the FMU has no clocks");
}
fmi3Status fmi3SetIntervalFraction(fmi3Instance instance, const fmi3ValueReference vr[],
                                   size_t nvr, const fmi3UInt64 counters[],
                                   const fmi3UInt64 resolutions[]) {
    (void)vr, (void)nvr, (void)counters, (void)resolutions;
    UNSUPPORTED(instance, "fmi3SetIntervalFraction", "the FMU has no clocks");
}
fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                               const fmi3Float64 shifts[]) {
    (void)vr, (void)nvr, (void)shifts;
    UNSUPPORTED(instance, "fmi3SetShiftDecimal", "the FMU has no clocks");
}
fmi3Status fmi3SetShiftFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]) {
    (void)vr, (void)nvr, (void)counters, (void)resolutions;
    UNSUPPORTED(instance, "fmi3SetShiftFraction", "the FMU has no clocks");
}
fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance) {
    UNSUPPORTED(instance, "fmi3EvaluateDiscreteStates", "providesEvaluateDiscreteStates=\"false\"");
}
fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                                    fmi3Boolean *terminateSimulation,
                                    fmi3Boolean *nominalsOfContinuousStatesChanged,
                                    fmi3Boolean *valuesOfContinuousStatesChanged,
                                    fmi3Boolean *nextEventTimeDefined,
                                    fmi3Float64 *nextEventTime) {
    (void)discreteStatesNeedUpdate, (void)terminateSimulation,
        (void)nominalsOfContinuousStatesChanged, (void)valuesOfContinuousStatesChanged,
        (void)nextEventTimeDefined, (void)nextEventTime;
    UNSUPPORTED(instance, "fmi3UpdateDiscreteStates", "hasEventMode=\"false\"");
}

#define ME_ONLY "Model Exchange only"
fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) {
    UNSUPPORTED(instance, "fmi3EnterContinuousTimeMode", ME_ONLY);
}
fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance,
                                       fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean *enterEventMode,
                                       fmi3Boolean *terminateSimulation) {
    (void)noSetFMUStatePriorToCurrentPoint, (void)enterEventMode, (void)terminateSimulation;
    UNSUPPORTED(instance, "fmi3CompletedIntegratorStep", ME_ONLY);
}
fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time) {
    (void)time;
    UNSUPPORTED(instance, "fmi3SetTime", ME_ONLY);
}
fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 x[], size_t nx) {
    (void)x, (void)nx;
    UNSUPPORTED(instance, "fmi3SetContinuousStates", ME_ONLY);
}
fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 dx[], size_t nx) {
    (void)dx, (void)nx;
    UNSUPPORTED(instance, "fmi3GetContinuousStateDerivatives", ME_ONLY);
}
fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 z[], size_t nz) {
    (void)z, (void)nz;
    UNSUPPORTED(instance, "fmi3GetEventIndicators", ME_ONLY);
}
fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 x[], size_t nx) {
    (void)x, (void)nx;
    UNSUPPORTED(instance, "fmi3GetContinuousStates", ME_ONLY);
}
fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 n[], size_t nx) {
    (void)n, (void)nx;
    UNSUPPORTED(instance, "fmi3GetNominalsOfContinuousStates", ME_ONLY);
}
fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *nz) {
    (void)nz;
    UNSUPPORTED(instance, "fmi3GetNumberOfEventIndicators", ME_ONLY);
}
fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *nx) {
    (void)nx;
    UNSUPPORTED(instance, "fmi3GetNumberOfContinuousStates", ME_ONLY);
}
fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime) {
    (void)clockReference, (void)activationTime;
    UNSUPPORTED(instance, "fmi3ActivateModelPartition", "Scheduled Execution only");
}
