/* Loading the PSB models and their human segmentations; JSON strings. */
#include "qcommon.h"

#include <stdio.h>
#include <stdlib.h>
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

int psb_load_entry(const psb_entry *e, psb_model *out, char *err, size_t err_size)
{
    char path[4200];
    mdc_mesh_params mp;
    mdc_diag d;
    mdc_status st;

    memset(out, 0, sizeof *out);
    out->name = e->name;
    out->category = e->category;
    MDC_MESH_PARAMS_INIT(&mp);
    mp.cleanup = 0; /* the .seg files number the faces of the file */
    st = mdc_mesh_read_file(e->mesh_path, MDC_FORMAT_AUTO, &mp, &out->mesh, &d);
    if (st != MDC_OK) {
        snprintf(err, err_size, "%s: %s", e->mesh_path, d.message);
        return -1;
    }
    out->faces = mdc_mesh_input_face_count(out->mesh);
    for (size_t k = 0; k < PSB_MAX_HUMANS; ++k) {
        size_t count = 0;
        snprintf(path, sizeof path, "%s%zu.seg", e->seg_prefix, k);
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
        snprintf(err, err_size, "%s: fewer than two human segmentations (%s0.seg, ...)", e->name,
                 e->seg_prefix);
        psb_free(out);
        return -1;
    }
    return 1;
}

/* The OBJ set's entry for NAME (psb_CATEGORY_ID). */
static void obj_entry(const char *dir, const char *name, psb_entry *e)
{
    const char *number = strrchr(name, '_'), *cat = strchr(name, '_');
    size_t clen;
    memset(e, 0, sizeof *e);
    number = number ? number + 1 : name;
    snprintf(e->name, sizeof e->name, "%s", name);
    cat = cat ? cat + 1 : name;
    clen = (size_t)(strrchr(name, '_') > cat ? strrchr(name, '_') - cat : 0);
    if (clen >= sizeof e->category) clen = sizeof e->category - 1;
    memcpy(e->category, cat, clen);
    snprintf(e->mesh_path, sizeof e->mesh_path, "%s/%s.obj", dir, name);
    snprintf(e->seg_prefix, sizeof e->seg_prefix, "%s/seg/%s/%s_", dir, name, number);
}

int psb_load(const char *dir, const char *name, psb_model *out, char *err, size_t err_size)
{
    psb_entry e;
    int got;
    obj_entry(dir, name, &e);
    memset(out, 0, sizeof *out);
    if (!psb_file_exists(e.mesh_path)) return 0;
    got = psb_load_entry(&e, out, err, err_size);
    out->name = name; /* e is gone when this returns */
    out->category = NULL;
    return got;
}

void psb_set_close(psb_set *set)
{
    free(set->v);
    set->v = NULL;
    set->n = 0;
}

static int set_push(psb_set *set, size_t *cap, const psb_entry *e)
{
    if (set->n == *cap) {
        size_t c = *cap ? 2 * *cap : 16;
        psb_entry *v = (psb_entry *)realloc(set->v, c * sizeof *v);
        if (!v) return 0;
        set->v = v;
        *cap = c;
    }
    set->v[set->n++] = *e;
    return 1;
}

int psb_set_open(const char *dir, psb_set *set, char *err, size_t err_size)
{
    char path[4200], line[512];
    size_t cap = 0, lineno = 0;
    FILE *f;
    set->v = NULL;
    set->n = 0;
    snprintf(path, sizeof path, "%s/CATEGORIES.tsv", dir);
    f = fopen(path, "rb");
    if (!f) { /* the OBJ set: the models of it that are present */
        for (size_t i = 0; i < psb_model_count(); ++i) {
            psb_entry e;
            obj_entry(dir, names[i], &e);
            if (psb_file_exists(e.mesh_path) && !set_push(set, &cap, &e)) goto oom;
        }
        return 1;
    }
    while (fgets(line, sizeof line, f)) {
        char id[64], cat[64];
        psb_entry e;
        ++lineno;
        if (lineno == 1 && strncmp(line, "id", 2) == 0) continue;
        if (sscanf(line, "%63s %63s", id, cat) != 2 || strlen(cat) >= sizeof e.category) {
            snprintf(err, err_size, "%s:%zu: expected ID and CATEGORY", path, lineno);
            fclose(f);
            psb_set_close(set);
            return -1;
        }
        for (size_t i = 0; i < set->n; ++i)
            if (strcmp(set->v[i].name, id) == 0) {
                snprintf(err, err_size, "%s:%zu: model %s named twice", path, lineno, id);
                fclose(f);
                psb_set_close(set);
                return -1;
            }
        memset(&e, 0, sizeof e);
        /* cat fits (checked above); a path too long for its field is an error */
        memcpy(e.category, cat, strlen(cat) + 1);
        if (snprintf(e.name, sizeof e.name, "%s", id) >= (int)sizeof e.name ||
            snprintf(e.mesh_path, sizeof e.mesh_path, "%s/%s.off", dir, id) >= (int)sizeof e.mesh_path ||
            snprintf(e.seg_prefix, sizeof e.seg_prefix, "%s/seg/%s/%s_", dir, id, id) >= (int)sizeof e.seg_prefix) {
            snprintf(err, err_size, "%s:%zu: a path of model %s is too long", path, lineno, id);
            fclose(f);
            psb_set_close(set);
            return -1;
        }
        if (!set_push(set, &cap, &e)) {
            fclose(f);
            goto oom;
        }
    }
    fclose(f);
    return 1;
oom:
    psb_set_close(set);
    snprintf(err, err_size, "out of memory");
    return -1;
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
