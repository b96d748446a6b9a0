/* Instance lifecycle soak test for an exported mimic FMU (tests/py/test_fmi_export.py).
 *
 *     cycles LIBRARY.so RESOURCE_DIR N [INPUT_VR OUTPUT_VR]
 *
 * N times: fmi3InstantiateCoSimulation, fmi3EnterInitializationMode, (set the input,)
 * fmi3ExitInitializationMode, 10 x fmi3DoStep, fmi3GetFloat64 of the output, an FMU state
 * taken and freed, fmi3Terminate, fmi3FreeInstance. Every status must be fmi3OK and the
 * output after the 10 steps must be the same bits in every cycle (a fresh instance is a
 * fresh unit). Prints "cycles N ok output=<%.17g>" and exits 0, or names the failing call
 * and exits 1. Run under valgrind --leak-check=full by the test. */
#include <stdint.h>
#include <string.h>

#include "common.h"

static int errors = 0;

static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    (void)env;
    if (status >= fmi3Warning) {
        fprintf(stderr, "log [%s] %d: %s\n", category, (int)status, message);
        errors++;
    }
}

#define CHECK(call)                                                                  \
    do {                                                                             \
        fmi3Status s_ = (call);                                                      \
        if (s_ != fmi3OK) {                                                          \
            printf("cycle %ld: %s returned %d\n", cycle, #call, (int)s_);            \
            return 1;                                                                \
        }                                                                            \
    } while (0)

int main(int argc, char **argv) {
    if (argc != 4 && argc != 6) {
        fprintf(stderr, "usage: %s LIBRARY.so RESOURCE_DIR N [INPUT_VR OUTPUT_VR]\n", argv[0]);
        return 2;
    }
    Fmi3 f;
    fmi3_load(&f, argv[1]);
    long n = strtol(argv[3], NULL, 10);
    fmi3ValueReference in_vr = argc == 6 ? (fmi3ValueReference)strtoul(argv[4], NULL, 10) : 0;
    fmi3ValueReference out_vr = argc == 6 ? (fmi3ValueReference)strtoul(argv[5], NULL, 10) : 0;
    double first = 0.0;
    for (long cycle = 0; cycle < n; cycle++) {
        char name[32];
        snprintf(name, sizeof name, "cycle%ld", cycle);
        fmi3Instance inst = f.fmi3InstantiateCoSimulation(name, "", argv[2], false, false, false, false, NULL, 0, NULL, logger, NULL);
        if (!inst) {
            printf("cycle %ld: fmi3InstantiateCoSimulation returned NULL\n", cycle);
            return 1;
        }
        CHECK(f.fmi3EnterInitializationMode(inst, false, 0.0, 0.0, true, 1.0));
        if (argc == 6) {
            double u = 0.25;
            CHECK(f.fmi3SetFloat64(inst, &in_vr, 1, &u, 1));
        }
        CHECK(f.fmi3ExitInitializationMode(inst));
        for (int k = 0; k < 10; k++) {
            bool ev = true, term = true, early = true;
            double last = -1.0;
            CHECK(f.fmi3DoStep(inst, k * 10000000 / 1e9, 0.01, false, &ev, &term, &early, &last));
            if (ev || term || early || last != (k + 1) * 10000000 / 1e9) {
                printf("cycle %ld: fmi3DoStep flags %d %d %d last %.17g\n", cycle, ev, term, early, last);
                return 1;
            }
        }
        double y = 0.0;
        if (argc == 6) CHECK(f.fmi3GetFloat64(inst, &out_vr, 1, &y, 1));
        fmi3FMUState st = NULL;
        CHECK(f.fmi3GetFMUState(inst, &st));
        CHECK(f.fmi3FreeFMUState(inst, &st));
        CHECK(f.fmi3Terminate(inst));
        f.fmi3FreeInstance(inst);
        if (cycle == 0) first = y;
        if (memcmp(&first, &y, sizeof y) != 0) {
            printf("cycle %ld: output %.17g differs from the first cycle's %.17g\n", cycle, y, first);
            return 1;
        }
    }
    if (errors) {
        printf("%d warning/error log messages\n", errors);
        return 1;
    }
    printf("cycles %ld ok output=%.17g\n", n, first);
    dlclose(f.lib);
    return 0;
}
