/* What the quality programs share: the Princeton Segmentation Benchmark
 * models of the shared data folder with their human segmentations, and JSON
 * string output. Public API only. */
#ifndef MDC_QUALITY_COMMON_H
#define MDC_QUALITY_COMMON_H

#include "meshdecomp/meshdecomp.h"

#include <stddef.h>
#include <stdio.h>

#define PSB_MAX_HUMANS 64

typedef struct psb_model {
    const char *name;       /* "psb_ant_81" */
    mdc_mesh *mesh;         /* read with cleanup off: triangle i = face i */
    size_t faces;
    uint32_t *humans[PSB_MAX_HUMANS]; /* faces labels each, from the .seg */
    size_t human_count;
} psb_model;

/* The models this folder is known to hold, in table order. */
size_t psb_model_count(void);
const char *psb_model_name(size_t i);

/* Loads DIR/NAME.obj and DIR/seg/NAME/<number>_<k>.seg for k = 0, 1, ...
 * until one is missing. Returns 1 on success, 0 when the mesh file does not
 * exist (nothing to report), -1 on any other failure with a one-line
 * message in err. */
int psb_load(const char *dir, const char *name, psb_model *out, char *err, size_t err_size);
void psb_free(psb_model *m);

/* Whether a file can be opened for reading. */
int psb_file_exists(const char *path);

/* Writes s as a JSON string literal (quotes, escapes). */
void json_string(FILE *f, const char *s);

#endif /* MDC_QUALITY_COMMON_H */
