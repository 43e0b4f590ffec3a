/* fuzz_scene_words.c: prints, one a line, every model name and every model
 * parameter name of the library's own tables (wisp_model_name,
 * wisp_model_param_info), and every phase kind and phase parameter
 * (wisp_phase_get_info, wisp_phase_param_info), and every cloud type
 * (wisp_cloud_type_get_info): the words of a scene's "model", "params",
 * "phase" and "shape.generate" that gen_scene_dict.py adds to the reader's
 * key tables to make scene.dict. */
#include <stdio.h>

#include <wisp/wisp.h>

int main(void)
{
    for (size_t m = 0; m < wisp_model_count(); m++) {
        const char *model = wisp_model_name(m);
        size_t n = 0;
        if (!model || wisp_model_param_count(model, &n) != WISP_STATUS_OK)
            return 1;
        printf("%s\n", model);
        for (size_t i = 0; i < n; i++) {
            wisp_param_info info;
            if (wisp_model_param_info(model, i, &info) != WISP_STATUS_OK)
                return 1;
            printf("%s\n", info.name);
        }
    }
    for (size_t k = 0; k < wisp_phase_count(); k++) {
        wisp_phase_info ph = {.size = sizeof ph};
        if (wisp_phase_get_info(k, &ph) != WISP_STATUS_OK)
            return 1;
        printf("%s\n", ph.name);
        for (size_t i = 0; i < ph.param_count; i++) {
            wisp_param_info info;
            if (wisp_phase_param_info(k, i, &info) != WISP_STATUS_OK)
                return 1;
            printf("%s\n", info.name);
        }
    }
    for (size_t k = 0; k < wisp_cloud_type_count(); k++) {
        wisp_cloud_type_info t;
        if (wisp_cloud_type_get_info(k, &t) != WISP_STATUS_OK)
            return 1;
        printf("%s\n", t.name);
    }
    return 0;
}
