/*
 * Mass 2 of the split two-mass oscillator with the coupling (MsdCoupled3,
 * MsdCoupled2): mimic's built-in unit `msd_coupled`
 * (engine/cosim/src/reference/msd.rs), bit for bit:
 *
 *     m x'' = -k x - c x' - F,   F = kc (x - x_in) + cc (x' - v_in)
 *
 * inputs x_in, v_in (position and velocity of mass 1), outputs F (the coupling
 * force on mass 1, direct feedthrough from x_in, v_in), x, v (the state,
 * initial="calculated": x = x0, v = v0 in Initialization Mode).
 *
 * As in msd.rs, F = kc (x - x_in) + cc (v - v_in) is recomputed from the current
 * state and inputs at initialization, after every set and after every step
 * (model_calculate). Each communication step is `substeps` classic RK4 steps of
 * h = communicationStepSize / substeps with x_in, v_in held constant, with the
 * floating-point operations of msd.rs in the same order (no FMA). Like the Rust
 * unit, substeps = 0 means 1; m <= 0 or substeps < 0 (which msd.rs rejects when
 * the unit is built) fail the first step with an error.
 */
#include "../model.h"

typedef struct {
    double m, k, c, kc, cc, x_in, v_in, F, x, v, x0, v0;
    int32_t substeps;
} Model;

/* Value references as in `mimic describe msd_coupled` (time is its last variable);
 * x0, v0 and substeps, build parameters of the Rust unit, come after. */
const VarDef model_vars[] = {
    VAR(0, "m", VT_FLOAT64, ROLE_PARAMETER, m),
    VAR(1, "k", VT_FLOAT64, ROLE_PARAMETER, k),
    VAR(2, "c", VT_FLOAT64, ROLE_PARAMETER, c),
    VAR(3, "kc", VT_FLOAT64, ROLE_PARAMETER, kc),
    VAR(4, "cc", VT_FLOAT64, ROLE_PARAMETER, cc),
    VAR(5, "x_in", VT_FLOAT64, ROLE_INPUT, x_in),
    VAR(6, "v_in", VT_FLOAT64, ROLE_INPUT, v_in),
    VAR(7, "F", VT_FLOAT64, ROLE_OUTPUT, F),
    VAR(8, "x", VT_FLOAT64, ROLE_OUTPUT, x),
    VAR(9, "v", VT_FLOAT64, ROLE_OUTPUT, v),
    TIME_VAR(10),
    VAR(11, "x0", VT_FLOAT64, ROLE_PARAMETER, x0),
    VAR(12, "v0", VT_FLOAT64, ROLE_PARAMETER, v0),
    VAR(13, "substeps", VT_INT32, ROLE_PARAMETER, substeps),
};
MODEL_TABLE_END

/* MsdCoupled::update_force */
static void update_force(Model *m) { m->F = m->kc * (m->x - m->x_in) + m->cc * (m->v - m->v_in); }

void model_start(void *p) {
    Model *m = p;
    m->m = 1.0;
    m->k = 10.0;
    m->c = 0.1;
    m->kc = 100.0;
    m->cc = 1.0;
    m->x_in = 0.0;
    m->v_in = 0.0;
    m->x0 = 0.0;
    m->v0 = 0.0;
    m->substeps = 10;
    m->x = m->x0;
    m->v = m->v0;
    update_force(m);
}

void model_calculate(const ModelCtx *ctx, void *p) {
    Model *m = p;
    if (ctx->initializing) { /* the state starts at x0, v0 */
        m->x = m->x0;
        m->v = m->v0;
    }
    update_force(m);
}

/* x'' = a(x, v), as the closure in MsdCoupled::do_step (x1, v1: the held inputs). */
static double accel(const Model *m, double x1, double v1, double x, double v) {
    return (-m->k * x - m->c * v - m->kc * (x - x1) - m->cc * (v - v1)) / m->m;
}

/* One RK4 step of x'' = a(x, v): fn rk4 of msd.rs, term by term. */
static void rk4(const Model *m, double x1, double v1, double *px, double *pv, double h) {
    const double x = *px, v = *pv;
    const double k1x = v, k1v = accel(m, x1, v1, x, v);
    const double k2x = v + 0.5 * h * k1v,
                 k2v = accel(m, x1, v1, x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v,
                 k3v = accel(m, x1, v1, x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = accel(m, x1, v1, x + h * k3x, v + h * k3v);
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
    const double x1 = m->x_in, v1 = m->v_in, h = step / (double)n;
    double x = m->x, v = m->v;
    for (int32_t i = 0; i < n; i++) rk4(m, x1, v1, &x, &v, h);
    m->x = x;
    m->v = v;
    return STEP_OK; /* the FMI layer calls model_calculate (update_force) after the step */
}
