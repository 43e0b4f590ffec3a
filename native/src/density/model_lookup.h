/* model_lookup.h: the density models' tables read by model name or index,
 * with wisp.h's wisp_model_* contracts (wisp.h is the manual): what the
 * scene reader and the API boundary ask of the table in density.c. */
#ifndef WISP_MODEL_LOOKUP_H
#define WISP_MODEL_LOOKUP_H

#include <stddef.h>
#include "wisp/wisp.h"

/* Name and help of model i, static; NULL when i is out of range. */
const char *model_lookup_name(size_t i);
const char *model_lookup_help(size_t i);
/* INVALID_ARGUMENT for an unknown model, a NULL out or index out of range;
 * no message (they take no context). */
wisp_status model_lookup_param_count(const char *model, size_t *count);
/* Fills the whole of *out, size included (this library's struct; the API
 * boundary copies as much as a caller's size says). */
wisp_status model_lookup_param_info(const char *model, size_t index, wisp_param_info *out);
const char *model_lookup_param_choice(const char *model, size_t index, size_t value);

#endif
