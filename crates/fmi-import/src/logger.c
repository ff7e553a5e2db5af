/* The FMI 2.0 logger is printf-style and variadic; stable Rust cannot define a variadic function, so this
   shim formats the message and hands it, with the category and componentEnvironment, to Rust. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

extern void fmi_import_log_message(void *environment, const char *instance, unsigned int status,
                                 const char *category, const char *message);

void fmi_import_logger(void *environment, const char *instance, unsigned int status, const char *category,
                     const char *format, ...) {
  char small[1024];
  va_list args;
  if (!format) {
    fmi_import_log_message(environment, instance, status, category, "");
    return;
  }
  va_start(args, format);
  int n = vsnprintf(small, sizeof small, format, args);
  va_end(args);
  if (n < 0) {
    fmi_import_log_message(environment, instance, status, category, format);
    return;
  }
  if ((size_t)n < sizeof small) {
    fmi_import_log_message(environment, instance, status, category, small);
    return;
  }
  char *large = malloc((size_t)n + 1);
  if (!large) {
    fmi_import_log_message(environment, instance, status, category, small);
    return;
  }
  va_start(args, format);
  vsnprintf(large, (size_t)n + 1, format, args);
  va_end(args);
  fmi_import_log_message(environment, instance, status, category, large);
  free(large);
}
