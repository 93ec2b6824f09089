/* A plain C co-simulation host with no Python in it: loads an FMI 2.0 binary with
 * dlopen(RTLD_NOW | RTLD_LOCAL), as C importers do, and for `cycles` times
 * instantiates, initializes, takes `steps` steps of `h` seconds, reads one Real,
 * round-trips an FMU state and frees the instance.  Prints the Real read last and the
 * resident memory [kB] after the first tenth of the cycles and after the last; exits 0
 * only when every call returned fmi2OK.
 *
 * usage: fmu_host BINARY RESOURCE_URI GUID STEPS H VR [CYCLES]
 */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

#include "fmi2Functions.h"

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    va_list args;
    va_start(args, message);
    fprintf(stderr, "[%s %d %s] ", name, (int)status, category);
    vfprintf(stderr, message, args);
    fprintf(stderr, "\n");
    va_end(args);
}

static long resident_kb(void) {
    long size = 0, resident = 0;
    FILE *f = fopen("/proc/self/statm", "r");
    if (f) { if (fscanf(f, "%ld %ld", &size, &resident) != 2) resident = 0; fclose(f); }
    return resident * 4;  /* 4 kB pages */
}

#define LOAD(name)                                                                      \
    name##TYPE *name = (name##TYPE *)dlsym(lib, #name);                                 \
    if (!name) { fprintf(stderr, "missing %s\n", #name); return 2; }
#define CHECK(call)                                                                     \
    if ((call) != fmi2OK) { fprintf(stderr, "%s failed\n", #call); return 3; }

int main(int argc, char **argv) {
    if (argc < 7) { fprintf(stderr, "usage: %s BINARY URI GUID STEPS H VR [CYCLES]\n", argv[0]); return 1; }
    int steps = atoi(argv[4]), cycles = argc > 7 ? atoi(argv[7]) : 1;
    double h = atof(argv[5]);
    fmi2ValueReference vr = (fmi2ValueReference)atoi(argv[6]);
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "dlopen: %s\n", dlerror()); return 2; }
    LOAD(fmi2Instantiate) LOAD(fmi2SetupExperiment) LOAD(fmi2EnterInitializationMode)
    LOAD(fmi2ExitInitializationMode) LOAD(fmi2DoStep) LOAD(fmi2GetReal)
    LOAD(fmi2GetFMUstate) LOAD(fmi2SetFMUstate) LOAD(fmi2FreeFMUstate)
    LOAD(fmi2Terminate) LOAD(fmi2FreeInstance)
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    double value = 0.0;
    long rss_early = 0;
    for (int k = 0; k < cycles; k++) {
        if (k == cycles / 10) rss_early = resident_kb();
        fmi2Component c = fmi2Instantiate("host", fmi2CoSimulation, argv[3], argv[2], &cb,
                                          fmi2False, fmi2False);
        if (!c) { fprintf(stderr, "fmi2Instantiate returned NULL\n"); return 4; }
        CHECK(fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0));
        CHECK(fmi2EnterInitializationMode(c));
        CHECK(fmi2ExitInitializationMode(c));
        fmi2FMUstate state = NULL;
        double t = 0.0, before = 0.0, after = 0.0;
        for (int i = 0; i < steps; i++, t += h) {
            if (i == steps / 2) CHECK(fmi2GetFMUstate(c, &state));
            CHECK(fmi2DoStep(c, t, h, fmi2True));
        }
        CHECK(fmi2GetReal(c, &vr, 1, &before));
        if (state) {  /* replay the second half from the saved state */
            CHECK(fmi2SetFMUstate(c, state));
            t = (steps / 2) * h;
            for (int i = steps / 2; i < steps; i++, t += h) CHECK(fmi2DoStep(c, t, h, fmi2True));
            CHECK(fmi2GetReal(c, &vr, 1, &after));
            CHECK(fmi2FreeFMUstate(c, &state));
            if (after != before) { fprintf(stderr, "state replay differs: %.17g %.17g\n", before, after); return 5; }
        }
        value = before;
        CHECK(fmi2Terminate(c));
        fmi2FreeInstance(c);
    }
    printf("%.17g %ld %ld\n", value, rss_early, resident_kb());
    dlclose(lib);
    return 0;
}
