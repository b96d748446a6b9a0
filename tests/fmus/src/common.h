/*
 * common.h -- helpers shared by the FMI 2.0 and FMI 3.0 layers (common.c):
 * variable lookup, owned strings/binaries, deep copies and (de)serialization
 * of the model struct for the FMU-state functions.
 *
 * Build-time identity (passed as -D by build.py, read from the FMU's own
 * modelDescription.xml so the two cannot disagree):
 *   MIMIC_MODEL_IDENTIFIER  "Dahlquist3"
 *   MIMIC_TOKEN             instantiationToken (FMI 3) / guid (FMI 2)
 *   MIMIC_CAN_GET_SET_STATE 0/1  canGetAndSetFMUState / canGetAndSetFMUstate
 *   MIMIC_CAN_SERIALIZE     0/1  canSerializeFMUState / canSerializeFMUstate
 */
#ifndef MIMIC_COMMON_H
#define MIMIC_COMMON_H

#include <stdarg.h>

#include "model.h"

#ifndef MIMIC_MODEL_IDENTIFIER
#error "build with -DMIMIC_MODEL_IDENTIFIER=\"...\" (see build.py)"
#endif
#ifndef MIMIC_TOKEN
#error "build with -DMIMIC_TOKEN=\"...\" (see build.py)"
#endif
#ifndef MIMIC_CAN_GET_SET_STATE
#define MIMIC_CAN_GET_SET_STATE 0
#endif
#ifndef MIMIC_CAN_SERIALIZE
#define MIMIC_CAN_SERIALIZE 0
#endif

/* When a variable may be set (the layers map their modes onto these). */
typedef enum { PHASE_INSTANTIATED, PHASE_INITIALIZATION, PHASE_STEP, PHASE_OTHER } Phase;

const VarDef *mimic_find(uint32_t vr);
void *mimic_field(void *m, const VarDef *v);
bool mimic_settable(const VarDef *v, Phase phase);
const char *mimic_type_name(VarType t); /* FMI 3 spelling: "Float64", ... */
const char *mimic_role_name(VarRole r);

void *mimic_model_new(void); /* zeroed + model_start; NULL without memory */
void mimic_model_free(void *m);
void *mimic_model_clone(const void *m);

/* An FMU state: the model struct plus what the layer needs to resume. */
typedef struct {
    double time;
    int32_t mode;
    uint32_t flags;
    void *m;
} Snapshot;

Snapshot *mimic_snapshot_new(double time, int32_t mode, uint32_t flags, const void *m);
void mimic_snapshot_free(Snapshot *s);
size_t mimic_serialized_size(const Snapshot *s);
void mimic_serialize(const Snapshot *s, uint8_t *out); /* writes exactly the size above */
Snapshot *mimic_deserialize(const uint8_t *in, size_t size, const char **why);

/* vsnprintf into buf (always terminated). */
void mimic_vformat(char *buf, size_t n, const char *fmt, va_list ap);

#endif /* MIMIC_COMMON_H */
