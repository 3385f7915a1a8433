/* The page of meshdecomp --html (viewer.h): the template viewer.html, built
 * into the program by embed.cmake, with its three markers replaced by the
 * title and the two .glb files in base64. */
#include "viewer.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

extern const unsigned char mdx_viewer_page[];
extern const size_t mdx_viewer_page_size;

typedef struct membuf {
    unsigned char *data;
    size_t size, cap;
} membuf;

static int mem_sink(void *user, const void *data, size_t size)
{
    membuf *b = (membuf *)user;
    if (size > b->cap - b->size) {
        size_t cap = b->cap ? b->cap : 65536;
        unsigned char *p;
        while (cap - b->size < size) {
            if (cap > (size_t)-1 / 2) return 1;
            cap *= 2;
        }
        p = (unsigned char *)realloc(b->data, cap);
        if (!p) return 1;
        b->data = p;
        b->cap = cap;
    }
    memcpy(b->data + b->size, data, size);
    b->size += size;
    return 0;
}

/* Base64 in lines of 76 characters (the page ignores white space). */
static void put_base64(FILE *f, const unsigned char *d, size_t n)
{
    static const char digits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    char line[80];
    size_t k = 0;
    for (size_t i = 0; i < n; i += 3) {
        unsigned w = (unsigned)d[i] << 16 | (i + 1 < n ? (unsigned)d[i + 1] << 8 : 0) | (i + 2 < n ? d[i + 2] : 0);
        line[k++] = digits[w >> 18];
        line[k++] = digits[(w >> 12) & 63];
        line[k++] = i + 1 < n ? digits[(w >> 6) & 63] : '=';
        line[k++] = i + 2 < n ? digits[w & 63] : '=';
        if (k == 76 || i + 3 >= n) {
            line[k++] = '\n';
            fwrite(line, 1, k, f);
            k = 0;
        }
    }
}

static void put_num(FILE *f, double v)
{
    if (isfinite(v)) fprintf(f, "%.6g", v);
    else fputs("null", f);
}

/* The sweep profile F(t) of each component's branch, as JSON: a click on
 * a part shows where along its branch the cut fell. Numbers are printed in
 * the C locale, which this program never changes. */
static void put_profiles(FILE *f, const mdc_decomp *dc)
{
    size_t nc = dc ? mdc_decomp_component_count(dc) : 0, nb = dc ? mdc_decomp_branch_count(dc) : 0;
    fputs("{\"components\":[", f);
    for (size_t c = 0; c < nc; ++c) {
        mdc_component_info ci;
        ci.struct_size = sizeof ci;
        if (c) fputc(',', f);
        if (mdc_decomp_get_component(dc, c, &ci) != MDC_OK || ci.branch == MDC_MESH_NONE || ci.branch >= nb) {
            fputs("null", f);
            continue;
        }
        fprintf(f, "{\"branch\":%lu,\"t0\":", (unsigned long)ci.branch);
        put_num(f, ci.t_begin);
        fputs(",\"t1\":", f);
        put_num(f, ci.t_end);
        fputc('}', f);
    }
    fputs("],\"branches\":[", f);
    for (size_t b = 0; b < nb; ++b) {
        size_t n = 0;
        const mdc_sweep_sample *s = mdc_decomp_sweep_samples(dc, b, &n);
        if (b) fputc(',', f);
        fputs("{\"t\":[", f);
        for (size_t i = 0; s && i < n; ++i) {
            if (i) fputc(',', f);
            put_num(f, s[i].t);
        }
        fputs("],\"f\":[", f);
        for (size_t i = 0; s && i < n; ++i) {
            if (i) fputc(',', f);
            put_num(f, s[i].f);
        }
        fputs("],\"critical\":[", f);
        for (size_t i = 0, k = 0; s && i < n; ++i)
            if (s[i].critical) fprintf(f, k++ ? ",%zu" : "%zu", i);
        fputs("]}", f);
    }
    fputs("]}", f);
}

static void put_escaped(FILE *f, const char *s)
{
    for (; *s; ++s) {
        unsigned char c = (unsigned char)*s;
        if (c == '<') fputs("&lt;", f);
        else if (c == '>') fputs("&gt;", f);
        else if (c == '&') fputs("&amp;", f);
        else if (c == '"') fputs("&quot;", f);
        else if (c < 0x20) fputc('?', f);
        else fputc(c, f);
    }
}

int mdx_viewer_write_html(const char *path, const mdc_mesh *mesh, const uint32_t *labels,
                          const mdc_decomp *decomp, const char *title, int up_axis, char *err,
                          size_t err_size)
{
    membuf glb = {NULL, 0, 0}, skel = {NULL, 0, 0};
    mdc_write_params wp;
    mdc_diag d;
    mdc_status st;
    const char *p = (const char *)mdx_viewer_page, *end = p + mdx_viewer_page_size;
    FILE *f;
    int bad;
    MDC_WRITE_PARAMS_INIT(&wp);
    wp.up_axis = up_axis;
    st = mdc_mesh_write(mesh, MDC_FORMAT_GLB, labels, &wp, mem_sink, &glb, &d);
    if (st == MDC_OK && decomp) st = mdc_skeleton_write(decomp, MDC_FORMAT_GLB, &wp, mem_sink, &skel, &d);
    if (st != MDC_OK) {
        snprintf(err, err_size, "%s (%s)", d.message, mdc_status_name(st));
        free(glb.data);
        free(skel.data);
        return 1;
    }
    f = fopen(path, "wb");
    if (!f) {
        snprintf(err, err_size, "%s: cannot create the file", path);
        free(glb.data);
        free(skel.data);
        return 1;
    }
    while (p < end) {
        const char *m = strstr(p, "@MDC_");
        if (!m || m >= end) m = end;
        fwrite(p, 1, (size_t)(m - p), f);
        if (m == end) break;
        if (strncmp(m, "@MDC_TITLE@", 11) == 0) {
            put_escaped(f, title ? title : "mesh");
            p = m + 11;
        } else if (strncmp(m, "@MDC_MESH@", 10) == 0) {
            put_base64(f, glb.data, glb.size);
            p = m + 10;
        } else if (strncmp(m, "@MDC_PROFILES@", 14) == 0) {
            put_profiles(f, decomp);
            p = m + 14;
        } else if (strncmp(m, "@MDC_SKELETON@", 14) == 0) {
            put_base64(f, skel.data, skel.size);
            p = m + 14;
        } else {
            fputc('@', f);
            p = m + 1;
        }
    }
    free(glb.data);
    free(skel.data);
    bad = ferror(f);
    bad |= fclose(f) != 0;
    if (bad) {
        remove(path);
        snprintf(err, err_size, "%s: cannot write the file", path);
        return 1;
    }
    return 0;
}
