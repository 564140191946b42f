/*
 * The FMI 2.0 logger is a C variadic function (fmi2CallbackLogger: env, instanceName, status,
 * category, message, ...) whose `message` is a printf format. Rust cannot define a variadic
 * function on stable, so the tests pass this shim. The export layer promises to call it as
 * logger(env, name, status, category, "%s", text): with exactly that format the shim takes the
 * one variadic argument; with any other format it does NOT run vsnprintf (the arguments could be
 * anything) and forwards the format itself, flagged, so that the test can fail on it.
 */
#include <stddef.h>
#include <stdarg.h>
#include <string.h>

typedef void (*qddot_tests_sink_fn)(void *env, const char *instance, int status,
                                    const char *category, const char *format, const char *text,
                                    int format_is_percent_s);

static qddot_tests_sink_fn qddot_tests_sink = NULL;
static volatile long qddot_tests_poison_calls = 0;

void qddot_tests_set_sink(qddot_tests_sink_fn sink) { qddot_tests_sink = sink; }

void qddot_tests_logger(void *env, const char *instance, int status, const char *category,
                        const char *message, ...) {
    const char *text = message;
    int is_s = message != NULL && strcmp(message, "%s") == 0;
    if (is_s) {
        va_list ap;
        va_start(ap, message);
        text = va_arg(ap, const char *);
        va_end(ap);
    }
    if (qddot_tests_sink != NULL) {
        qddot_tests_sink(env, instance, status, category, message, text, is_s);
    }
}

/* A logger that must never be called: installed over a callbacks struct after fmi2Instantiate
 * returned, to prove the FMU copied the struct. */
void qddot_tests_poison_logger(void *env, const char *instance, int status, const char *category,
                               const char *message, ...) {
    (void)env; (void)instance; (void)status; (void)category; (void)message;
    __sync_fetch_and_add(&qddot_tests_poison_calls, 1);
}

long qddot_tests_poison_count(void) { return __sync_fetch_and_add(&qddot_tests_poison_calls, 0); }
