/* safe_name.h: a name as it may appear in a file name and a POV-Ray
 * string (wisp_safe_name's rule, wisp.h): ASCII letters, digits, '-' and
 * '_' kept, every other byte '_'. */
#ifndef WISP_SAFE_NAME_H
#define WISP_SAFE_NAME_H

#include <stddef.h>

/* Writes the cleaned name (at most len - 1 bytes, NUL-terminated; len >= 1)
 * into buf and returns its length; NULL or "" gives "" and 0. */
size_t safe_name_clean(const char *name, char *buf, size_t len);

#endif
