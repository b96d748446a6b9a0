/* Shared by the C drivers of tests/fmu_export: load an exported mimic FMU's library with
 * dlopen and resolve the FMI 3.0 functions the drivers call (types and prototypes from
 * tests/fmus/include/mimic_fmi3.h, used only through __typeof__). */
#ifndef MIMIC_FMU_EXPORT_COMMON_H
#define MIMIC_FMU_EXPORT_COMMON_H

#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>

#include "mimic_fmi3.h"

#define FMI3_FUNCTIONS(X)                                                                                \
    X(fmi3GetVersion) X(fmi3InstantiateCoSimulation) X(fmi3FreeInstance) X(fmi3EnterInitializationMode) \
    X(fmi3ExitInitializationMode) X(fmi3Terminate) X(fmi3Reset) X(fmi3DoStep) X(fmi3GetFloat64)         \
    X(fmi3SetFloat64) X(fmi3GetFloat32) X(fmi3GetInt64) X(fmi3SetInt64) X(fmi3GetFMUState)              \
    X(fmi3SetFMUState) X(fmi3FreeFMUState) X(fmi3SerializedFMUStateSize) X(fmi3SerializeFMUState)      \
    X(fmi3DeserializeFMUState) X(fmi3SetDebugLogging) X(fmi3EnterEventMode) X(fmi3GetString)

typedef struct {
    void *lib;
#define FMI3_FIELD(name) __typeof__(name) *name;
    FMI3_FUNCTIONS(FMI3_FIELD)
#undef FMI3_FIELD
} Fmi3;

/* Loads `path` and resolves every function above; exits with 2 on failure. */
static void fmi3_load(Fmi3 *f, const char *path) {
    f->lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!f->lib) {
        fprintf(stderr, "dlopen %s: %s\n", path, dlerror());
        exit(2);
    }
#define FMI3_RESOLVE(name)                                      \
    *(void **)(&f->name) = dlsym(f->lib, #name);                \
    if (!f->name) {                                             \
        fprintf(stderr, "%s: missing symbol %s\n", path, #name); \
        exit(2);                                                \
    }
    FMI3_FUNCTIONS(FMI3_RESOLVE)
#undef FMI3_RESOLVE
}

#endif
