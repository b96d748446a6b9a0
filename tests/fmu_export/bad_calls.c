/* Bad input through the FMI 3.0 C API of an exported mimic FMU (tests/py/test_fmi_export.py).
 *
 *     bad_calls LIBRARY.so RESOURCE_DIR EMPTY_DIR TOKEN
 *
 * LIBRARY.so and RESOURCE_DIR come from `mimic export msd_mass` extracted to a directory;
 * EMPTY_DIR is a directory without mimic-unit.toml; TOKEN is the instantiationToken of the
 * FMU's modelDescription.xml. msd_mass's value references (checked by the test against the
 * description): m 0, k 1, c 2, F 3 (input), x 4, v 5 (outputs).
 *
 * Each case makes its own instance (FMI 3.0: after fmi3Error only a few calls are allowed),
 * makes one bad call and prints one line
 *
 *     CASE <name> status=<fmi3Status or NULL/PTR> log=<messages of the logger> stderr=<what the FMU wrote to stderr>
 *
 * (a call on a pointer that is not an instance has no logger, so its message goes to
 * stderr, which is captured here around each call). At the end a clean run on a fresh
 * instance must still work: "SURVIVED x=<x after 10 steps>". Exit status 0 unless the
 * driver itself failed. */
#include <fcntl.h>
#include <math.h>
#include <string.h>
#include <unistd.h>

#include "common.h"

enum { VR_M = 0, VR_F = 3, VR_X = 4 };

static Fmi3 f;
static const char *resources, *empty_dir, *token;
static char logbuf[4096];

static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    (void)env;
    (void)status;
    size_t used = strlen(logbuf);
    snprintf(logbuf + used, sizeof logbuf - used, "%s[%s] %s", used ? " | " : "", category ? category : "?", message ? message : "(null)");
}

/* ---- stderr capture around one call ---- */
static int saved_stderr = -1, pipe_fd[2];
static char errbuf[4096];

static void capture_begin(void) {
    fflush(stderr);
    if (pipe(pipe_fd) != 0) {
        perror("pipe");
        exit(2);
    }
    saved_stderr = dup(2);
    dup2(pipe_fd[1], 2);
    close(pipe_fd[1]);
}

static void capture_end(void) {
    fflush(stderr);
    dup2(saved_stderr, 2);
    close(saved_stderr);
    fcntl(pipe_fd[0], F_SETFL, O_NONBLOCK);
    ssize_t n = read(pipe_fd[0], errbuf, sizeof errbuf - 1);
    errbuf[n > 0 ? n : 0] = '\0';
    close(pipe_fd[0]);
    for (char *p = errbuf; *p; p++)
        if (*p == '\n') *p = (p[1] ? ' ' : '\0');
}

static void report(const char *name, const char *status) {
    printf("CASE %s status=%s log=%s stderr=%s\n", name, status, logbuf[0] ? logbuf : "-", errbuf[0] ? errbuf : "-");
    fflush(stdout);
}

/* A case: the bad call runs between BEGIN and END with the logger buffer cleared and stderr
 * captured, so that only its own messages are reported. */
#define BEGIN()               \
    do {                      \
        logbuf[0] = '\0';     \
        capture_begin();      \
    } while (0)
#define END_STATUS(name, s)                 \
    do {                                    \
        fmi3Status st_ = (s);               \
        capture_end();                      \
        char num_[16];                      \
        snprintf(num_, sizeof num_, "%d", (int)st_); \
        report(name, num_);                 \
    } while (0)

enum Phase { INSTANTIATED, INITIALIZATION, STEP };

static fmi3Instance mk(enum Phase phase) {
    fmi3Instance inst = f.fmi3InstantiateCoSimulation("bad", token, resources, false, false, false, false, NULL, 0, NULL, logger, NULL);
    if (!inst) {
        fprintf(stderr, "driver: instantiate failed: %s\n", logbuf);
        exit(2);
    }
    if (phase >= INITIALIZATION && f.fmi3EnterInitializationMode(inst, false, 0.0, 0.0, false, 0.0) != fmi3OK) exit(2);
    if (phase >= STEP && f.fmi3ExitInitializationMode(inst) != fmi3OK) exit(2);
    return inst;
}

static fmi3Status step(fmi3Instance inst, double t, double h) {
    bool ev, term, early;
    double last;
    return f.fmi3DoStep(inst, t, h, false, &ev, &term, &early, &last);
}

static void null_result(const char *name, fmi3Instance inst) {
    capture_end();
    report(name, inst ? "PTR" : "NULL");
    if (inst) f.fmi3FreeInstance(inst);
}

int main(int argc, char **argv) {
    if (argc != 5) {
        fprintf(stderr, "usage: %s LIBRARY.so RESOURCE_DIR EMPTY_DIR TOKEN\n", argv[0]);
        return 2;
    }
    fmi3_load(&f, argv[1]);
    resources = argv[2];
    empty_dir = argv[3];
    token = argv[4];
    const fmi3ValueReference vr_x = VR_X, vr_f = VR_F, vr_m = VR_M, vr_unknown = 999;
    double v[2] = {0.0, 0.0};

    /* ---- pointers that are not instances ---- */
    BEGIN();
    END_STATUS("null_instance_dostep", step(NULL, 0.0, 0.01));
    BEGIN();
    END_STATUS("null_instance_get", f.fmi3GetFloat64(NULL, &vr_x, 1, v, 1));
    {
        fmi3Instance inst = mk(STEP);
        f.fmi3FreeInstance(inst);
        BEGIN();
        END_STATUS("freed_instance", step(inst, 0.0, 0.01));
        BEGIN();
        f.fmi3FreeInstance(inst); /* void: only the message on stderr says it was refused */
        capture_end();
        report("freed_instance_free_again", "void");
    }
    BEGIN();
    END_STATUS("garbage_pointer", f.fmi3GetFloat64((fmi3Instance)(uintptr_t)0xdeadbeef0, &vr_x, 1, v, 1));
    {
        char junk[256];
        memset(junk, 0xa5, sizeof junk);
        BEGIN();
        END_STATUS("stack_pointer", f.fmi3ExitInitializationMode((fmi3Instance)junk));
    }

    /* ---- arrays and value references ---- */
    {
        fmi3Instance inst = mk(STEP);
        BEGIN();
        END_STATUS("null_vr_array", f.fmi3GetFloat64(inst, NULL, 1, v, 1));
        f.fmi3FreeInstance(inst);
    }
    {
        fmi3Instance inst = mk(STEP);
        BEGIN();
        END_STATUS("null_values_array", f.fmi3SetFloat64(inst, &vr_f, 1, NULL, 1));
        f.fmi3FreeInstance(inst);
    }
    {
        fmi3Instance inst = mk(STEP);
        BEGIN();
        END_STATUS("unknown_vr_get", f.fmi3GetFloat64(inst, &vr_unknown, 1, v, 1));
        f.fmi3FreeInstance(inst);
    }
    {
        fmi3Instance inst = mk(INSTANTIATED);
        BEGIN();
        END_STATUS("unknown_vr_set_instantiated", f.fmi3SetFloat64(inst, &vr_unknown, 1, v, 1));
        f.fmi3FreeInstance(inst);
    }
    {
        fmi3Instance inst = mk(STEP);
        BEGIN();
        END_STATUS("wrong_nvalues_get", f.fmi3GetFloat64(inst, &vr_x, 1, v, 2));
        f.fmi3FreeInstance(inst);
    }
    {
        fmi3Instance inst = mk(STEP);
        BEGIN();
        END_STATUS("wrong_nvalues_set", f.fmi3SetFloat64(inst, &vr_f, 1, v, 2));
        f.fmi3FreeInstance(inst);
    }
    {
        fmi3Instance inst = mk(INSTANTIATED);
        BEGIN();
        END_STATUS("wrong_nvalues_set_instantiated", f.fmi3SetFloat64(inst, &vr_f, 1, v, 2));
        f.fmi3FreeInstance(inst);
    }
    {
        fmi3Instance inst = mk(STEP);
        int64_t i = 1;
        BEGIN();
        END_STATUS("wrong_type_int64", f.fmi3SetInt64(inst, &vr_f, 1, &i, 1));
        f.fmi3FreeInstance(inst);
    }

    /* ---- calls out of order ---- */
    {
        fmi3Instance inst = mk(INITIALIZATION);
        BEGIN();
        END_STATUS("dostep_in_initialization", step(inst, 0.0, 0.01));
        f.fmi3FreeInstance(inst);
    }
    {
        fmi3Instance inst = mk(INSTANTIATED);
        BEGIN();
        END_STATUS("dostep_instantiated", step(inst, 0.0, 0.01));
        f.fmi3FreeInstance(inst);
    }
    {
        fmi3Instance inst = mk(INSTANTIATED);
        BEGIN();
        END_STATUS("get_while_instantiated", f.fmi3GetFloat64(inst, &vr_x, 1, v, 1));
        f.fmi3FreeInstance(inst);
    }
    {
        fmi3Instance inst = mk(STEP);
        BEGIN();
        END_STATUS("exit_initialization_twice", f.fmi3ExitInitializationMode(inst));
        f.fmi3FreeInstance(inst);
    }
    {
        fmi3Instance inst = mk(STEP);
        BEGIN();
        END_STATUS("enter_initialization_in_step", f.fmi3EnterInitializationMode(inst, false, 0.0, 0.0, false, 0.0));
        f.fmi3FreeInstance(inst);
    }
    {
        fmi3Instance inst = mk(STEP);
        f.fmi3Terminate(inst);
        BEGIN();
        END_STATUS("dostep_after_terminate", step(inst, 0.0, 0.01));
        f.fmi3FreeInstance(inst);
    }

    /* ---- values the unit refuses ---- */
    {
        fmi3Instance inst = mk(STEP);
        double nan = NAN;
        BEGIN();
        END_STATUS("nan_input", f.fmi3SetFloat64(inst, &vr_f, 1, &nan, 1));
        f.fmi3FreeInstance(inst);
    }
    {
        fmi3Instance inst = mk(INSTANTIATED);
        double nan = NAN;
        BEGIN();
        END_STATUS("nan_input_instantiated", f.fmi3SetFloat64(inst, &vr_f, 1, &nan, 1));
        f.fmi3FreeInstance(inst);
    }
    {
        fmi3Instance inst = mk(STEP);
        double m = 2.0;
        BEGIN();
        END_STATUS("parameter_in_step_mode", f.fmi3SetFloat64(inst, &vr_m, 1, &m, 1));
        f.fmi3FreeInstance(inst);
    }
    {
        fmi3Instance inst = mk(INSTANTIATED);
        double x = 0.5;
        BEGIN();
        END_STATUS("set_output", f.fmi3SetFloat64(inst, &vr_x, 1, &x, 1));
        f.fmi3FreeInstance(inst);
    }
    {
        fmi3Instance inst = mk(STEP);
        float x32 = 0.0f;
        BEGIN();
        END_STATUS("float32_get", f.fmi3GetFloat32(inst, &vr_x, 1, &x32, 1));
        f.fmi3FreeInstance(inst);
    }
    {
        fmi3Instance inst = mk(STEP);
        BEGIN();
        END_STATUS("zero_step_size", step(inst, 0.0, 0.0));
        f.fmi3FreeInstance(inst);
    }
    {
        fmi3Instance inst = mk(STEP);
        BEGIN();
        END_STATUS("nan_time", step(inst, NAN, 0.01));
        f.fmi3FreeInstance(inst);
    }
    {
        fmi3Instance inst = mk(STEP);
        BEGIN();
        END_STATUS("unsupported_event_mode", f.fmi3EnterEventMode(inst));
        f.fmi3FreeInstance(inst);
    }

    /* ---- FMU states ---- */
    {
        fmi3Instance a = mk(STEP), b = mk(STEP);
        fmi3FMUState sb = NULL;
        if (f.fmi3GetFMUState(b, &sb) != fmi3OK) return 2;
        BEGIN();
        END_STATUS("foreign_state_set", f.fmi3SetFMUState(a, sb));
        BEGIN();
        END_STATUS("foreign_state_free", f.fmi3FreeFMUState(a, &sb));
        /* b's own state is untouched by a's refusal */
        if (!sb || f.fmi3SetFMUState(b, sb) != fmi3OK || f.fmi3FreeFMUState(b, &sb) != fmi3OK || sb) return 2;
        f.fmi3FreeInstance(a);
        f.fmi3FreeInstance(b);
    }
    {
        fmi3Instance inst = mk(STEP);
        char junk[64];
        memset(junk, 0x5a, sizeof junk);
        BEGIN();
        END_STATUS("garbage_state", f.fmi3SetFMUState(inst, (fmi3FMUState)junk));
        f.fmi3FreeInstance(inst);
    }
    {
        fmi3Instance inst = mk(STEP);
        fmi3FMUState s = NULL;
        if (f.fmi3GetFMUState(inst, &s) != fmi3OK) return 2;
        if (f.fmi3Reset(inst) != fmi3OK) return 2;
        if (f.fmi3EnterInitializationMode(inst, false, 0.0, 0.0, false, 0.0) != fmi3OK) return 2;
        if (f.fmi3ExitInitializationMode(inst) != fmi3OK) return 2;
        fmi3FMUState fresh = NULL;
        if (f.fmi3GetFMUState(inst, &fresh) != fmi3OK) return 2;
        BEGIN();
        END_STATUS("state_from_before_reset", f.fmi3SetFMUState(inst, s));
        /* freeing the old state must not free the slot of the new one */
        if (f.fmi3FreeFMUState(inst, &s) != fmi3OK) return 2;
        fmi3FMUState newer = NULL;
        if (f.fmi3GetFMUState(inst, &newer) != fmi3OK) return 2;
        BEGIN();
        END_STATUS("state_after_reset_ok", f.fmi3SetFMUState(inst, fresh));
        f.fmi3FreeInstance(inst); /* frees fresh and newer */
    }
    {
        fmi3Instance inst = mk(STEP);
        const fmi3Byte junk[32] = {1, 2, 3};
        fmi3FMUState s = NULL;
        BEGIN();
        END_STATUS("deserialize_garbage", f.fmi3DeserializeFMUState(inst, junk, sizeof junk, &s));
        f.fmi3FreeInstance(inst);
    }

    /* ---- instantiation refused ---- */
    logbuf[0] = '\0';
    capture_begin();
    null_result("event_mode_used", f.fmi3InstantiateCoSimulation("bad", token, resources, false, false, true, false, NULL, 0, NULL, logger, NULL));
    logbuf[0] = '\0';
    capture_begin();
    null_result("no_mimic_unit_toml", f.fmi3InstantiateCoSimulation("bad", token, empty_dir, false, false, false, false, NULL, 0, NULL, logger, NULL));
    logbuf[0] = '\0';
    capture_begin();
    null_result("null_resource_path", f.fmi3InstantiateCoSimulation("bad", token, NULL, false, false, false, false, NULL, 0, NULL, logger, NULL));
    logbuf[0] = '\0';
    capture_begin();
    null_result("wrong_token", f.fmi3InstantiateCoSimulation("bad", "{not-this-fmu}", resources, false, false, false, false, NULL, 0, NULL, logger, NULL));

    /* ---- the process and the library still work ---- */
    {
        logbuf[0] = '\0';
        fmi3Instance inst = mk(STEP);
        for (int k = 0; k < 10; k++)
            if (step(inst, k * 10000000 / 1e9, 0.01) != fmi3OK) return 2;
        double x = 0.0;
        if (f.fmi3GetFloat64(inst, &vr_x, 1, &x, 1) != fmi3OK) return 2;
        if (f.fmi3Terminate(inst) != fmi3OK) return 2;
        f.fmi3FreeInstance(inst);
        printf("SURVIVED x=%.17g log=%s\n", x, logbuf[0] ? logbuf : "-");
    }
    return 0;
}
