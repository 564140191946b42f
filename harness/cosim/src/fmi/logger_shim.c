/*
 * The FMI 2.0 logger callback is variadic (fmi2CallbackLogger: env, instanceName, status,
 * category, message, ...), and `message` is a printf format. Rust cannot define a C variadic
 * function on stable, so this shim does the vsnprintf and hands the finished text, together with
 * every argument as received (the environment pointer is never dereferenced here), to one
 * non-variadic Rust function registered once with cosim_fmi2_set_sink.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

typedef void (*cosim_log_sink)(void *env, const char *instance, int status, const char *category,
                               const char *format, const char *text);

static cosim_log_sink cosim_sink = NULL;

void cosim_fmi2_set_sink(cosim_log_sink sink) { cosim_sink = sink; }

void cosim_fmi2_logger(void *env, const char *instance, int status, const char *category,
                       const char *message, ...) {
    char stack_buf[1024];
    char *buf = stack_buf;
    const char *format = message != NULL ? message : "";
    va_list ap, ap2;
    int n;

    va_start(ap, message);
    va_copy(ap2, ap);
    n = vsnprintf(stack_buf, sizeof stack_buf, format, ap);
    va_end(ap);
    if (n >= (int)sizeof stack_buf) {
        char *heap = (char *)malloc((size_t)n + 1);
        if (heap != NULL) {
            vsnprintf(heap, (size_t)n + 1, format, ap2);
            buf = heap;
        }
    } else if (n < 0) {
        buf = (char *)format; /* formatting failed: pass the raw text */
    }
    va_end(ap2);

    if (cosim_sink != NULL) {
        cosim_sink(env, instance, status, category, message, buf);
    } else {
        fprintf(stderr, "[fmu %s] %s\n", instance ? instance : "?", buf);
    }
    if (buf != stack_buf && buf != format) free(buf);
}

void *cosim_fmi2_allocate_memory(size_t nobj, size_t size) { return calloc(nobj, size); }

void cosim_fmi2_free_memory(void *obj) { free(obj); }
