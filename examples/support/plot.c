/* SVG small multiples of sweep profiles: F(t), smoothed F, H(t) as a step
 * line on a secondary axis, and the critical points.
 *
 * Based on: X. Li, T. W. Toon, T. S. Tan, Z. Huang, "Decomposing Polygon
 * Meshes for Interactive Applications", I3D 2001 (Figure 9); P. S.
 * Heckbert, "Nice numbers for graph labels", Graphics Gems, 1990 (ticks at
 * 1, 2 or 5 times a power of ten); W3C, "Scalable Vector Graphics (SVG)
 * 1.1", 2011.
 */
#include "plot.h"
#include "errmsg.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define LEGEND_H 28.0
#define TITLE_H 30.0
#define PAD_L 58.0 /* room for the F tick labels */
#define PAD_R 50.0 /* room for the H tick labels and axis label */
#define PAD_T 26.0 /* panel title */
#define PAD_B 36.0 /* t tick labels and axis label */

void mdx_plot_options_init(mdx_plot_options *o)
{
    memset(o, 0, sizeof *o);
    o->f_label = "F(t)";
    o->t_label = "t";
    o->panel_width = 380;
    o->panel_height = 230;
}

/* Text content and attribute values: the five XML specials escaped, and
 * control characters (not allowed in XML 1.0) dropped. */
static void put_text(FILE *f, const char *s)
{
    for (; s && *s; ++s) {
        unsigned char c = (unsigned char)*s;
        switch (c) {
        case '&': fputs("&amp;", f); break;
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '"': fputs("&quot;", f); break;
        case '\'': fputs("&apos;", f); break;
        default:
            if (c >= 0x20 || c == '\t') fputc(c, f);
            break;
        }
    }
}

/* A number as SVG wants it: '.' as the decimal point whatever the locale,
 * two decimals, and never NaN. */
static void put_num(FILE *f, double v)
{
    char b[64];
    if (!isfinite(v)) v = 0.0;
    snprintf(b, sizeof b, "%.2f", v);
    for (char *c = b; *c; ++c)
        if (*c == ',') *c = '.';
    fputs(b, f);
}

/* A tick label: short, '.' as the decimal point. */
static void put_label(FILE *f, double v, double step)
{
    char b[64];
    int digits = 0;
    if (fabs(v) < step * 1e-6) {
        fputc('0', f);
        return;
    }
    while (digits < 8 && fabs(step * pow(10.0, digits) - floor(step * pow(10.0, digits) + 0.5)) > 1e-6)
        ++digits;
    if (fabs(v) >= 1e5 || (fabs(v) < 1e-3 && v != 0.0))
        snprintf(b, sizeof b, "%.3g", v);
    else
        snprintf(b, sizeof b, "%.*f", digits, v);
    for (char *c = b; *c; ++c)
        if (*c == ',') *c = '.';
    fputs(b, f);
}

static double nice_step(double range, int ticks)
{
    double raw = range / (ticks > 0 ? ticks : 1), mag, r;
    if (!(raw > 0.0) || !isfinite(raw)) return 1.0;
    mag = pow(10.0, floor(log10(raw)));
    r = raw / mag;
    return (r < 1.5 ? 1.0 : r < 3.0 ? 2.0 : r < 7.0 ? 5.0 : 10.0) * mag;
}

typedef struct axis {
    double lo, hi, step;
} axis;

static axis make_axis(double lo, double hi, int ticks, int integer)
{
    axis a;
    if (!(lo <= hi)) lo = hi = 0.0;
    if (hi - lo <= 0.0) {
        double pad = fabs(lo) > 0 ? fabs(lo) * 0.1 : 1.0;
        lo -= pad;
        hi += pad;
    }
    a.step = nice_step(hi - lo, ticks);
    if (integer && a.step < 1.0) a.step = 1.0;
    a.lo = floor(lo / a.step) * a.step;
    a.hi = ceil(hi / a.step) * a.step;
    return a;
}

static void range_of(const double *v, size_t n, double *lo, double *hi)
{
    for (size_t i = 0; i < n; ++i)
        if (isfinite(v[i])) {
            if (v[i] < *lo) *lo = v[i];
            if (v[i] > *hi) *hi = v[i];
        }
}

typedef struct frame {
    double x0, y0, w, h; /* plot area */
    axis t, f, hx;
} frame;

static double fx(const frame *fr, double t) { return fr->x0 + (t - fr->t.lo) / (fr->t.hi - fr->t.lo) * fr->w; }
static double fy(const frame *fr, double v) { return fr->y0 + fr->h - (v - fr->f.lo) / (fr->f.hi - fr->f.lo) * fr->h; }
static double hy(const frame *fr, double v) { return fr->y0 + fr->h - (v - fr->hx.lo) / (fr->hx.hi - fr->hx.lo) * fr->h; }

/* Draws t -> v as polylines broken at non-finite values. Long series are
 * thinned to the first, lowest, highest and last point of each pixel
 * column, which keeps every spike while bounding the file size. */
static void put_series(FILE *f, const frame *fr, const double *t, const double *v, size_t n,
                       const char *style)
{
    size_t i = 0;
    int thin = n > (size_t)(4 * fr->w);
    while (i < n) {
        while (i < n && !(isfinite(t[i]) && isfinite(v[i]))) ++i;
        if (i >= n) break;
        fprintf(f, "<polyline %s points=\"", style);
        while (i < n && isfinite(t[i]) && isfinite(v[i])) {
            if (!thin) {
                put_num(f, fx(fr, t[i]));
                fputc(',', f);
                put_num(f, fy(fr, v[i]));
                fputc(' ', f);
                ++i;
            } else {
                long col = (long)floor(fx(fr, t[i]));
                size_t first = i, lo = i, hi = i, last = i, sel[4];
                while (i < n && isfinite(t[i]) && isfinite(v[i]) && (long)floor(fx(fr, t[i])) == col) {
                    if (v[i] < v[lo]) lo = i;
                    if (v[i] > v[hi]) hi = i;
                    last = i++;
                }
                sel[0] = first;
                sel[1] = lo < hi ? lo : hi;
                sel[2] = lo < hi ? hi : lo;
                sel[3] = last;
                for (int k = 0; k < 4; ++k) {
                    if (k > 0 && sel[k] == sel[k - 1]) continue;
                    put_num(f, fx(fr, t[sel[k]]));
                    fputc(',', f);
                    put_num(f, fy(fr, v[sel[k]]));
                    fputc(' ', f);
                    }
            }
        }
        fputs("\"/>\n", f);
    }
}

static void put_h_steps(FILE *f, const frame *fr, const double *t, const uint32_t *h, size_t n)
{
    int open = 0;
    double prev_y = 0.0;
    for (size_t i = 0; i < n; ++i) {
        double x, y;
        if (!isfinite(t[i])) {
            if (open) fputs("\"/>\n", f);
            open = 0;
            continue;
        }
        x = fx(fr, t[i]);
        y = hy(fr, (double)h[i]);
        if (!open) {
            fputs("<polyline class=\"h\" points=\"", f);
            open = 1;
        } else {
            put_num(f, x);
            fputc(',', f);
            put_num(f, prev_y);
            fputc(' ', f);
        }
        put_num(f, x);
        fputc(',', f);
        put_num(f, y);
        fputc(' ', f);
        prev_y = y;
    }
    if (open) fputs("\"/>\n", f);
}

static void put_marker(FILE *f, int kind, double x, double y)
{
    if (kind == 2) {
        fputs("<path class=\"ct\" d=\"M", f);
        put_num(f, x);
        fputc(',', f);
        put_num(f, y - 5.0);
        fputs(" l4.5,8 h-9 z\"/>\n", f);
    } else {
        fputs("<circle class=\"cg\" cx=\"", f);
        put_num(f, x);
        fputs("\" cy=\"", f);
        put_num(f, y);
        fputs("\" r=\"3.2\"/>\n", f);
    }
}

static void put_panel(FILE *f, const mdx_profile *p, size_t index, double px, double py,
                      double pw, double ph, const mdx_plot_options *o)
{
    frame fr;
    double flo = INFINITY, fhi = -INFINITY, tlo = INFINITY, thi = -INFINITY;
    uint32_t hmax = 0;
    const double *fline = p->f_smooth ? p->f_smooth : p->f;
    fr.x0 = px + PAD_L;
    fr.y0 = py + PAD_T;
    fr.w = pw - PAD_L - PAD_R;
    fr.h = ph - PAD_T - PAD_B;
    range_of(p->t, p->count, &tlo, &thi);
    range_of(p->f, p->count, &flo, &fhi);
    if (p->f_smooth) range_of(p->f_smooth, p->count, &flo, &fhi);
    if (p->h)
        for (size_t i = 0; i < p->count; ++i)
            if (p->h[i] > hmax) hmax = p->h[i];
    if (flo > 0.0 && flo < 0.5 * fhi) flo = 0.0; /* start F at zero when that costs little */
    fr.t = make_axis(tlo, thi, 6, 0);
    fr.f = make_axis(flo, fhi, 4, 0);
    /* headroom above the largest loop count keeps H off the frame */
    fr.hx = make_axis(0.0, (hmax < 2 ? 2.0 : (double)hmax) + 1.0, 4, 1);

    fputs("<g>\n<text class=\"pt\" x=\"", f);
    put_num(f, fr.x0);
    fputs("\" y=\"", f);
    put_num(f, py + 16.0);
    fputs("\">", f);
    put_text(f, p->title ? p->title : "");
    fputs("</text>\n", f);
    /* frame, grid and ticks */
    fputs("<rect class=\"frame\" x=\"", f);
    put_num(f, fr.x0);
    fputs("\" y=\"", f);
    put_num(f, fr.y0);
    fputs("\" width=\"", f);
    put_num(f, fr.w);
    fputs("\" height=\"", f);
    put_num(f, fr.h);
    fputs("\"/>\n", f);
    for (double v = fr.f.lo; v <= fr.f.hi + fr.f.step * 1e-6; v += fr.f.step) {
        double y = fy(&fr, v);
        fputs("<line class=\"grid\" x1=\"", f);
        put_num(f, fr.x0);
        fputs("\" x2=\"", f);
        put_num(f, fr.x0 + fr.w);
        fputs("\" y1=\"", f);
        put_num(f, y);
        fputs("\" y2=\"", f);
        put_num(f, y);
        fputs("\"/>\n<text class=\"tl\" text-anchor=\"end\" x=\"", f);
        put_num(f, fr.x0 - 5.0);
        fputs("\" y=\"", f);
        put_num(f, y + 4.0);
        fputs("\">", f);
        put_label(f, v, fr.f.step);
        fputs("</text>\n", f);
    }
    for (double v = fr.t.lo; v <= fr.t.hi + fr.t.step * 1e-6; v += fr.t.step) {
        double x = fx(&fr, v);
        fputs("<line class=\"tick\" x1=\"", f);
        put_num(f, x);
        fputs("\" x2=\"", f);
        put_num(f, x);
        fputs("\" y1=\"", f);
        put_num(f, fr.y0 + fr.h);
        fputs("\" y2=\"", f);
        put_num(f, fr.y0 + fr.h + 4.0);
        fputs("\"/>\n<text class=\"tl\" text-anchor=\"middle\" x=\"", f);
        put_num(f, x);
        fputs("\" y=\"", f);
        put_num(f, fr.y0 + fr.h + 16.0);
        fputs("\">", f);
        put_label(f, v, fr.t.step);
        fputs("</text>\n", f);
    }
    if (p->h)
        for (double v = fr.hx.lo; v <= fr.hx.hi + 1e-6; v += fr.hx.step) {
            double y = hy(&fr, v);
            fputs("<line class=\"htick\" x1=\"", f);
            put_num(f, fr.x0 + fr.w);
            fputs("\" x2=\"", f);
            put_num(f, fr.x0 + fr.w + 4.0);
            fputs("\" y1=\"", f);
            put_num(f, y);
            fputs("\" y2=\"", f);
            put_num(f, y);
            fputs("\"/>\n<text class=\"hl\" x=\"", f);
            put_num(f, fr.x0 + fr.w + 7.0);
            fputs("\" y=\"", f);
            put_num(f, y + 4.0);
            fputs("\">", f);
            put_label(f, v, fr.hx.step);
            fputs("</text>\n", f);
        }
    /* axis labels */
    fputs("<text class=\"al\" text-anchor=\"middle\" x=\"", f);
    put_num(f, fr.x0 + 0.5 * fr.w);
    fputs("\" y=\"", f);
    put_num(f, fr.y0 + fr.h + 30.0);
    fputs("\">", f);
    put_text(f, o->t_label);
    fputs("</text>\n<text class=\"al\" text-anchor=\"middle\" transform=\"translate(", f);
    put_num(f, px + 14.0);
    fputc(',', f);
    put_num(f, fr.y0 + 0.5 * fr.h);
    fputs(") rotate(-90)\">", f);
    put_text(f, o->f_label);
    fputs("</text>\n", f);
    if (p->h) {
        fputs("<text class=\"al hc\" text-anchor=\"middle\" transform=\"translate(", f);
        put_num(f, px + pw - 16.0);
        fputc(',', f);
        put_num(f, fr.y0 + 0.5 * fr.h);
        fputs(") rotate(90)\">H(t)</text>\n", f);
    }
    /* data, clipped to the plot area */
    fprintf(f, "<clipPath id=\"clip%zu\"><rect x=\"", index);
    put_num(f, fr.x0 - 6.0);
    fputs("\" y=\"", f);
    put_num(f, fr.y0 - 6.0);
    fputs("\" width=\"", f);
    put_num(f, fr.w + 12.0);
    fputs("\" height=\"", f);
    put_num(f, fr.h + 12.0);
    fprintf(f, "\"/></clipPath>\n<g clip-path=\"url(#clip%zu)\">\n", index);
    if (p->h) put_h_steps(f, &fr, p->t, p->h, p->count);
    if (p->f_smooth) put_series(f, &fr, p->t, p->f, p->count, "class=\"fraw\"");
    put_series(f, &fr, p->t, fline, p->count, "class=\"f\"");
    if (p->critical)
        for (size_t i = 0; i < p->count; ++i)
            if (p->critical[i] && isfinite(p->t[i]) && isfinite(fline[i])) {
                double x = fx(&fr, p->t[i]);
                fputs("<line class=\"cl\" x1=\"", f);
                put_num(f, x);
                fputs("\" x2=\"", f);
                put_num(f, x);
                fputs("\" y1=\"", f);
                put_num(f, fr.y0);
                fputs("\" y2=\"", f);
                put_num(f, fr.y0 + fr.h);
                fputs("\"/>\n", f);
                put_marker(f, p->critical[i] >= 2 ? 2 : 1, x, fy(&fr, fline[i]));
            }
    fputs("</g>\n</g>\n", f);
}

static void put_legend_item(FILE *f, double x, double y, const char *kind, const char *text)
{
    if (!strcmp(kind, "cg") || !strcmp(kind, "ct")) {
        put_marker(f, kind[1] == 't' ? 2 : 1, x + 12.0, y - 4.0);
    } else {
        fputs("<line class=\"", f);
        fputs(kind, f);
        fputs("\" x1=\"", f);
        put_num(f, x);
        fputs("\" x2=\"", f);
        put_num(f, x + 24.0);
        fputs("\" y1=\"", f);
        put_num(f, y - 4.0);
        fputs("\" y2=\"", f);
        put_num(f, y - 4.0);
        fputs("\"/>\n", f);
    }
    fputs("<text class=\"lg\" x=\"", f);
    put_num(f, x + 30.0);
    fputs("\" y=\"", f);
    put_num(f, y);
    fputs("\">", f);
    put_text(f, text);
    fputs("</text>\n", f);
}

int mdx_plot_profiles_svg(const char *path, const mdx_profile *profiles, size_t count,
                          const mdx_plot_options *opt, char *err, size_t err_size)
{
    mdx_plot_options o;
    unsigned cols, rows;
    double W, H, top;
    FILE *f;
    int any_smooth = 0, any_h = 0, any_crit = 0;
    if (opt)
        o = *opt;
    else
        mdx_plot_options_init(&o);
    if (!o.f_label) o.f_label = "F(t)";
    if (!o.t_label) o.t_label = "t";
    if (o.panel_width < 160) o.panel_width = 160;
    if (o.panel_height < 120) o.panel_height = 120;
    if (!path || (count && !profiles)) {
        mdx_set_err(err, err_size, "no path or no profiles");
        return 1;
    }
    for (size_t i = 0; i < count; ++i) {
        if (profiles[i].count && (!profiles[i].t || !profiles[i].f)) {
            mdx_set_err(err, err_size, "profile %zu has no t or F array", i);
            return 1;
        }
        any_smooth |= profiles[i].f_smooth != NULL;
        any_h |= profiles[i].h != NULL;
        any_crit |= profiles[i].critical != NULL;
    }
    cols = o.columns;
    if (cols == 0) cols = count <= 1 ? 1 : count <= 4 ? 2 : count <= 9 ? 3 : 4;
    if (cols > count && count > 0) cols = (unsigned)count;
    if (cols == 0) cols = 1;
    rows = count ? (unsigned)((count + cols - 1) / cols) : 1;
    top = (o.title ? TITLE_H : 6.0) + LEGEND_H;
    W = (double)cols * o.panel_width + 20.0;
    H = top + (double)rows * o.panel_height + 10.0;

    f = fopen(path, "wb");
    if (!f) {
        mdx_set_err(err, err_size, "cannot create %s", path);
        return 1;
    }
    fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n", f);
    fputs("<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"", f);
    put_num(f, W);
    fputs("\" height=\"", f);
    put_num(f, H);
    fputs("\" viewBox=\"0 0 ", f);
    put_num(f, W);
    fputc(' ', f);
    put_num(f, H);
    fputs("\" font-family=\"Helvetica, Arial, sans-serif\">\n", f);
    fputs("<style>\n"
          ".frame{fill:#fff;stroke:#444;stroke-width:1}\n"
          ".grid{stroke:#e4e4e4;stroke-width:1}\n"
          ".tick,.htick{stroke:#444;stroke-width:1}\n"
          ".tl{font-size:10px;fill:#333}\n"
          ".hl{font-size:10px;fill:#c0392b}\n"
          ".al{font-size:11px;fill:#222}\n"
          ".hc{fill:#c0392b}\n"
          ".pt{font-size:12px;font-weight:bold;fill:#111}\n"
          ".ft{font-size:15px;font-weight:bold;fill:#111}\n"
          ".lg{font-size:11px;fill:#222}\n"
          ".f{fill:none;stroke:#111;stroke-width:1.3;stroke-linejoin:round}\n"
          ".fraw{fill:none;stroke:#9aa7b8;stroke-width:0.8}\n"
          ".h{fill:none;stroke:#c0392b;stroke-width:1.1}\n"
          ".cl{stroke:#f0a030;stroke-width:0.6;stroke-dasharray:2,2}\n"
          ".cg{fill:#f39c12;stroke:#7a4a00;stroke-width:0.8}\n"
          ".ct{fill:#2e86de;stroke:#0b3d6b;stroke-width:0.8}\n"
          "</style>\n",
          f);
    fputs("<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n", f);
    if (o.title) {
        fputs("<text class=\"ft\" x=\"12\" y=\"21\">", f);
        put_text(f, o.title);
        fputs("</text>\n", f);
    }
    {
        double lx = 12.0, ly = top - 8.0;
        put_legend_item(f, lx, ly, "f", any_smooth ? "F(t) smoothed" : "F(t)");
        lx += 130.0;
        if (any_smooth) {
            put_legend_item(f, lx, ly, "fraw", "F(t) raw");
            lx += 100.0;
        }
        if (any_h) {
            put_legend_item(f, lx, ly, "h", "H(t): loops (right axis)");
            lx += 180.0;
        }
        if (any_crit) {
            put_legend_item(f, lx, ly, "cg", "geometric critical point");
            lx += 185.0;
            put_legend_item(f, lx, ly, "ct", "topological critical point");
        }
    }
    if (count == 0) {
        fputs("<text class=\"al\" x=\"12\" y=\"", f);
        put_num(f, top + 20.0);
        fputs("\">no swept branches</text>\n", f);
    }
    for (size_t i = 0; i < count; ++i) {
        double px = 10.0 + (double)(i % cols) * o.panel_width;
        double py = top + (double)(i / cols) * o.panel_height;
        put_panel(f, profiles + i, i, px, py, o.panel_width, o.panel_height, &o);
    }
    fputs("</svg>\n", f);
    if (ferror(f) | fclose(f)) {
        mdx_set_err(err, err_size, "cannot write %s", path);
        remove(path);
        return 1;
    }
    return 0;
}

void mdx_profiles_free(mdx_profile *profiles, size_t count)
{
    if (!profiles) return;
    for (size_t i = 0; i < count; ++i) {
        free((void *)profiles[i].title);
        free((void *)profiles[i].t);
        free((void *)profiles[i].f);
        free((void *)profiles[i].f_smooth);
        free((void *)profiles[i].h);
        free((void *)profiles[i].critical);
    }
    free(profiles);
}

int mdx_profiles_from_decomp(const mdc_decomp *decomp, mdx_profile **out, size_t *count,
                             char *err, size_t err_size)
{
    size_t nb = decomp ? mdc_decomp_branch_count(decomp) : 0, k = 0;
    mdx_profile *p;
    *out = NULL;
    *count = 0;
    if (nb == 0) return 0;
    p = (mdx_profile *)calloc(nb, sizeof *p);
    if (!p) goto oom;
    for (size_t b = 0; b < nb; ++b) {
        size_t n = 0;
        const mdc_sweep_sample *s = mdc_decomp_sweep_samples(decomp, b, &n);
        double *t, *f, *fs;
        uint32_t *h, *c;
        char *title;
        if (!s || n == 0) continue;
        t = (double *)malloc(n * sizeof *t);
        f = (double *)malloc(n * sizeof *f);
        fs = (double *)malloc(n * sizeof *fs);
        h = (uint32_t *)malloc(n * sizeof *h);
        c = (uint32_t *)malloc(n * sizeof *c);
        title = (char *)malloc(64);
        p[k].t = t;
        p[k].f = f;
        p[k].f_smooth = fs;
        p[k].h = h;
        p[k].critical = c;
        p[k].title = title;
        p[k].count = n;
        ++k;
        if (!t || !f || !fs || !h || !c || !title) {
            mdx_profiles_free(p, k);
            goto oom;
        }
        for (size_t i = 0; i < n; ++i) {
            t[i] = s[i].t;
            f[i] = s[i].f;
            fs[i] = s[i].f_smooth;
            h[i] = s[i].h;
            c[i] = s[i].critical;
        }
        snprintf(title, 64, "branch %zu (%zu samples)", b, n);
    }
    *out = p;
    *count = k;
    return 0;
oom:
    mdx_set_err(err, err_size, "out of memory");
    return 1;
}
