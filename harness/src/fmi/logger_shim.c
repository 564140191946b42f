/*
 * The FMI 2.0 logger callback is variadic (fmi2CallbackLogger: env, instanceName, status,
 * category, message, ...), and `message` is a printf format. Rust cannot define a C variadic
 * function on stable, so this shim does the vsnprintf and forwards the finished text to a
 * non-variadic Rust function whose pointer travels in componentEnvironment.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

typedef void (*qddot_log_sink)(void *ctx, const char *instance, int status, const char *category,
                               const char *message);

/* What the harness passes as fmi2ComponentEnvironment. Layout shared with Rust (#[repr(C)]). */
typedef struct {
    qddot_log_sink sink;
    void *ctx;
} qddot_log_env;

void qddot_fmi2_logger(void *env, const char *instance, int status, const char *category,
                       const char *message, ...) {
    char stack_buf[1024];
    char *buf = stack_buf;
    va_list ap, ap2;
    int n;
    qddot_log_env *e = (qddot_log_env *)env;

    if (message == NULL) message = "";
    va_start(ap, message);
    va_copy(ap2, ap);
    n = vsnprintf(stack_buf, sizeof stack_buf, message, ap);
    va_end(ap);
    if (n >= (int)sizeof stack_buf) {
        char *heap = (char *)malloc((size_t)n + 1);
        if (heap != NULL) {
            vsnprintf(heap, (size_t)n + 1, message, ap2);
            buf = heap;
        }
    } else if (n < 0) {
        buf = (char *)message; /* formatting failed: pass the raw text */
    }
    va_end(ap2);

    if (e != NULL && e->sink != NULL) {
        e->sink(e->ctx, instance, status, category, buf);
    } else {
        /* An FMU that did not pass componentEnvironment back: still show the message. */
        fprintf(stderr, "[fmu %s] %s\n", instance ? instance : "?", buf);
    }
    if (buf != stack_buf && buf != message) free(buf);
}

void *qddot_fmi2_allocate_memory(size_t nobj, size_t size) { return calloc(nobj, size); }

void qddot_fmi2_free_memory(void *obj) { free(obj); }
