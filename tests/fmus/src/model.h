/*
 * model.h -- the interface between a test model (one file in src/models/: equations
 * and variable table only) and the FMI layer it is linked with (common3.c for
 * FMI 3.0, common2.c for FMI 2.0; both use common.c).
 *
 * A model keeps all of its values in one plain struct. The variable table
 * says, for each value reference, where in that struct the value lives, its
 * type, its role (which decides when it may be set) and how many elements it
 * has. The FMI layer does all the checking (state machine, value references,
 * types, sizes) and calls the three model functions below.
 */
#ifndef MIMIC_MODEL_H
#define MIMIC_MODEL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* Storage type of a variable inside the model struct:
 * FLOAT32 float, FLOAT64 double, INTn/UINTn the <stdint.h> type, BOOLEAN bool,
 * STRING char* (owned by the FMU, never NULL), BINARY Bytes (owned),
 * ENUM int64_t (FMI 3 accesses it with Int64, FMI 2 with Integer). */
typedef enum {
    VT_FLOAT32, VT_FLOAT64, VT_INT8, VT_UINT8, VT_INT16, VT_UINT16, VT_INT32,
    VT_UINT32, VT_INT64, VT_UINT64, VT_BOOLEAN, VT_STRING, VT_BINARY, VT_ENUM
} VarType;

typedef enum {
    ROLE_INDEPENDENT, /* "time": read-only, its value is the FMU's time       */
    ROLE_PARAMETER,   /* fixed parameter: set before/in Initialization Mode   */
    ROLE_TUNABLE,     /* tunable parameter: may also be set in Step Mode      */
    ROLE_INPUT,       /* input: may be set in every mode before termination   */
    ROLE_OUTPUT,      /* calculated output: never set by the importer         */
    ROLE_STATE_OUTPUT /* output with initial="exact" (a state): set before/in
                         Initialization Mode only                              */
} VarRole;

typedef struct {
    uint32_t vr;
    const char *name;
    VarType type;
    VarRole role;
    size_t offset; /* offsetof(model struct, field) */
    size_t count;  /* 1 for scalars, number of elements for arrays */
} VarDef;

typedef struct {
    uint8_t *data; /* owned copy, NULL when size == 0 */
    size_t size;
} Bytes;

typedef enum { LOG_INFO, LOG_WARNING, LOG_ERROR, LOG_FATAL } LogLevel;

/* What a model may know about the instance it runs in. */
typedef struct {
    double time;               /* the FMU's current time                      */
    bool initializing;         /* true in Initialization Mode                 */
    bool early_return_allowed; /* FMI 3 earlyReturnAllowed (false in FMI 2)   */
    void *host;                /* the FMI layer's instance (for mimic_log)    */
} ModelCtx;

typedef enum {
    STEP_OK,           /* reached currentCommunicationPoint + h               */
    STEP_EARLY_RETURN, /* stopped at *t_reached (only if early_return_allowed) */
    STEP_TERMINATE,    /* stopped at *t_reached and asks to end the simulation */
    STEP_ERROR,        /* the step failed (the model has logged why)           */
    STEP_FATAL         /* the step failed irrecoverably                        */
} StepResult;

/* ---- provided by the FMI layer ---------------------------------------- */

/* Log through the importer's callback. category NULL picks the default one
 * for the level (logEvents, logStatusWarning, logStatusError, logStatusFatal).
 * LOG_INFO messages are only sent when debug logging is on. */
void mimic_log(const ModelCtx *ctx, LogLevel level, const char *category, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

/* Replace an owned string / byte buffer by a copy of src (false: no memory). */
bool mimic_set_string(char **dst, const char *src);
bool mimic_set_bytes(Bytes *dst, const uint8_t *src, size_t size);

/* ---- provided by each model ------------------------------------------- */

extern const VarDef model_vars[];
extern const size_t model_nvars;
extern const size_t model_size; /* sizeof(the model struct) */

/* Give every variable its start value (m is zeroed memory of model_size). */
void model_start(void *m);

/* Compute calculated outputs from inputs, parameters and ctx->time. Called on
 * entering and leaving Initialization Mode, after every successful set and
 * after every step. */
void model_calculate(const ModelCtx *ctx, void *m);

/* Advance from ctx->time by h. *t_reached is preset to ctx->time + h; a model
 * returning STEP_EARLY_RETURN or STEP_TERMINATE sets it to where it stopped. */
StepResult model_step(const ModelCtx *ctx, void *m, double h, double *t_reached);

/* ---- helpers for writing the variable table --------------------------- */

#define TIME_VAR(vr) {(vr), "time", VT_FLOAT64, ROLE_INDEPENDENT, 0, 1}
#define VAR(vr, name, type, role, field) {(vr), (name), (type), (role), offsetof(Model, field), 1}
#define ARRAY(vr, name, type, role, field, n) \
    {(vr), (name), (type), (role), offsetof(Model, field), (n)}
#define MODEL_TABLE_END                                                      \
    const size_t model_nvars = sizeof(model_vars) / sizeof(model_vars[0]); \
    const size_t model_size = sizeof(Model);

#endif /* MIMIC_MODEL_H */
