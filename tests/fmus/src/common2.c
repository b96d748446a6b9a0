/*
 * common2.c -- the FMI 2.0 Co-Simulation layer shared by all FMI 2 test FMUs.
 *
 * It implements every function of the FMI 2.0 C API on top of a model
 * (model.h): the Co-Simulation state machine (instantiated -> initialization
 * mode -> stepComplete / stepFailed -> terminated), checks of GUID, value
 * references, types and call order, owned string copies, FMU states, and the
 * status queries (fmi2Terminated, fmi2LastSuccessfulTime). Model Exchange and
 * the other optional parts return fmi2Error (or NULL) after logging why.
 *
 * Memory comes from malloc/free: the descriptions declare
 * canNotUseMemoryManagementFunctions="true".
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mimic_fmi2.h"
#include "common.h"

typedef enum {
    M_INSTANTIATED, M_INITIALIZATION, M_STEP, M_STEP_FAILED, M_TERMINATED, M_ERROR, M_FATAL
} Mode;
static const char *const MODE_NAMES[] = {
    "instantiated",     "initialization mode",
    "stepComplete",     "stepFailed (after fmi2Discard)",
    "terminated",       "the error state (after fmi2Error)",
    "the fatal state (after fmi2Fatal)"};
#define IN(mode) (1u << (mode))
#define GET_MODES \
    (IN(M_INITIALIZATION) | IN(M_STEP) | IN(M_STEP_FAILED) | IN(M_TERMINATED) | IN(M_ERROR))
#define SET_MODES (IN(M_INSTANTIATED) | IN(M_INITIALIZATION) | IN(M_STEP))
#define STATE_MODES \
    (IN(M_INSTANTIATED) | IN(M_INITIALIZATION) | IN(M_STEP) | IN(M_STEP_FAILED) | IN(M_TERMINATED))
#define STATUS_MODES (IN(M_STEP) | IN(M_STEP_FAILED) | IN(M_TERMINATED) | IN(M_ERROR))

static const char *const CATEGORIES[] = {"logEvents", "logStatusWarning", "logStatusError",
                                         "logStatusFatal"};
#define N_CATEGORIES 4
#define ALL_CATEGORIES 0xFu

enum { FLAG_TERMINATED = 1, FLAG_INITIALIZING = 2 }; /* saved in FMU states */

typedef struct {
    char *name;
    fmi2CallbackLogger logger;
    fmi2ComponentEnvironment env;
    unsigned debug_categories;
    Mode mode;
    double start_time;
    bool stop_time_defined;
    double stop_time;
    bool terminated; /* fmi2GetBooleanStatus(fmi2Terminated) */
    ModelCtx ctx;
    void *m;
} Instance;

/* ---- logging ----------------------------------------------------------- */

void mimic_log(const ModelCtx *ctx, LogLevel level, const char *category, const char *fmt, ...) {
    static const fmi2Status STATUS[] = {fmi2OK, fmi2Warning, fmi2Error, fmi2Fatal};
    const Instance *inst = ctx->host;
    if (!inst || !inst->logger) return;
    const char *cat = category ? category : CATEGORIES[level];
    if (level == LOG_INFO) {
        unsigned bit = ALL_CATEGORIES;
        for (unsigned i = 0; i < N_CATEGORIES; i++)
            if (strcmp(cat, CATEGORIES[i]) == 0) bit = 1u << i;
        if (!(inst->debug_categories & bit)) return;
    }
    char msg[1024], escaped[2048];
    va_list ap;
    va_start(ap, fmt);
    mimic_vformat(msg, sizeof msg, fmt, ap);
    va_end(ap);
    /* The FMI 2 message is a printf format: double every '%'. */
    size_t j = 0;
    for (size_t i = 0; msg[i] && j + 2 < sizeof escaped; i++) {
        if (msg[i] == '%') escaped[j++] = '%';
        escaped[j++] = msg[i];
    }
    escaped[j] = '\0';
    inst->logger(inst->env, inst->name ? inst->name : MIMIC_MODEL_IDENTIFIER, STATUS[level], cat,
                 escaped);
}

#define LOG_ERR(inst, ...) mimic_log(&(inst)->ctx, LOG_ERROR, NULL, __VA_ARGS__)

static fmi2Status fail(Instance *inst, const char *fmt, const char *fn) {
    LOG_ERR(inst, fmt, fn);
    return fmi2Error;
}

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

/* The FMI 2 types: Real, Integer (also Enumeration), Boolean, String. */
typedef enum { T_REAL, T_INTEGER, T_BOOLEAN, T_STRING } ApiType;
static const char *const API_NAMES[] = {"Real", "Integer", "Boolean", "String"};

static bool type_matches(VarType have, ApiType want) {
    switch (want) {
    case T_REAL: return have == VT_FLOAT64;
    case T_INTEGER: return have == VT_INT32 || have == VT_ENUM;
    case T_BOOLEAN: return have == VT_BOOLEAN;
    default: return have == VT_STRING;
    }
}

static const char *fmi2_type_name(VarType t) {
    switch (t) {
    case VT_FLOAT64: return "Real";
    case VT_INT32: return "Integer";
    default: return mimic_type_name(t);
    }
}

static bool check_vrs(Instance *inst, const char *fn, const fmi2ValueReference vrs[], size_t nvr,
                      ApiType want, bool setting, const void *values) {
    if (nvr > 0 && (!vrs || !values)) {
        LOG_ERR(inst, "%s: vr or value is NULL", fn);
        return false;
    }
    for (size_t i = 0; i < nvr; i++) {
        const VarDef *v = mimic_find(vrs[i]);
        if (!v) {
            LOG_ERR(inst, "%s: unknown value reference %u", fn, vrs[i]);
            return false;
        }
        if (!type_matches(v->type, want)) {
            LOG_ERR(inst, "%s: variable \"%s\" (value reference %u) is of type %s, not %s", fn,
                    v->name, vrs[i], fmi2_type_name(v->type), API_NAMES[want]);
            return false;
        }
        if (setting && !mimic_settable(v, phase_of(inst))) {
            LOG_ERR(inst, "%s: variable \"%s\" (value reference %u) is %s and cannot be set in %s",
                    fn, v->name, vrs[i], mimic_role_name(v->role), MODE_NAMES[inst->mode]);
            return false;
        }
    }
    return true;
}

/* ---- get / set (FMI 2 variables are scalars) --------------------------- */

static fmi2Status get_values(fmi2Component c, const char *fn, const fmi2ValueReference vrs[],
                             size_t nvr, ApiType want, void *values) {
    Instance *inst = c;
    if (!inst) return fmi2Error;
    if (!allowed(inst, fn, GET_MODES) || !check_vrs(inst, fn, vrs, nvr, want, false, values))
        return fmi2Error;
    for (size_t i = 0; i < nvr; i++) {
        const VarDef *v = mimic_find(vrs[i]);
        const void *p = mimic_field(inst->m, v);
        switch (v->type) {
        case VT_FLOAT64:
            ((fmi2Real *)values)[i] = v->role == ROLE_INDEPENDENT ? inst->ctx.time : *(double *)p;
            break;
        case VT_INT32: ((fmi2Integer *)values)[i] = *(const int32_t *)p; break;
        case VT_ENUM: ((fmi2Integer *)values)[i] = (fmi2Integer) * (const int64_t *)p; break;
        case VT_BOOLEAN: ((fmi2Boolean *)values)[i] = *(const bool *)p ? fmi2True : fmi2False; break;
        default: ((fmi2String *)values)[i] = *(char *const *)p; break;
        }
    }
    return fmi2OK;
}

static fmi2Status set_values(fmi2Component c, const char *fn, const fmi2ValueReference vrs[],
                             size_t nvr, ApiType want, const void *values) {
    Instance *inst = c;
    if (!inst) return fmi2Error;
    if (!allowed(inst, fn, SET_MODES) || !check_vrs(inst, fn, vrs, nvr, want, true, values))
        return fmi2Error;
    for (size_t i = 0; i < nvr; i++) {
        const VarDef *v = mimic_find(vrs[i]);
        void *p = mimic_field(inst->m, v);
        switch (v->type) {
        case VT_FLOAT64: *(double *)p = ((const fmi2Real *)values)[i]; break;
        case VT_INT32: *(int32_t *)p = ((const fmi2Integer *)values)[i]; break;
        case VT_ENUM: *(int64_t *)p = ((const fmi2Integer *)values)[i]; break;
        case VT_BOOLEAN: *(bool *)p = ((const fmi2Boolean *)values)[i] != fmi2False; break;
        default: {
            fmi2String s = ((const fmi2String *)values)[i];
            if (!s) return fail(inst, "%s: a string value is NULL", fn);
            if (!mimic_set_string((char **)p, s)) return fail(inst, "%s: out of memory", fn);
        }
        }
    }
    model_calculate(&inst->ctx, inst->m);
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[]) {
    return get_values(c, "fmi2GetReal", vr, nvr, T_REAL, value);
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[]) {
    return get_values(c, "fmi2GetInteger", vr, nvr, T_INTEGER, value);
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[]) {
    return get_values(c, "fmi2GetBoolean", vr, nvr, T_BOOLEAN, value);
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[]) {
    return get_values(c, "fmi2GetString", vr, nvr, T_STRING, value);
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[]) {
    return set_values(c, "fmi2SetReal", vr, nvr, T_REAL, value);
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[]) {
    return set_values(c, "fmi2SetInteger", vr, nvr, T_INTEGER, value);
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[]) {
    return set_values(c, "fmi2SetBoolean", vr, nvr, T_BOOLEAN, value);
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[]) {
    return set_values(c, "fmi2SetString", vr, nvr, T_STRING, value);
}

/* ---- common functions -------------------------------------------------- */

const char *fmi2GetTypesPlatform(void) { return "default"; }
const char *fmi2GetVersion(void) { return "2.0"; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    Instance *inst = c;
    if (!inst) return fmi2Error;
    if (nCategories == 0) {
        inst->debug_categories = loggingOn ? ALL_CATEGORIES : 0;
        return fmi2OK;
    }
    if (!categories) return fail(inst, "%s: categories is NULL", "fmi2SetDebugLogging");
    for (size_t i = 0; i < nCategories; i++) {
        unsigned bit = 0;
        for (unsigned k = 0; k < N_CATEGORIES; k++)
            if (categories[i] && strcmp(categories[i], CATEGORIES[k]) == 0) bit = 1u << k;
        if (!bit) {
            LOG_ERR(inst, "fmi2SetDebugLogging: unknown log category \"%s\"",
                    categories[i] ? categories[i] : "(null)");
            return fmi2Error;
        }
        inst->debug_categories = loggingOn ? inst->debug_categories | bit
                                           : inst->debug_categories & ~bit;
    }
    return fmi2OK;
}

static void log_early(const fmi2CallbackFunctions *f, fmi2String name, const char *msg,
                      const char *arg) {
    Instance tmp = {.name = (char *)name, .logger = f->logger, .env = f->componentEnvironment};
    tmp.ctx.host = &tmp;
    LOG_ERR(&tmp, msg, arg);
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn) {
    (void)fmuResourceLocation, (void)visible;
    if (!functions) return NULL;
    if (!instanceName || !instanceName[0]) {
        log_early(functions, "?", "%s: instanceName is missing", "fmi2Instantiate");
        return NULL;
    }
    if (fmuType != fmi2CoSimulation) {
        log_early(functions, instanceName, "%s: " MIMIC_MODEL_IDENTIFIER
                  " supports Co-Simulation only", "fmi2Instantiate");
        return NULL;
    }
    if (!fmuGUID || strcmp(fmuGUID, MIMIC_TOKEN) != 0) {
        log_early(functions, instanceName,
                  "fmi2Instantiate: fmuGUID \"%s\" does not match the guid of "
                  MIMIC_MODEL_IDENTIFIER " (" MIMIC_TOKEN ")",
                  fmuGUID ? fmuGUID : "(null)");
        return NULL;
    }
    Instance *inst = calloc(1, sizeof(Instance));
    if (inst) inst->name = malloc(strlen(instanceName) + 1);
    if (inst && inst->name) inst->m = mimic_model_new();
    if (!inst || !inst->name || !inst->m) {
        if (inst) free(inst->name);
        free(inst);
        log_early(functions, instanceName, "%s: out of memory", "fmi2Instantiate");
        return NULL;
    }
    strcpy(inst->name, instanceName);
    inst->logger = functions->logger;
    inst->env = functions->componentEnvironment;
    inst->debug_categories = loggingOn ? ALL_CATEGORIES : 0;
    inst->mode = M_INSTANTIATED;
    inst->ctx.host = inst;
    return inst;
}

void fmi2FreeInstance(fmi2Component c) {
    Instance *inst = c;
    if (!inst) return;
    mimic_model_free(inst->m);
    free(inst->name);
    free(inst);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined,
                               fmi2Real stopTime) {
    Instance *inst = c;
    (void)toleranceDefined, (void)tolerance;
    if (!inst) return fmi2Error;
    if (!allowed(inst, "fmi2SetupExperiment", IN(M_INSTANTIATED))) return fmi2Error;
    if (!isfinite(startTime) || (stopTimeDefined && !(stopTime >= startTime))) {
        LOG_ERR(inst, "fmi2SetupExperiment: bad startTime %.17g / stopTime %.17g", startTime,
                stopTime);
        return fmi2Error;
    }
    inst->start_time = startTime;
    inst->stop_time_defined = stopTimeDefined != fmi2False;
    inst->stop_time = stopTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    Instance *inst = c;
    if (!inst) return fmi2Error;
    if (!allowed(inst, "fmi2EnterInitializationMode", IN(M_INSTANTIATED))) return fmi2Error;
    inst->ctx.time = inst->start_time;
    inst->mode = M_INITIALIZATION;
    inst->ctx.initializing = true;
    model_calculate(&inst->ctx, inst->m);
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Instance *inst = c;
    if (!inst) return fmi2Error;
    if (!allowed(inst, "fmi2ExitInitializationMode", IN(M_INITIALIZATION))) return fmi2Error;
    model_calculate(&inst->ctx, inst->m);
    inst->ctx.initializing = false;
    inst->mode = M_STEP;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c) {
    Instance *inst = c;
    if (!inst) return fmi2Error;
    if (!allowed(inst, "fmi2Terminate", IN(M_STEP) | IN(M_STEP_FAILED))) return fmi2Error;
    inst->mode = M_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
    Instance *inst = c;
    if (!inst) return fmi2Error;
    if (!allowed(inst, "fmi2Reset", ~IN(M_FATAL))) return fmi2Error;
    void *fresh = mimic_model_new();
    if (!fresh) return fail(inst, "%s: out of memory", "fmi2Reset");
    mimic_model_free(inst->m);
    inst->m = fresh;
    inst->mode = M_INSTANTIATED;
    inst->ctx.time = inst->start_time = 0;
    inst->ctx.initializing = false;
    inst->terminated = false;
    inst->stop_time_defined = false;
    return fmi2OK;
}

/* ---- Co-Simulation ----------------------------------------------------- */

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentCommunicationPoint) {
    Instance *inst = c;
    const double t = currentCommunicationPoint, h = communicationStepSize;
    (void)noSetFMUStatePriorToCurrentCommunicationPoint;
    if (!inst) return fmi2Error;
    if (!allowed(inst, "fmi2DoStep", IN(M_STEP))) return fmi2Error;
    const double tol = 1e-9 * fmax(1.0, fabs(t));
    if (!(h > 0) || !isfinite(h)) {
        LOG_ERR(inst, "fmi2DoStep: communicationStepSize must be > 0 but is %.17g", h);
        return fmi2Error;
    }
    if (!(fabs(t - inst->ctx.time) <= tol)) {
        LOG_ERR(inst, "fmi2DoStep: currentCommunicationPoint %.17g does not match the FMU's "
                "time %.17g", t, inst->ctx.time);
        return fmi2Error;
    }
    if (inst->stop_time_defined && t + h > inst->stop_time + tol) {
        LOG_ERR(inst, "fmi2DoStep: the step to %.17g goes past stopTime %.17g", t + h,
                inst->stop_time);
        return fmi2Error;
    }
    inst->ctx.time = t;
    double reached = t + h;
    switch (model_step(&inst->ctx, inst->m, h, &reached)) {
    case STEP_OK:
        inst->ctx.time = t + h;
        break;
    case STEP_TERMINATE: /* stop at `reached`, report it via the status functions */
        inst->ctx.time = reached;
        inst->terminated = true;
        inst->mode = M_STEP_FAILED;
        model_calculate(&inst->ctx, inst->m);
        return fmi2Discard;
    case STEP_EARLY_RETURN: /* cannot happen: early_return_allowed is false in FMI 2 */
    case STEP_ERROR:
        inst->mode = M_ERROR;
        return fmi2Error;
    case STEP_FATAL:
        inst->mode = M_FATAL;
        return fmi2Fatal;
    }
    model_calculate(&inst->ctx, inst->m);
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component c) {
    Instance *inst = c;
    if (!inst) return fmi2Error;
    return fail(inst, "%s: not supported (fmi2DoStep never returns fmi2Pending)",
                "fmi2CancelStep");
}

/* A status the slave cannot give is answered with fmi2Discard (FMI 2.0, 4.2.3). */
static fmi2Status status_check(Instance *inst, const char *fn, const void *value) {
    if (!inst) return fmi2Error;
    if (!allowed(inst, fn, STATUS_MODES)) return fmi2Error;
    if (!value) return fail(inst, "%s: value is NULL", fn);
    return fmi2OK;
}

static fmi2Status not_available(Instance *inst, const char *fn, fmi2StatusKind s) {
    mimic_log(&inst->ctx, LOG_WARNING, NULL, "%s: status kind %d is not available", fn, (int)s);
    return fmi2Discard;
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
    fmi2Status st = status_check(c, "fmi2GetStatus", value);
    return st != fmi2OK ? st : not_available(c, "fmi2GetStatus", s);
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    Instance *inst = c;
    fmi2Status st = status_check(inst, "fmi2GetRealStatus", value);
    if (st != fmi2OK) return st;
    if (s != fmi2LastSuccessfulTime) return not_available(inst, "fmi2GetRealStatus", s);
    *value = inst->ctx.time;
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value) {
    fmi2Status st = status_check(c, "fmi2GetIntegerStatus", value);
    return st != fmi2OK ? st : not_available(c, "fmi2GetIntegerStatus", s);
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
    Instance *inst = c;
    fmi2Status st = status_check(inst, "fmi2GetBooleanStatus", value);
    if (st != fmi2OK) return st;
    if (s != fmi2Terminated) return not_available(inst, "fmi2GetBooleanStatus", s);
    *value = inst->terminated ? fmi2True : fmi2False;
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) {
    fmi2Status st = status_check(c, "fmi2GetStringStatus", value);
    return st != fmi2OK ? st : not_available(c, "fmi2GetStringStatus", s);
}

/* ---- FMU state --------------------------------------------------------- */

static bool can_state(Instance *inst, const char *fn, bool serialize) {
    if (serialize ? MIMIC_CAN_SERIALIZE : MIMIC_CAN_GET_SET_STATE) return true;
    LOG_ERR(inst, "%s: not supported (%s=\"false\")", fn,
            serialize ? "canSerializeFMUstate" : "canGetAndSetFMUstate");
    return false;
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    Instance *inst = c;
    if (!inst) return fmi2Error;
    if (!can_state(inst, "fmi2GetFMUstate", false) ||
        !allowed(inst, "fmi2GetFMUstate", STATE_MODES))
        return fmi2Error;
    if (!FMUstate) return fail(inst, "%s: FMUstate is NULL", "fmi2GetFMUstate");
    uint32_t flags = (inst->terminated ? FLAG_TERMINATED : 0) |
                     (inst->ctx.initializing ? FLAG_INITIALIZING : 0);
    Snapshot *s = mimic_snapshot_new(inst->ctx.time, (int32_t)inst->mode, flags, inst->m);
    if (!s) return fail(inst, "%s: out of memory", "fmi2GetFMUstate");
    mimic_snapshot_free(*FMUstate);
    *FMUstate = s;
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
    Instance *inst = c;
    const Snapshot *s = FMUstate;
    if (!inst) return fmi2Error;
    if (!can_state(inst, "fmi2SetFMUstate", false) ||
        !allowed(inst, "fmi2SetFMUstate", STATE_MODES | IN(M_ERROR)))
        return fmi2Error;
    if (!s) return fail(inst, "%s: FMUstate is NULL", "fmi2SetFMUstate");
    void *m = mimic_model_clone(s->m);
    if (!m) return fail(inst, "%s: out of memory", "fmi2SetFMUstate");
    mimic_model_free(inst->m);
    inst->m = m;
    inst->ctx.time = s->time;
    inst->mode = (Mode)s->mode;
    inst->terminated = (s->flags & FLAG_TERMINATED) != 0;
    inst->ctx.initializing = (s->flags & FLAG_INITIALIZING) != 0;
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    Instance *inst = c;
    if (!inst) return fmi2Error;
    if (!can_state(inst, "fmi2FreeFMUstate", false)) return fmi2Error;
    if (FMUstate) {
        mimic_snapshot_free(*FMUstate);
        *FMUstate = NULL;
    }
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size) {
    Instance *inst = c;
    if (!inst) return fmi2Error;
    if (!can_state(inst, "fmi2SerializedFMUstateSize", true)) return fmi2Error;
    if (!FMUstate || !size)
        return fail(inst, "%s: FMUstate or size is NULL", "fmi2SerializedFMUstateSize");
    *size = mimic_serialized_size(FMUstate);
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate,
                                 fmi2Byte serializedState[], size_t size) {
    Instance *inst = c;
    if (!inst) return fmi2Error;
    if (!can_state(inst, "fmi2SerializeFMUstate", true)) return fmi2Error;
    if (!FMUstate || !serializedState)
        return fail(inst, "%s: FMUstate or serializedState is NULL", "fmi2SerializeFMUstate");
    size_t need = mimic_serialized_size(FMUstate);
    if (size != need) {
        LOG_ERR(inst, "fmi2SerializeFMUstate: size is %zu but the state needs %zu bytes", size,
                need);
        return fmi2Error;
    }
    mimic_serialize(FMUstate, (uint8_t *)serializedState);
    return fmi2OK;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate *FMUstate) {
    Instance *inst = c;
    const char *why = "";
    if (!inst) return fmi2Error;
    if (!can_state(inst, "fmi2DeSerializeFMUstate", true)) return fmi2Error;
    if (!serializedState || !FMUstate)
        return fail(inst, "%s: serializedState or FMUstate is NULL", "fmi2DeSerializeFMUstate");
    Snapshot *s = mimic_deserialize((const uint8_t *)serializedState, size, &why);
    if (!s) {
        LOG_ERR(inst, "fmi2DeSerializeFMUstate: %s", why);
        return fmi2Error;
    }
    mimic_snapshot_free(*FMUstate);
    *FMUstate = s;
    return fmi2OK;
}

/* ---- everything the test FMUs do not support --------------------------- */

#define UNSUPPORTED(c, fn, why)                                        \
    do {                                                               \
        if (!(c)) return fmi2Error;                                    \
        LOG_ERR((Instance *)(c), "%s: not supported (%s)", fn, why);   \
        return fmi2Error;                                              \
    } while (0)
#define ME_ONLY "Model Exchange only"

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[],
                                        size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[]) {
    (void)vUnknown_ref, (void)nUnknown, (void)vKnown_ref, (void)nKnown, (void)dvKnown,
        (void)dvUnknown;
    UNSUPPORTED(c, "fmi2GetDirectionalDerivative", "providesDirectionalDerivative=\"false\"");
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    (void)vr, (void)nvr, (void)order, (void)value;
    UNSUPPORTED(c, "fmi2SetRealInputDerivatives", "canInterpolateInputs=\"false\"");
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                        size_t nvr, const fmi2Integer order[], fmi2Real value[]) {
    (void)vr, (void)nvr, (void)order, (void)value;
    UNSUPPORTED(c, "fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder=\"0\"");
}
fmi2Status fmi2EnterEventMode(fmi2Component c) { UNSUPPORTED(c, "fmi2EnterEventMode", ME_ONLY); }
fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *eventInfo) {
    (void)eventInfo;
    UNSUPPORTED(c, "fmi2NewDiscreteStates", ME_ONLY);
}
fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) {
    UNSUPPORTED(c, "fmi2EnterContinuousTimeMode", ME_ONLY);
}
fmi2Status fmi2CompletedIntegratorStep(fmi2Component c,
                                       fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode,
                                       fmi2Boolean *terminateSimulation) {
    (void)noSetFMUStatePriorToCurrentPoint, (void)enterEventMode, (void)terminateSimulation;
    UNSUPPORTED(c, "fmi2CompletedIntegratorStep", ME_ONLY);
}
fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time) {
    (void)time;
    UNSUPPORTED(c, "fmi2SetTime", ME_ONLY);
}
fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
    (void)x, (void)nx;
    UNSUPPORTED(c, "fmi2SetContinuousStates", ME_ONLY);
}
fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx) {
    (void)derivatives, (void)nx;
    UNSUPPORTED(c, "fmi2GetDerivatives", ME_ONLY);
}
fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni) {
    (void)eventIndicators, (void)ni;
    UNSUPPORTED(c, "fmi2GetEventIndicators", ME_ONLY);
}
fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    (void)x, (void)nx;
    UNSUPPORTED(c, "fmi2GetContinuousStates", ME_ONLY);
}
fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx) {
    (void)x_nominal, (void)nx;
    UNSUPPORTED(c, "fmi2GetNominalsOfContinuousStates", ME_ONLY);
}
