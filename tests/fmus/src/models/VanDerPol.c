/*
 * Van der Pol oscillator (VanDerPol3, VanDerPol2):
 *
 *     x0' = x1
 *     x1' = mu (1 - x0^2) x1 - x0
 *
 * Each communication step h is made of 10 classic fixed-step RK4 steps of h/10.
 */
#include "../model.h"

typedef struct {
    double x0, x1, mu;
} Model;

const VarDef model_vars[] = {
    TIME_VAR(0),
    VAR(1, "x0", VT_FLOAT64, ROLE_STATE_OUTPUT, x0),
    VAR(2, "x1", VT_FLOAT64, ROLE_STATE_OUTPUT, x1),
    VAR(3, "mu", VT_FLOAT64, ROLE_PARAMETER, mu),
};
MODEL_TABLE_END

void model_start(void *p) {
    Model *m = p;
    m->x0 = 2.0;
    m->x1 = 0.0;
    m->mu = 1.0;
}

void model_calculate(const ModelCtx *ctx, void *p) { (void)ctx, (void)p; }

static void f(double mu, const double x[2], double dx[2]) {
    dx[0] = x[1];
    dx[1] = mu * (1.0 - x[0] * x[0]) * x[1] - x[0];
}

StepResult model_step(const ModelCtx *ctx, void *p, double h, double *t_reached) {
    Model *m = p;
    (void)ctx, (void)t_reached;
    const double dt = h / 10.0;
    double x[2] = {m->x0, m->x1}, k1[2], k2[2], k3[2], k4[2], y[2];
    for (int n = 0; n < 10; n++) {
        f(m->mu, x, k1);
        for (int i = 0; i < 2; i++) y[i] = x[i] + 0.5 * dt * k1[i];
        f(m->mu, y, k2);
        for (int i = 0; i < 2; i++) y[i] = x[i] + 0.5 * dt * k2[i];
        f(m->mu, y, k3);
        for (int i = 0; i < 2; i++) y[i] = x[i] + dt * k3[i];
        f(m->mu, y, k4);
        for (int i = 0; i < 2; i++) x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    m->x0 = x[0];
    m->x1 = x[1];
    return STEP_OK;
}
