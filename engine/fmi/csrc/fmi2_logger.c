/* FMI 2.0 logger shim: fmi2CallbackLogger is variadic (printf-style). This formats the
 * message with vsnprintf and hands the finished text to Rust (mimic_fmi2_log_sink). */
#include <stdarg.h>
#include <stdio.h>

void mimic_fmi2_log_sink(void *env, const char *instance, int status, const char *category, const char *message);

void mimic_fmi2_logger(void *env, const char *instance, int status, const char *category, const char *format, ...) {
    char text[4096];
    va_list args;
    va_start(args, format);
    vsnprintf(text, sizeof text, format ? format : "", args);
    va_end(args);
    mimic_fmi2_log_sink(env, instance, status, category, text);
}
