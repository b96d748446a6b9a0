/*
 * Terminator (Terminator3, Terminator2):
 *
 *     x = time
 *
 * A step that reaches or passes the parameter t_end stops at t_end and asks
 * to end the simulation: FMI 3 returns fmi3OK with terminateSimulation = true
 * and lastSuccessfulTime = t_end; FMI 2 returns fmi2Discard with
 * fmi2GetBooleanStatus(fmi2Terminated) = true and
 * fmi2GetRealStatus(fmi2LastSuccessfulTime) = t_end. Later steps are errors.
 */
#include <math.h>

#include "../model.h"

typedef struct {
    double x, t_end;
} Model;

const VarDef model_vars[] = {
    TIME_VAR(0),
    VAR(1, "x", VT_FLOAT64, ROLE_OUTPUT, x),
    VAR(2, "t_end", VT_FLOAT64, ROLE_PARAMETER, t_end),
};
MODEL_TABLE_END

void model_start(void *p) { ((Model *)p)->t_end = 0.35; }

void model_calculate(const ModelCtx *ctx, void *p) { ((Model *)p)->x = ctx->time; }

StepResult model_step(const ModelCtx *ctx, void *p, double h, double *t_reached) {
    Model *m = p;
    const double t_next = ctx->time + h;
    if (t_next < m->t_end - 1e-9 * fmax(1.0, fabs(m->t_end))) return STEP_OK;
    *t_reached = fmax(ctx->time, m->t_end);
    mimic_log(ctx, LOG_INFO, "logEvents", MIMIC_MODEL_IDENTIFIER ": terminating at t_end=%g",
              *t_reached);
    return STEP_TERMINATE;
}
