/*
 * Dahlquist test equation (Dahlquist3, Dahlquist2, Stateless3, Stateless2):
 *
 *     x' = -k x,   x(t0) = x0
 *
 * integrated with ONE explicit Euler step per communication step h:
 *
 *     x <- x + h * (-k x)      so after n steps of h:  x = x0 (1 - k h)^n
 */
#include "../model.h"

typedef struct {
    double x, k, x0;
} Model;

const VarDef model_vars[] = {
    TIME_VAR(0),
    VAR(1, "x", VT_FLOAT64, ROLE_OUTPUT, x),
    VAR(2, "k", VT_FLOAT64, ROLE_PARAMETER, k),
    VAR(3, "x0", VT_FLOAT64, ROLE_PARAMETER, x0),
};
MODEL_TABLE_END

void model_start(void *p) {
    Model *m = p;
    m->k = 1.0;
    m->x0 = 1.0;
    m->x = m->x0;
}

void model_calculate(const ModelCtx *ctx, void *p) {
    Model *m = p;
    if (ctx->initializing) m->x = m->x0; /* x is the state; it starts at x0 */
}

StepResult model_step(const ModelCtx *ctx, void *p, double h, double *t_reached) {
    Model *m = p;
    (void)ctx, (void)t_reached;
    m->x += h * (-m->k * m->x);
    return STEP_OK;
}
