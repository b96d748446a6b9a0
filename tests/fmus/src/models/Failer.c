/*
 * Failer (Failer3):
 *
 *     x = time
 *
 * The step that reaches the parameter t_fail fails: it logs
 * "Failer3: simulated failure at t=<t_fail>" (category logStatusError) and
 * returns fmi3Error, or fmi3Fatal when the parameter `fatal` is true.
 */
#include <math.h>

#include "../model.h"

typedef struct {
    double x, t_fail;
    bool fatal;
} Model;

const VarDef model_vars[] = {
    TIME_VAR(0),
    VAR(1, "x", VT_FLOAT64, ROLE_OUTPUT, x),
    VAR(2, "t_fail", VT_FLOAT64, ROLE_PARAMETER, t_fail),
    VAR(3, "fatal", VT_BOOLEAN, ROLE_PARAMETER, fatal),
};
MODEL_TABLE_END

void model_start(void *p) { ((Model *)p)->t_fail = 0.5; }

void model_calculate(const ModelCtx *ctx, void *p) { ((Model *)p)->x = ctx->time; }

StepResult model_step(const ModelCtx *ctx, void *p, double h, double *t_reached) {
    Model *m = p;
    (void)t_reached;
    if (ctx->time + h < m->t_fail - 1e-9 * fmax(1.0, fabs(m->t_fail))) return STEP_OK;
    mimic_log(ctx, m->fatal ? LOG_FATAL : LOG_ERROR, "logStatusError",
              MIMIC_MODEL_IDENTIFIER ": simulated failure at t=%g", m->t_fail);
    return m->fatal ? STEP_FATAL : STEP_ERROR;
}
