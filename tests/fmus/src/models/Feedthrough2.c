/*
 * Feedthrough (Feedthrough2): one input and one output of every FMI 2 type
 * (Real, Integer, Boolean, String, Enumeration). For every pair
 *
 *     <T>_out = <T>_in
 *
 * recomputed whenever an input is set. Strings are copied (owned by the FMU).
 */
#include "../model.h"

typedef struct {
    double r_in, r_out;
    int32_t i_in, i_out;
    bool b_in, b_out;
    char *s_in, *s_out;
    int64_t e_in, e_out;
} Model;

#define PAIR(vr, T, VT, field)                                  \
    VAR(vr, #T "_in", VT, ROLE_INPUT, field##_in),              \
    VAR((vr) + 1, #T "_out", VT, ROLE_OUTPUT, field##_out)

const VarDef model_vars[] = {
    TIME_VAR(0),
    PAIR(1, Real, VT_FLOAT64, r),
    PAIR(3, Integer, VT_INT32, i),
    PAIR(5, Boolean, VT_BOOLEAN, b),
    PAIR(7, String, VT_STRING, s),
    PAIR(9, Enumeration, VT_ENUM, e),
};
MODEL_TABLE_END

void model_calculate(const ModelCtx *ctx, void *p) {
    Model *m = p;
    (void)ctx;
    m->r_out = m->r_in;
    m->i_out = m->i_in;
    m->b_out = m->b_in;
    m->e_out = m->e_in;
    mimic_set_string(&m->s_out, m->s_in); /* on out of memory the old one stays */
}

void model_start(void *p) {
    Model *m = p;
    m->r_in = 1.7976931348623157e308; /* DBL_MAX */
    m->i_in = INT32_MIN;
    m->b_in = true;
    mimic_set_string(&m->s_in, "hello");
    m->e_in = 3;
    ModelCtx none = {0};
    model_calculate(&none, m);
}

StepResult model_step(const ModelCtx *ctx, void *p, double h, double *t_reached) {
    (void)ctx, (void)p, (void)h, (void)t_reached;
    return STEP_OK;
}
