/* The baseline of benches/fmi/fmu_overhead.py: an FMI 3.0 FMU stepped by the leanest
 * master one can write in C -- dlopen, instantiate, then per step one fmi3SetFloat64 of
 * the input, fmi3DoStep and one fmi3GetFloat64 of the output, nothing else.
 * Usage: bare_loop LIBRARY TOKEN RESOURCES STEPS H  -> prints "ns_per_step final_output". */
#include <dlfcn.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

typedef void *Inst;
typedef int (*Enter)(Inst, bool, double, double, bool, double);
typedef int (*Exit)(Inst);
typedef int (*Step)(Inst, double, double, bool, bool *, bool *, bool *, double *);
typedef int (*SetF)(Inst, const uint32_t *, size_t, const double *, size_t);
typedef int (*GetF)(Inst, const uint32_t *, size_t, double *, size_t);
typedef Inst (*Instantiate)(const char *, const char *, const char *, bool, bool, bool, bool, const uint32_t *, size_t, void *,
                            void (*)(void *, int, const char *, const char *), void *);

static void logger(void *env, int status, const char *cat, const char *msg) {
    (void)env;
    fprintf(stderr, "[%d %s] %s\n", status, cat, msg);
}

int main(int argc, char **argv) {
    if (argc != 6) return 2;
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "%s\n", dlerror()); return 1; }
    Instantiate inst = (Instantiate)dlsym(lib, "fmi3InstantiateCoSimulation");
    Enter enter = (Enter)dlsym(lib, "fmi3EnterInitializationMode");
    Exit exit_init = (Exit)dlsym(lib, "fmi3ExitInitializationMode");
    Step step = (Step)dlsym(lib, "fmi3DoStep");
    SetF set = (SetF)dlsym(lib, "fmi3SetFloat64");
    GetF get = (GetF)dlsym(lib, "fmi3GetFloat64");
    long n = atol(argv[4]);
    double h = atof(argv[5]);
    Inst fmu = inst("bare", argv[2], argv[3], false, false, false, false, NULL, 0, NULL, logger, NULL);
    if (!fmu || enter(fmu, false, 0, 0, false, 0) || exit_init(fmu)) return 1;
    const uint32_t u = 1, y = 2; /* Gain3: u vr 1, y vr 2 */
    double in = 0.0, out = 0.0;
    bool ev, term, early;
    double last;
    struct timespec a, b;
    clock_gettime(CLOCK_MONOTONIC, &a);
    for (long i = 0; i < n; i++) {
        in = out * 0.5 + 1.0;
        set(fmu, &u, 1, &in, 1);
        if (step(fmu, (double)i * h, h, true, &ev, &term, &early, &last)) return 1;
        get(fmu, &y, 1, &out, 1);
    }
    clock_gettime(CLOCK_MONOTONIC, &b);
    double ns = ((b.tv_sec - a.tv_sec) * 1e9 + (b.tv_nsec - a.tv_nsec)) / (double)n;
    printf("%.2f %.17g\n", ns, out);
    return 0;
}
