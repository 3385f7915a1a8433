/* What the quality programs share: the Princeton Segmentation Benchmark
 * models with their human segmentations, in either of the two layouts the
 * project meets, and JSON string output. Public API only.
 *
 * Layouts of a PSB folder:
 * - the OBJ set: psb_CATEGORY_ID.obj and seg/psb_CATEGORY_ID/ID_K.seg for
 *   the models named in qcommon.c;
 * - the benchmark's own: CATEGORIES.tsv (a header line, then "ID<tab>
 *   CATEGORY" per model), ID.off and seg/ID/ID_K.seg.
 * A .seg file holds one label per face of the mesh file, in file order. */
#ifndef MDC_QUALITY_COMMON_H
#define MDC_QUALITY_COMMON_H

#include "meshdecomp/meshdecomp.h"

#include <stddef.h>
#include <stdio.h>

#define PSB_MAX_HUMANS 64

typedef struct psb_model {
    const char *name;       /* "psb_ant_81" or "106" */
    const char *category;   /* "ant", "chair", ... */
    mdc_mesh *mesh;         /* read with cleanup off: triangle i = face i */
    size_t faces;
    uint32_t *humans[PSB_MAX_HUMANS]; /* faces labels each, from the .seg */
    size_t human_count;
} psb_model;

/* The models of the OBJ set, in table order. */
size_t psb_model_count(void);
const char *psb_model_name(size_t i);

/* Loads DIR/NAME.obj and DIR/seg/NAME/<number>_<k>.seg for k = 0, 1, ...
 * until one is missing. Returns 1 on success, 0 when the mesh file does not
 * exist (nothing to report), -1 on any other failure with a one-line
 * message in err. */
int psb_load(const char *dir, const char *name, psb_model *out, char *err, size_t err_size);
void psb_free(psb_model *m);

/* The models a folder holds, in either layout. */
typedef struct psb_entry {
    char name[64];
    char category[32];
    char mesh_path[4096];
    char seg_prefix[4096]; /* DIR/seg/NAME/ID_ : k and ".seg" follow */
} psb_entry;

typedef struct psb_set {
    psb_entry *v;
    size_t n;
} psb_set;

/* Lists the models of DIR. Returns 1 (n may still be 0 when the folder
 * holds none), or -1 with a message for a CATEGORIES.tsv that cannot be
 * read or names a model twice. */
int psb_set_open(const char *dir, psb_set *set, char *err, size_t err_size);
void psb_set_close(psb_set *set);

/* Loads entry e: 1 on success, -1 with a message. out->name and
 * out->category point into e. */
int psb_load_entry(const psb_entry *e, psb_model *out, char *err, size_t err_size);

/* Whether a file can be opened for reading. */
int psb_file_exists(const char *path);

/* Writes s as a JSON string literal (quotes, escapes). */
void json_string(FILE *f, const char *s);

#endif /* MDC_QUALITY_COMMON_H */
