/*
 * The battery's FMI logger. fmi2CallbackLogger is variadic (env, instanceName, status,
 * category, message, ...) with `message` a printf format; Rust cannot define a C variadic
 * function on stable, so this shim formats the message with vsnprintf and hands the text to
 * one non-variadic Rust function (registered with battery_set_sink). The environment pointer is
 * passed through untouched, never dereferenced. Messages longer than the buffer are cut (the
 * battery only looks for words in them).
 */
#include <stdarg.h>
#include <stdio.h>

typedef void (*battery_sink)(void *env, const char *instance, int status, const char *category,
                             const char *text);

static battery_sink the_sink = NULL;

void battery_set_sink(battery_sink sink) { the_sink = sink; }

void battery_logger(void *env, const char *instance, int status, const char *category,
                    const char *message, ...) {
    char text[4096];
    va_list ap;
    int n;

    va_start(ap, message);
    n = vsnprintf(text, sizeof text, message != NULL ? message : "", ap);
    va_end(ap);
    if (n < 0) {
        snprintf(text, sizeof text, "<vsnprintf failed on the format \"%s\">",
                 message != NULL ? message : "");
    }
    if (the_sink != NULL) {
        the_sink(env, instance, status, category, text);
    } else {
        fprintf(stderr, "[fmu %s] %s\n", instance != NULL ? instance : "?", text);
    }
}
