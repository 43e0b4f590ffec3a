/* optics_table.c: the optics' defaults, one row per key of a volume's
 * "optics" (scene.h's scene_optics_rows): the value a scene file without
 * the key gets, and the artist default the Blender panel starts a new
 * volume with.  The two differ on purpose only in the phase function: a
 * scene file's volume is isotropic (POV-Ray's default, which the
 * cross-checks rely on) while the panel starts with Henyey-Greenstein's
 * forward lobe, which reads as a cloud at once. */
#include <math.h>

#include "scene.h"

const scene_optics_row scene_optics_rows[SCENE_OPTICS_COUNT] = {
    /* A white cloud: scattering-dominated, with a little absorption so that
     * thick parts go grey as in the thesis's figures 4.2 and 4.3. */
    [SCENE_OPTICS_ABSORPTION] = {"absorption", 0.05, 0.05, 0.0, INFINITY, "1/m per unit density",
                                 "A: absorption per unit density (a colour or a number)"},
    [SCENE_OPTICS_SCATTERING] = {"scattering", 1.0, 1.0, 0.0, INFINITY, "1/m per unit density",
                                 "S: scattering per unit density (a colour or a number)"},
    [SCENE_OPTICS_EMISSION] = {"emission", 0.0, 0.0, 0.0, INFINITY, "per unit density",
                               "E: emitted radiance per unit density (a colour or a number)"},
    [SCENE_OPTICS_EXTINCTION] = {"extinction", 1.0, 1.0, 0.0, INFINITY, "",
                                 "x: how much scattering also extinguishes (sigma_t = d (A + x S))"},
};

const char *const scene_optics_phase_default = "isotropic";
const char *const scene_optics_phase_artist = "hg";
