/* A minimal FMI 2.0 Co-Simulation host, in plain C so that the same file runs the linux64 binary (gcc, dlopen)
 * and the win64 binary (x86_64-w64-mingw32-gcc, LoadLibrary, run under wine).
 *
 *   driver LIBRARY RESOURCE_URI GUID START STOP STEP NAME=VR[:r|:b] ...
 *
 * It runs the default experiment (instantiate, setup, initialize, fmi2DoStep from START to STOP with STEP) and
 * an FMU-state round trip: at the middle of the run it serializes the state, finishes the run, then
 * deserializes the bytes into a second, fresh instance, finishes the run there too and requires the outputs of
 * both to be bit-identical. It prints one line per output, `NAME = %.17g`, and `roundtrip = identical`. Any
 * status other than fmi2OK and any message logged with a warning or worse make it exit non-zero (so a missing
 * resource file, which the FMU answers with a warning and the built-in data, is a failure here).
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>
typedef HMODULE lib_t;
static lib_t lib_open(const char *path) { return LoadLibraryA(path); }
static void *lib_sym(lib_t l, const char *name) { return (void *)GetProcAddress(l, name); }
static void lib_close(lib_t l) { FreeLibrary(l); }
static const char *lib_error(void) {
    static char buf[64];
    snprintf(buf, sizeof buf, "Windows error %lu", (unsigned long)GetLastError());
    return buf;
}
#else
#include <dlfcn.h>
typedef void *lib_t;
static lib_t lib_open(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *lib_sym(lib_t l, const char *name) { return dlsym(l, name); }
static void lib_close(lib_t l) { dlclose(l); }
static const char *lib_error(void) { return dlerror(); }
#endif

/* The types of fmi2TypesPlatform.h / fmi2FunctionTypes.h that this driver uses. */
typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Byte;
typedef const char *fmi2String;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef struct {
    void (*logger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

typedef fmi2Component (*Instantiate)(fmi2String, fmi2Type, fmi2String, fmi2String,
                                     const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
typedef void (*FreeInstance)(fmi2Component);
typedef fmi2Status (*SetupExperiment)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real);
typedef fmi2Status (*OneArg)(fmi2Component);
typedef fmi2Status (*GetReal)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *);
typedef fmi2Status (*GetBoolean)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Boolean *);
typedef fmi2Status (*DoStep)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
typedef fmi2Status (*GetFMUstate)(fmi2Component, fmi2FMUstate *);
typedef fmi2Status (*SetFMUstate)(fmi2Component, fmi2FMUstate);
typedef fmi2Status (*FreeFMUstate)(fmi2Component, fmi2FMUstate *);
typedef fmi2Status (*SerializedSize)(fmi2Component, fmi2FMUstate, size_t *);
typedef fmi2Status (*Serialize)(fmi2Component, fmi2FMUstate, fmi2Byte *, size_t);
typedef fmi2Status (*DeSerialize)(fmi2Component, const fmi2Byte *, size_t, fmi2FMUstate *);
typedef const char *(*GetString0)(void);

static int bad_messages = 0;

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    (void)env;
    char buf[2048];
    va_list ap;
    va_start(ap, message);
    vsnprintf(buf, sizeof buf, message, ap);
    va_end(ap);
    fprintf(stderr, "[%s] %s (status %d): %s\n", instance ? instance : "?", category ? category : "?", (int)status,
            buf);
    if (status != fmi2OK) bad_messages++;
}

static lib_t lib;
static void *need(const char *name) {
    void *f = lib_sym(lib, name);
    if (!f) {
        fprintf(stderr, "driver: the library does not export %s\n", name);
        exit(3);
    }
    return f;
}

#define CHECK(call)                                                                  \
    do {                                                                             \
        fmi2Status st_ = (call);                                                     \
        if (st_ != fmi2OK) {                                                         \
            fprintf(stderr, "driver: %s returned status %d (line %d)\n", #call, (int)st_, __LINE__); \
            exit(4);                                                                 \
        }                                                                            \
    } while (0)

typedef struct {
    const char *name;
    fmi2ValueReference vr;
    char kind; /* 'r' real, 'b' boolean */
} Output;

static struct {
    Instantiate instantiate;
    FreeInstance free_instance;
    SetupExperiment setup;
    OneArg enter_init, exit_init, terminate;
    GetReal get_real;
    GetBoolean get_boolean;
    DoStep do_step;
    GetFMUstate get_state;
    SetFMUstate set_state;
    FreeFMUstate free_state;
    SerializedSize size;
    Serialize serialize;
    DeSerialize deserialize;
} fmi;

static const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};

static fmi2Component start(const char *name, const char *guid, const char *uri, double t0, double t1) {
    fmi2Component c = fmi.instantiate(name, fmi2CoSimulation, guid, uri, &callbacks, 0, 0);
    if (!c) {
        fprintf(stderr, "driver: fmi2Instantiate returned NULL\n");
        exit(4);
    }
    CHECK(fmi.setup(c, 0, 0.0, t0, 1, t1));
    CHECK(fmi.enter_init(c));
    CHECK(fmi.exit_init(c));
    return c;
}

/* Steps from t to t1; the step count is computed once so that both runs take the same steps. */
static double run(fmi2Component c, double t, long from, long to, double t0, double h) {
    for (long k = from; k < to; k++) {
        t = t0 + (double)k * h;
        CHECK(fmi.do_step(c, t, h, 1));
    }
    return t0 + (double)to * h;
}

static void read_outputs(fmi2Component c, const Output *out, int n, double *values) {
    for (int i = 0; i < n; i++) {
        if (out[i].kind == 'b') {
            fmi2Boolean b = 0;
            CHECK(fmi.get_boolean(c, &out[i].vr, 1, &b));
            values[i] = b ? 1.0 : 0.0;
        } else {
            CHECK(fmi.get_real(c, &out[i].vr, 1, &values[i]));
        }
    }
}

int main(int argc, char **argv) {
    if (argc < 8) {
        fprintf(stderr, "usage: %s LIBRARY RESOURCE_URI GUID START STOP STEP NAME=VR[:r|:b] ...\n", argv[0]);
        return 2;
    }
    const char *path = argv[1], *uri = argv[2], *guid = argv[3];
    double t0 = atof(argv[4]), t1 = atof(argv[5]), h = atof(argv[6]);
    int n = argc - 7;
    Output *out = calloc((size_t)n, sizeof *out);
    for (int i = 0; i < n; i++) {
        char *spec = argv[7 + i];
        char *eq = strchr(spec, '=');
        if (!eq) {
            fprintf(stderr, "driver: output %s is not NAME=VR\n", spec);
            return 2;
        }
        *eq = 0;
        out[i].name = spec;
        out[i].vr = (fmi2ValueReference)strtoul(eq + 1, &eq, 10);
        out[i].kind = (eq[0] == ':' && eq[1] == 'b') ? 'b' : 'r';
    }

    lib = lib_open(path);
    if (!lib) {
        fprintf(stderr, "driver: cannot load %s: %s\n", path, lib_error());
        return 3;
    }
    GetString0 version = (GetString0)need("fmi2GetVersion");
    GetString0 types = (GetString0)need("fmi2GetTypesPlatform");
    fmi.instantiate = (Instantiate)need("fmi2Instantiate");
    fmi.free_instance = (FreeInstance)need("fmi2FreeInstance");
    fmi.setup = (SetupExperiment)need("fmi2SetupExperiment");
    fmi.enter_init = (OneArg)need("fmi2EnterInitializationMode");
    fmi.exit_init = (OneArg)need("fmi2ExitInitializationMode");
    fmi.terminate = (OneArg)need("fmi2Terminate");
    fmi.get_real = (GetReal)need("fmi2GetReal");
    fmi.get_boolean = (GetBoolean)need("fmi2GetBoolean");
    fmi.do_step = (DoStep)need("fmi2DoStep");
    fmi.get_state = (GetFMUstate)need("fmi2GetFMUstate");
    fmi.set_state = (SetFMUstate)need("fmi2SetFMUstate");
    fmi.free_state = (FreeFMUstate)need("fmi2FreeFMUstate");
    fmi.size = (SerializedSize)need("fmi2SerializedFMUstateSize");
    fmi.serialize = (Serialize)need("fmi2SerializeFMUstate");
    fmi.deserialize = (DeSerialize)need("fmi2DeSerializeFMUstate");
    printf("fmiVersion = %s\ntypesPlatform = %s\n", version(), types());

    long steps = (long)((t1 - t0) / h + 0.5), mid = steps / 2;
    fmi2Component a = start("a", guid, uri, t0, t1);
    double t = run(a, t0, 0, mid, t0, h);

    fmi2FMUstate state = NULL;
    size_t size = 0;
    CHECK(fmi.get_state(a, &state));
    CHECK(fmi.size(a, state, &size));
    fmi2Byte *bytes = malloc(size);
    CHECK(fmi.serialize(a, state, bytes, size));
    CHECK(fmi.free_state(a, &state));

    t = run(a, t, mid, steps, t0, h);
    double *va = calloc((size_t)n, sizeof *va), *vb = calloc((size_t)n, sizeof *vb);
    read_outputs(a, out, n, va);
    CHECK(fmi.terminate(a));
    fmi.free_instance(a);

    fmi2Component b = start("b", guid, uri, t0, t1);
    fmi2FMUstate restored = NULL;
    CHECK(fmi.deserialize(b, bytes, size, &restored));
    CHECK(fmi.set_state(b, restored));
    CHECK(fmi.free_state(b, &restored));
    run(b, t0 + (double)mid * h, mid, steps, t0, h);
    read_outputs(b, out, n, vb);
    CHECK(fmi.terminate(b));
    fmi.free_instance(b);
    free(bytes);

    printf("time = %.17g\nsteps = %ld\nstateBytes = %zu\n", t, steps, size);
    int same = 1;
    for (int i = 0; i < n; i++) {
        printf("%s = %.17g\n", out[i].name, va[i]);
        if (memcmp(&va[i], &vb[i], sizeof va[i]) != 0) {
            fprintf(stderr, "driver: %s differs after the round trip: %.17g vs %.17g\n", out[i].name, va[i],
                    vb[i]);
            same = 0;
        }
    }
    printf("roundtrip = %s\n", same ? "identical" : "DIFFERENT");
    lib_close(lib);
    if (bad_messages) {
        fprintf(stderr, "driver: %d message(s) logged with a status other than fmi2OK\n", bad_messages);
        return 5;
    }
    return same ? 0 : 6;
}
