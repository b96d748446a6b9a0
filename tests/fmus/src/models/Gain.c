/*
 * Gain (Gain3): a direct-feedthrough block
 *
 *     y = k u + c
 *
 * y is recomputed whenever u, k or c is set, so it is valid right after
 * fmi3SetFloat64 (no step needed); k and c are tunable parameters.
 */
#include "../model.h"

typedef struct {
    double u, y, k, c;
} Model;

const VarDef model_vars[] = {
    TIME_VAR(0),
    VAR(1, "u", VT_FLOAT64, ROLE_INPUT, u),
    VAR(2, "y", VT_FLOAT64, ROLE_OUTPUT, y),
    VAR(3, "k", VT_FLOAT64, ROLE_TUNABLE, k),
    VAR(4, "c", VT_FLOAT64, ROLE_TUNABLE, c),
};
MODEL_TABLE_END

void model_start(void *p) {
    Model *m = p;
    m->k = 2.0;
    m->c = 0.5;
    m->y = m->k * m->u + m->c;
}

void model_calculate(const ModelCtx *ctx, void *p) {
    Model *m = p;
    (void)ctx;
    m->y = m->k * m->u + m->c;
}

StepResult model_step(const ModelCtx *ctx, void *p, double h, double *t_reached) {
    (void)ctx, (void)p, (void)h, (void)t_reached;
    return STEP_OK; /* no state: y follows u (model_calculate runs after the step) */
}
