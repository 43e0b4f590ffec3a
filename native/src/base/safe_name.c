/* safe_name.c: the one rule that turns a volume's name into a part of a
 * file name (df3, .vdb, a Blender bake's cache) and a POV-Ray string. */
#include "safe_name.h"

size_t safe_name_clean(const char *name, char *buf, size_t len)
{
    size_t j = 0;
    for (size_t i = 0; name && name[i] && j + 1 < len; i++) {
        char c = name[i];
        int ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                 c == '-' || c == '_';
        buf[j++] = ok ? c : '_';
    }
    buf[j] = 0;
    return j;
}
