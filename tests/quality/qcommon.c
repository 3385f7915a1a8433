/* Loading the PSB models and their human segmentations; JSON strings. */
#include "qcommon.h"

#include <stdio.h>
#include <string.h>

static const char *const names[] = {"psb_ant_81", "psb_bird_244", "psb_plier_201",
                                    "psb_table_141"};

size_t psb_model_count(void) { return sizeof names / sizeof names[0]; }

const char *psb_model_name(size_t i) { return i < psb_model_count() ? names[i] : NULL; }

int psb_file_exists(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return 0;
    fclose(f);
    return 1;
}

void psb_free(psb_model *m)
{
    for (size_t i = 0; i < m->human_count; ++i) mdc_free(NULL, m->humans[i]);
    mdc_mesh_free(m->mesh);
    memset(m, 0, sizeof *m);
}

int psb_load(const char *dir, const char *name, psb_model *out, char *err, size_t err_size)
{
    char path[4096];
    const char *number = strrchr(name, '_');
    mdc_mesh_params mp;
    mdc_diag d;
    mdc_status st;

    memset(out, 0, sizeof *out);
    out->name = name;
    number = number ? number + 1 : name;
    snprintf(path, sizeof path, "%s/%s.obj", dir, name);
    if (!psb_file_exists(path)) return 0;
    MDC_MESH_PARAMS_INIT(&mp);
    mp.cleanup = 0; /* the .seg files number the faces of the file */
    st = mdc_mesh_read_file(path, MDC_FORMAT_AUTO, &mp, &out->mesh, &d);
    if (st != MDC_OK) {
        snprintf(err, err_size, "%s: %s", path, d.message);
        return -1;
    }
    out->faces = mdc_mesh_input_face_count(out->mesh);
    for (size_t k = 0; k < PSB_MAX_HUMANS; ++k) {
        size_t count = 0;
        snprintf(path, sizeof path, "%s/seg/%s/%s_%zu.seg", dir, name, number, k);
        if (!psb_file_exists(path)) break;
        st = mdc_seg_read_file(path, out->faces, NULL, &out->humans[k], &count, &d);
        if (st != MDC_OK) {
            snprintf(err, err_size, "%s: %s", path, d.message);
            psb_free(out);
            return -1;
        }
        out->human_count = k + 1;
    }
    if (out->human_count < 2) {
        snprintf(err, err_size, "%s: fewer than two human segmentations in %s/seg/%s", name, dir,
                 name);
        psb_free(out);
        return -1;
    }
    return 1;
}

void json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *c = (const unsigned char *)s; *c; ++c) {
        if (*c == '"' || *c == '\\') fprintf(f, "\\%c", *c);
        else if (*c < 0x20) fprintf(f, "\\u%04x", *c);
        else fputc(*c, f);
    }
    fputc('"', f);
}
