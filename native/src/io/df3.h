/* df3.h: POV-Ray density files (df3.c): what wisp.h's
 * wisp_df3_options_default, wisp_grid_write_df3 and wisp_grid_read_df3 do,
 * with their contracts (wisp.h is the manual). */
#ifndef WISP_DF3_H
#define WISP_DF3_H

#include "wisp/wisp.h"

void df3_options_default(wisp_df3_options *opt);
wisp_status df3_write(const wisp_grid *grid, const char *path, const wisp_df3_options *opt);
wisp_status df3_read(wisp_context *ctx, const char *path, wisp_grid **out);

#endif
