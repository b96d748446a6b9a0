/*
 * Mass 1 of the split two-mass oscillator (MsdMass3, MsdMass2): mimic's built-in
 * unit `msd_mass` (engine/cosim/src/reference/msd.rs), bit for bit:
 *
 *     m x'' = -k x - c x' + F          (input F, outputs x, v = x')
 *
 * x and v are the state (initial="calculated": x = x0, v = v0 in Initialization
 * Mode). Each communication step is `substeps` classic RK4 steps of
 * h = communicationStepSize / substeps with F held constant. The floating-point
 * operations are those of msd.rs, in the same order (no FMA: -ffp-contract=off).
 * Like the Rust unit, substeps = 0 means 1; m <= 0 or substeps < 0 (which
 * msd.rs rejects when the unit is built) fail the first step with an error.
 */
#include "../model.h"

typedef struct {
    double m, k, c, F, x, v, x0, v0;
    int32_t substeps;
} Model;

/* Value references as in `mimic describe msd_mass` (time is its last variable);
 * x0, v0 and substeps, build parameters of the Rust unit, come after. */
const VarDef model_vars[] = {
    VAR(0, "m", VT_FLOAT64, ROLE_PARAMETER, m),
    VAR(1, "k", VT_FLOAT64, ROLE_PARAMETER, k),
    VAR(2, "c", VT_FLOAT64, ROLE_PARAMETER, c),
    VAR(3, "F", VT_FLOAT64, ROLE_INPUT, F),
    VAR(4, "x", VT_FLOAT64, ROLE_OUTPUT, x),
    VAR(5, "v", VT_FLOAT64, ROLE_OUTPUT, v),
    TIME_VAR(6),
    VAR(7, "x0", VT_FLOAT64, ROLE_PARAMETER, x0),
    VAR(8, "v0", VT_FLOAT64, ROLE_PARAMETER, v0),
    VAR(9, "substeps", VT_INT32, ROLE_PARAMETER, substeps),
};
MODEL_TABLE_END

void model_start(void *p) {
    Model *m = p;
    m->m = 1.0;
    m->k = 10.0;
    m->c = 0.1;
    m->F = 0.0;
    m->x0 = 1.0;
    m->v0 = 0.0;
    m->substeps = 10;
    m->x = m->x0;
    m->v = m->v0;
}

void model_calculate(const ModelCtx *ctx, void *p) {
    Model *m = p;
    if (ctx->initializing) { /* the state starts at x0, v0 */
        m->x = m->x0;
        m->v = m->v0;
    }
}

/* x'' = a(x, v), as the closure in MsdMass::do_step. */
static double accel(const Model *m, double f, double x, double v) {
    return (-m->k * x - m->c * v + f) / m->m;
}

/* One RK4 step of x'' = a(x, v): fn rk4 of msd.rs, term by term. */
static void rk4(const Model *m, double f, double *px, double *pv, double h) {
    const double x = *px, v = *pv;
    const double k1x = v, k1v = accel(m, f, x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = accel(m, f, x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = accel(m, f, x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = accel(m, f, x + h * k3x, v + h * k3v);
    *px = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    *pv = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
}

StepResult model_step(const ModelCtx *ctx, void *p, double step, double *t_reached) {
    Model *m = p;
    (void)t_reached;
    if (!(m->m > 0.0) || m->substeps < 0) {
        mimic_log(ctx, LOG_ERROR, NULL, MIMIC_MODEL_IDENTIFIER ": m must be > 0 and substeps >= 0 "
                  "(m = %g, substeps = %d)", m->m, (int)m->substeps);
        return STEP_ERROR;
    }
    const int32_t n = m->substeps > 1 ? m->substeps : 1;
    const double f = m->F, h = step / (double)n;
    double x = m->x, v = m->v;
    for (int32_t i = 0; i < n; i++) rk4(m, f, &x, &v, h);
    m->x = x;
    m->v = v;
    return STEP_OK;
}
