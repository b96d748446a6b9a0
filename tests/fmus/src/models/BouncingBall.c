/*
 * Bouncing ball (BouncingBall3):
 *
 *     h' = v,  v' = -g          (flight, solved exactly:
 *                                h(t+s) = h + v s - g s^2 / 2,  v(t+s) = v - g s)
 *     at h = 0 with v < 0:  v <- -e v   (impact)
 *     if then v < V_MIN:    the ball rests, h = v = 0 from then on
 *
 * The impact time inside a step is the positive root of h + v s - g s^2/2 = 0.
 * With early return allowed (fmi3InstantiateCoSimulation earlyReturnAllowed)
 * the step stops at the impact (after the bounce) and reports it as
 * lastSuccessfulTime; otherwise all impacts are handled inside the step.
 */
#include <math.h>

#include "../model.h"

#define V_MIN 1e-3

typedef struct {
    double h, v, g, e;
    bool resting;
} Model;

const VarDef model_vars[] = {
    TIME_VAR(0),
    VAR(1, "h", VT_FLOAT64, ROLE_STATE_OUTPUT, h),
    VAR(2, "v", VT_FLOAT64, ROLE_STATE_OUTPUT, v),
    VAR(3, "g", VT_FLOAT64, ROLE_PARAMETER, g),
    VAR(4, "e", VT_FLOAT64, ROLE_PARAMETER, e),
};
MODEL_TABLE_END

void model_start(void *p) {
    Model *m = p;
    m->h = 1.0;
    m->v = 0.0;
    m->g = 9.81;
    m->e = 0.7;
}

void model_calculate(const ModelCtx *ctx, void *p) { (void)ctx, (void)p; }

/* Time until h reaches 0 (0: now, INFINITY: never). */
static double time_to_impact(double h, double v, double g) {
    if (h <= 0 && v <= 0) return 0;
    if (g <= 0) return INFINITY;
    double d = v * v + 2 * g * h;
    if (d < 0) return 0;
    double s = sqrt(d);
    return v > 0 ? (v + s) / g : 2 * h / (s - v); /* no cancellation either way */
}

static void fly(Model *m, double s) {
    m->h += m->v * s - 0.5 * m->g * s * s;
    m->v -= m->g * s;
}

StepResult model_step(const ModelCtx *ctx, void *p, double h, double *t_reached) {
    Model *m = p;
    const double t_start = ctx->time, t_end = t_start + h;
    const double eps = 1e-12 * fmax(1.0, fabs(t_end));
    double t = t_start;
    for (long bounces = 0; !m->resting; bounces++) {
        if (bounces > 1000000) {
            mimic_log(ctx, LOG_ERROR, NULL, "BouncingBall3: too many impacts in one step");
            return STEP_ERROR;
        }
        double s = time_to_impact(m->h, m->v, m->g);
        if (s > t_end - t) { /* no impact before the end of the step */
            fly(m, t_end - t);
            return STEP_OK;
        }
        fly(m, s);
        t += s;
        m->h = 0;
        m->v = -m->e * m->v;
        if (m->v < V_MIN) m->resting = true;
        if (ctx->early_return_allowed && t > t_start && t < t_end - eps) {
            if (m->resting) m->v = 0;
            *t_reached = t;
            return STEP_EARLY_RETURN;
        }
    }
    m->h = 0;
    m->v = 0;
    return STEP_OK;
}
