/* fuzz_scene_words.c: prints, one a line, every model name, model
 * parameter name and enum parameter's value name of the library's own
 * tables (wisp_model_name, wisp_model_param_info, wisp_model_param_choice),
 * every phase kind and phase parameter (wisp_phase_get_info,
 * wisp_phase_param_info), every primitive kind and key
 * (wisp_primitive_kind_get_info, wisp_primitive_get_key), and every cloud
 * type (wisp_cloud_type_get_info): the words of a scene's "model",
 * "params", "phase", "shape" and "shape.generate" that gen_scene_dict.py
 * adds to the reader's key tables to make scene.dict. */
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
            wisp_param_info info = {.size = sizeof info};
            if (wisp_model_param_info(model, i, &info) != WISP_STATUS_OK)
                return 1;
            printf("%s\n", info.name);
            const char *c;
            for (size_t v = 0; (c = wisp_model_param_choice(model, i, v)); v++)
                printf("%s\n", c);
        }
    }
    for (size_t k = 0; k < wisp_primitive_kind_count(); k++) {
        wisp_primitive_kind_info pk = {.size = sizeof pk};
        if (wisp_primitive_kind_get_info(k, &pk) != WISP_STATUS_OK)
            return 1;
        printf("%s\n", pk.name);
        for (size_t i = 0; i < pk.key_count; i++) {
            wisp_primitive_key_info key = {.size = sizeof key};
            if (wisp_primitive_get_key(k, i, &key) != WISP_STATUS_OK)
                return 1;
            printf("%s\n", key.name);
        }
    }
    for (size_t k = 0; k < wisp_phase_count(); k++) {
        wisp_phase_info ph = {.size = sizeof ph};
        if (wisp_phase_get_info(k, &ph) != WISP_STATUS_OK)
            return 1;
        printf("%s\n", ph.name);
        for (size_t i = 0; i < ph.param_count; i++) {
            wisp_param_info info = {.size = sizeof info};
            if (wisp_phase_param_info(k, i, &info) != WISP_STATUS_OK)
                return 1;
            printf("%s\n", info.name);
        }
    }
    for (size_t k = 0; k < wisp_cloud_type_count(); k++) {
        wisp_cloud_type_info t = {.size = sizeof t};
        if (wisp_cloud_type_get_info(k, &t) != WISP_STATUS_OK)
            return 1;
        printf("%s\n", t.name);
    }
    return 0;
}
