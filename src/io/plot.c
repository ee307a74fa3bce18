/*
 * plot.c - small self-contained SVG charts for `suffsim report`: x-y plots
 * (lines and/or markers, optional log x, shaded horizontal bands), bar
 * charts over named categories and category maps (a grid of coloured
 * cells, e.g. the REV map mass x diameter).  No fonts, scripts or links
 * outside the SVG: the output renders in any browser without network.
 *
 * Non-finite values are never drawn (a NaN y breaks a line, as gnuplot and
 * matplotlib do); an empty plot still renders its frame and a note.
 */
#include "io_image.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { KIND_XY, KIND_BARS, KIND_MAP };

typedef struct plot_series {
    char *name;
    size_t n;
    double *x, *y;
    double *e; /* half-length of the error bar at each point, or NULL */
    int style;
} plot_series;

typedef struct plot_band {
    double y0, y1;
    char *label;
} plot_band;

struct io_plot {
    int kind;
    char *title, *xlabel, *ylabel;
    int logx;
    int fixed_y;
    double ylo, yhi;
    plot_series *ser;
    size_t nser;
    plot_band *band;
    size_t nband;
    /* bars and maps */
    size_t nx, ny;
    char **xl, **yl;
    double *v;   /* bars: nx values; map: ny * nx, row-major, row 0 at the bottom */
    char **text; /* map: a label per cell, or NULL */
    char *legend[2];
};

/* A categorical palette readable by people with the common colour-vision
 * deficiencies (Okabe & Ito 2008). */
static const char *const kColour[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                      "#E69F00", "#56B4E9", "#000000", "#F0E442"};
enum { NCOLOUR = sizeof kColour / sizeof kColour[0] };

static const char *const kBandFill[] = {"#d9f0d3", "#f7f7c6", "#fde0c5", "#f4c7c3"};

enum { W = 680, H = 420, ML = 72, MR = 170, MT = 40, MB = 58 };

static char *dupstr(const char *s)
{
    if (!s)
        s = "";
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

io_plot *io_plot_create(const char *title, const char *xlabel, const char *ylabel)
{
    io_plot *p = calloc(1, sizeof *p);
    if (!p)
        return NULL;
    p->title = dupstr(title);
    p->xlabel = dupstr(xlabel);
    p->ylabel = dupstr(ylabel);
    if (!p->title || !p->xlabel || !p->ylabel) {
        io_plot_destroy(p);
        return NULL;
    }
    return p;
}

static void free_strv(char **v, size_t n)
{
    if (!v)
        return;
    for (size_t i = 0; i < n; i++)
        free(v[i]);
    free(v);
}

void io_plot_destroy(io_plot *p)
{
    if (!p)
        return;
    for (size_t i = 0; i < p->nser; i++) {
        free(p->ser[i].name);
        free(p->ser[i].x);
        free(p->ser[i].y);
        free(p->ser[i].e);
    }
    free(p->ser);
    for (size_t i = 0; i < p->nband; i++)
        free(p->band[i].label);
    free(p->band);
    free_strv(p->xl, p->nx);
    free_strv(p->yl, p->ny);
    free_strv(p->text, p->nx * p->ny);
    free(p->v);
    free(p->legend[0]);
    free(p->legend[1]);
    free(p->title);
    free(p->xlabel);
    free(p->ylabel);
    free(p);
}

void io_plot_logx(io_plot *p, int on)
{
    p->logx = on;
}

void io_plot_yrange(io_plot *p, double lo, double hi)
{
    p->fixed_y = 1;
    p->ylo = lo;
    p->yhi = hi;
}

int io_plot_xy(io_plot *p, const char *name, size_t n, const double *x, const double *y, int style)
{
    plot_series *s = realloc(p->ser, (p->nser + 1) * sizeof *s);
    if (!s)
        return CORE_ENOMEM;
    p->ser = s;
    s = &p->ser[p->nser];
    memset(s, 0, sizeof *s);
    s->name = dupstr(name);
    s->x = malloc((n ? n : 1) * sizeof *s->x);
    s->y = malloc((n ? n : 1) * sizeof *s->y);
    if (!s->name || !s->x || !s->y) {
        free(s->name);
        free(s->x);
        free(s->y);
        return CORE_ENOMEM;
    }
    if (n) {
        memcpy(s->x, x, n * sizeof *x);
        memcpy(s->y, y, n * sizeof *y);
    }
    s->n = n;
    s->style = style ? style : IO_PLOT_LINES | IO_PLOT_MARKERS;
    p->nser++;
    p->kind = KIND_XY;
    return CORE_OK;
}

int io_plot_xy_err(io_plot *p, const char *name, size_t n, const double *x, const double *y,
                   const double *e, int style)
{
    int rc = io_plot_xy(p, name, n, x, y, style);
    if (rc || !e)
        return rc;
    plot_series *s = &p->ser[p->nser - 1];
    if (!(s->e = malloc((n ? n : 1) * sizeof *s->e)))
        return CORE_ENOMEM;
    if (n)
        memcpy(s->e, e, n * sizeof *e);
    return CORE_OK;
}

int io_plot_band(io_plot *p, double y0, double y1, const char *label)
{
    plot_band *b = realloc(p->band, (p->nband + 1) * sizeof *b);
    if (!b)
        return CORE_ENOMEM;
    p->band = b;
    b[p->nband].y0 = y0;
    b[p->nband].y1 = y1;
    b[p->nband].label = dupstr(label);
    if (!b[p->nband].label)
        return CORE_ENOMEM;
    p->nband++;
    return CORE_OK;
}

static char **copy_strv(size_t n, const char *const *src)
{
    char **v = calloc(n ? n : 1, sizeof *v);
    if (!v)
        return NULL;
    for (size_t i = 0; i < n; i++)
        if (!(v[i] = dupstr(src ? src[i] : ""))) {
            free_strv(v, i);
            return NULL;
        }
    return v;
}

int io_plot_bars(io_plot *p, size_t n, const char *const *labels, const double *values)
{
    free_strv(p->xl, p->nx);
    free(p->v);
    p->nx = n;
    p->xl = copy_strv(n, labels);
    p->v = malloc((n ? n : 1) * sizeof *p->v);
    if (!p->xl || !p->v)
        return CORE_ENOMEM;
    if (n)
        memcpy(p->v, values, n * sizeof *values);
    p->kind = KIND_BARS;
    return CORE_OK;
}

int io_plot_map(io_plot *p, size_t nx, const char *const *xlabels, size_t ny,
                const char *const *ylabels, const double *v, const char *const *text,
                const char *legend0, const char *legend1)
{
    if (p->xl || p->yl)
        return CORE_EINVAL;
    p->nx = nx;
    p->ny = ny;
    p->xl = copy_strv(nx, xlabels);
    p->yl = copy_strv(ny, ylabels);
    p->v = malloc((nx * ny > 0 ? nx * ny : 1) * sizeof *p->v);
    p->text = text ? copy_strv(nx * ny, text) : NULL;
    p->legend[0] = dupstr(legend0);
    p->legend[1] = dupstr(legend1);
    if (!p->xl || !p->yl || !p->v || (text && !p->text) || !p->legend[0] || !p->legend[1])
        return CORE_ENOMEM;
    if (nx * ny > 0)
        memcpy(p->v, v, nx * ny * sizeof *v);
    p->kind = KIND_MAP;
    return CORE_OK;
}

/* ---- writing */

static void text(core_buf *b, double x, double y, const char *anchor, const char *extra,
                 const char *s)
{
    core_buf_printf(b, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"%s\"%s%s>", x, y, anchor,
                    extra ? " " : "", extra ? extra : "");
    core_buf_puts_xml(b, s);
    core_buf_puts(b, "</text>\n");
}

/* A "nice" tick step (1, 2 or 5 times a power of ten) for about n ticks. */
static double nice_step(double range, int n)
{
    double raw = range / n, mag = pow(10, floor(log10(raw))), f = raw / mag;
    return (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * mag;
}

/* The number of ticks lo, lo + step, lo + 2 step, ... up to hi (and a hair
 * beyond, for rounding): counted, not reached by adding up step, which
 * drifts, and never ends where step underflows to 0 or is lost beside lo. */
static int nticks(double lo, double hi, double step)
{
    double n = floor((hi - lo) / step + 1e-9) + 1;
    return step > 0 && n >= 1 ? (int)fmin(n, 1000) : 0;
}

static void fmt_num(char *buf, size_t n, double v)
{
    if (fabs(v) < 1e-12)
        v = 0;
    snprintf(buf, n, "%.6g", v);
}

typedef struct frame {
    double x0, x1, y0, y1; /* data range (log10 for a log axis) */
    int logx;
} frame;

static double px(const frame *f, double x)
{
    if (f->logx)
        x = log10(x);
    return ML + (x - f->x0) / (f->x1 - f->x0) * (W - ML - MR);
}

static double py(const frame *f, double y)
{
    return H - MB - (y - f->y0) / (f->y1 - f->y0) * (H - MT - MB);
}

static void widen(double *lo, double *hi)
{
    if (!(*lo <= *hi)) {
        *lo = 0;
        *hi = 1;
    } else if (*hi - *lo < 1e-12 * (fabs(*lo) + fabs(*hi)) || *hi == *lo) {
        double d = *lo != 0 ? 0.1 * fabs(*lo) : 1;
        *lo -= d;
        *hi += d;
    }
}

/* The horizontal grid lines and their labels, every ys from f's y0 (added up
 * as before: the ticks' text is unchanged); dark_zero draws y = 0 darker. */
static void y_grid(core_buf *b, const frame *f, double L, double R, double ys, int dark_zero)
{
    char buf[64];
    double ty = f->y0;
    for (int k = 0, n = nticks(f->y0, f->y1, ys); k < n; k++) {
        double y = ty;
        core_buf_printf(
            b, "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"%s\"/>\n", L, R,
            py(f, y), py(f, y), dark_zero && fabs(y) < 1e-9 * ys ? "#333" : "#ddd");
        fmt_num(buf, sizeof buf, y);
        text(b, L - 6, py(f, y) + 4, "end", NULL, buf);
        ty += ys;
    }
}

static void header(core_buf *b, const io_plot *p)
{
    core_buf_printf(b,
                    "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" "
                    "viewBox=\"0 0 %d %d\" font-family=\"sans-serif\" font-size=\"12\" "
                    "role=\"img\">\n<title>",
                    W, H, W, H);
    core_buf_puts_xml(b, p->title);
    core_buf_printf(b, "</title>\n<rect width=\"%d\" height=\"%d\" fill=\"white\"/>\n", W, H);
    text(b, W / 2.0, 22, "middle", "font-size=\"14\" font-weight=\"bold\"", p->title);
}

static void axes_labels(core_buf *b, const io_plot *p)
{
    text(b, ML + (W - ML - MR) / 2.0, H - 14, "middle", NULL, p->xlabel);
    core_buf_printf(b, "<text transform=\"translate(18,%.1f) rotate(-90)\" text-anchor=\"middle\">",
                    MT + (H - MT - MB) / 2.0);
    core_buf_puts_xml(b, p->ylabel);
    core_buf_puts(b, "</text>\n");
}

static void write_xy(core_buf *b, const io_plot *p)
{
    frame f = {INFINITY, -INFINITY, INFINITY, -INFINITY, p->logx};
    size_t npts = 0;
    for (size_t i = 0; i < p->nser; i++)
        for (size_t k = 0; k < p->ser[i].n; k++) {
            double x = p->ser[i].x[k], y = p->ser[i].y[k];
            if (!isfinite(x) || !isfinite(y) || (p->logx && !(x > 0)))
                continue;
            double lx = p->logx ? log10(x) : x;
            double e = p->ser[i].e && isfinite(p->ser[i].e[k]) ? fabs(p->ser[i].e[k]) : 0.0;
            f.x0 = fmin(f.x0, lx);
            f.x1 = fmax(f.x1, lx);
            f.y0 = fmin(f.y0, y - e);
            f.y1 = fmax(f.y1, y + e);
            npts++;
        }
    for (size_t i = 0; i < p->nband; i++) {
        if (isfinite(p->band[i].y0))
            f.y0 = fmin(f.y0, p->band[i].y0);
        if (isfinite(p->band[i].y1) && npts)
            f.y1 = fmax(f.y1, fmin(p->band[i].y1, 1.2 * f.y1 + 1));
    }
    if (p->fixed_y) {
        f.y0 = p->ylo;
        f.y1 = p->yhi;
    }
    widen(&f.x0, &f.x1);
    widen(&f.y0, &f.y1);
    /* Round the y range out to ticks; x too on a linear axis. */
    double ys = nice_step(f.y1 - f.y0, 5);
    if (!p->fixed_y) {
        f.y0 = floor(f.y0 / ys + 1e-9) * ys;
        f.y1 = ceil(f.y1 / ys - 1e-9) * ys;
    }
    double xs = p->logx ? 1 : nice_step(f.x1 - f.x0, 6);
    if (!p->logx && xs < 1) { /* integral x (steps, counts): integral ticks */
        int integral = npts > 0;
        for (size_t i = 0; i < p->nser && integral; i++)
            for (size_t k = 0; k < p->ser[i].n; k++)
                if (isfinite(p->ser[i].x[k]) && p->ser[i].x[k] != floor(p->ser[i].x[k]))
                    integral = 0;
        if (integral)
            xs = 1;
    }
    if (p->logx) {
        f.x0 = floor(f.x0 + 1e-9);
        f.x1 = ceil(f.x1 - 1e-9);
        if (f.x1 <= f.x0)
            f.x1 = f.x0 + 1;
    } else {
        f.x0 = floor(f.x0 / xs + 1e-9) * xs;
        f.x1 = ceil(f.x1 / xs - 1e-9) * xs;
    }
    double L = ML, R = W - MR, T = MT, B = H - MB;
    core_buf_printf(b,
                    "<clipPath id=\"c\"><rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\"/>"
                    "</clipPath>\n",
                    ML, MT, W - ML - MR, H - MT - MB);
    /* bands */
    for (size_t i = 0; i < p->nband; i++) {
        double y0 = fmax(p->band[i].y0, f.y0), y1 = fmin(p->band[i].y1, f.y1);
        if (!(y1 > y0))
            continue;
        core_buf_printf(
            b, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"%s\"/>\n", L,
            py(&f, y1), R - L, py(&f, y0) - py(&f, y1), kBandFill[i % 4]);
        text(b, R - 4, py(&f, y1) + 13, "end", "fill=\"#555\" font-size=\"11\"", p->band[i].label);
    }
    /* grid and ticks */
    y_grid(b, &f, L, R, ys, 0);
    char buf[64];
    double tx = f.x0; /* added up as before: the ticks' text is unchanged */
    for (int k = 0, n = nticks(f.x0, f.x1, xs); k < n; k++) {
        double x = tx;
        double X = ML + (x - f.x0) / (f.x1 - f.x0) * (W - ML - MR);
        core_buf_printf(b,
                        "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>\n",
                        X, X, T, B);
        fmt_num(buf, sizeof buf, p->logx ? pow(10, x) : x);
        text(b, X, B + 16, "middle", NULL, buf);
        tx += xs;
    }
    core_buf_printf(b,
                    "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" "
                    "stroke=\"#333\"/>\n",
                    L, T, R - L, B - T);
    axes_labels(b, p);
    if (!npts)
        text(b, (L + R) / 2, (T + B) / 2, "middle", "fill=\"#888\"", "no data");
    /* series */
    for (size_t i = 0; i < p->nser; i++) {
        const plot_series *s = &p->ser[i];
        const char *col = kColour[i % NCOLOUR];
        if (s->style & IO_PLOT_LINES) {
            int open = 0;
            for (size_t k = 0; k < s->n; k++) {
                double x = s->x[k], y = s->y[k];
                int ok = isfinite(x) && isfinite(y) && (!p->logx || x > 0);
                if (!ok) {
                    if (open)
                        core_buf_puts(b, "\"/>\n");
                    open = 0;
                    continue;
                }
                if (!open)
                    core_buf_printf(b,
                                    "<polyline clip-path=\"url(#c)\" fill=\"none\" stroke=\"%s\" "
                                    "stroke-width=\"1.8\" points=\"",
                                    col);
                core_buf_printf(b, "%s%.1f,%.1f", open ? " " : "", px(&f, x), py(&f, y));
                open = 1;
            }
            if (open)
                core_buf_puts(b, "\"/>\n");
        }
        if (s->style & IO_PLOT_MARKERS)
            for (size_t k = 0; k < s->n; k++) {
                double x = s->x[k], y = s->y[k];
                if (!isfinite(x) || !isfinite(y) || (p->logx && !(x > 0)) || y < f.y0 || y > f.y1)
                    continue;
                core_buf_printf(b, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3\" fill=\"%s\"/>\n",
                                px(&f, x), py(&f, y), col);
            }
        if (s->e) /* error bars: a vertical line with short caps */
            for (size_t k = 0; k < s->n; k++) {
                double x = s->x[k], y = s->y[k], e = s->e[k];
                if (!isfinite(x) || !isfinite(y) || !isfinite(e) || !(e > 0) ||
                    (p->logx && !(x > 0)))
                    continue;
                double X = px(&f, x), Y0 = py(&f, y - fabs(e)), Y1 = py(&f, y + fabs(e));
                core_buf_printf(b,
                                "<path clip-path=\"url(#c)\" fill=\"none\" stroke=\"%s\" "
                                "stroke-width=\"1.2\" d=\"M%.1f %.1fV%.1fM%.1f %.1fH%.1fM%.1f "
                                "%.1fH%.1f\"/>\n",
                                col, X, Y0, Y1, X - 4, Y0, X + 4, X - 4, Y1, X + 4);
            }
        /* legend */
        double ly = T + 8 + 18.0 * (double)i;
        if (ly > B)
            continue;
        core_buf_printf(b,
                        "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" "
                        "stroke-width=\"3\"/>\n",
                        R + 10, R + 30, ly, ly, col);
        text(b, R + 36, ly + 4, "start", "font-size=\"11\"", s->name);
    }
}

static void write_bars(core_buf *b, const io_plot *p)
{
    frame f = {0, 1, 0, 0, 0};
    for (size_t i = 0; i < p->nx; i++)
        if (isfinite(p->v[i])) {
            f.y0 = fmin(f.y0, p->v[i]);
            f.y1 = fmax(f.y1, p->v[i]);
        }
    if (p->fixed_y) {
        f.y0 = p->ylo;
        f.y1 = p->yhi;
    }
    widen(&f.y0, &f.y1);
    double ys = nice_step(f.y1 - f.y0, 5);
    f.y0 = floor(f.y0 / ys + 1e-9) * ys;
    f.y1 = ceil(f.y1 / ys - 1e-9) * ys;
    double L = ML, R = W - MR, T = MT, B = H - MB;
    y_grid(b, &f, L, R, ys, 1);
    char buf[64];
    double w = (R - L) / (double)(p->nx ? p->nx : 1);
    for (size_t i = 0; i < p->nx; i++) {
        double x = L + w * (double)i;
        text(b, x + w / 2, B + 16, "middle", NULL, p->xl[i]);
        double v = p->v[i];
        if (!isfinite(v))
            continue;
        double y0 = py(&f, fmax(fmin(0, f.y1), f.y0)), y1 = py(&f, v);
        core_buf_printf(b,
                        "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"%s\">"
                        "<title>",
                        x + 0.15 * w, fmin(y0, y1), 0.7 * w, fabs(y0 - y1),
                        v >= 0 ? kColour[0] : kColour[1]);
        core_buf_puts_xml(b, p->xl[i]);
        fmt_num(buf, sizeof buf, v);
        core_buf_printf(b, ": %s</title></rect>\n", buf);
    }
    core_buf_printf(b,
                    "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" "
                    "stroke=\"#333\"/>\n",
                    L, T, R - L, B - T);
    axes_labels(b, p);
    if (!p->nx)
        text(b, (L + R) / 2, (T + B) / 2, "middle", "fill=\"#888\"", "no data");
    core_buf_printf(b, "<rect x=\"%.1f\" y=\"%.1f\" width=\"14\" height=\"10\" fill=\"%s\"/>\n",
                    R + 10, T + 4, kColour[0]);
    text(b, R + 30, T + 13, "start", "font-size=\"11\"", "positive");
    core_buf_printf(b, "<rect x=\"%.1f\" y=\"%.1f\" width=\"14\" height=\"10\" fill=\"%s\"/>\n",
                    R + 10, T + 22, kColour[1]);
    text(b, R + 30, T + 31, "start", "font-size=\"11\"", "negative");
}

static void write_map(core_buf *b, const io_plot *p)
{
    static const char *const fill[] = {"#f4c7c3", "#b8e0b0"};
    double L = ML, R = W - MR, T = MT, B = H - MB;
    double cw = (R - L) / (double)(p->nx ? p->nx : 1), ch = (B - T) / (double)(p->ny ? p->ny : 1);
    for (size_t j = 0; j < p->ny; j++)
        for (size_t i = 0; i < p->nx; i++) {
            double v = p->v[j * p->nx + i];
            double x = L + cw * (double)i, y = B - ch * (double)(j + 1);
            const char *c = !isfinite(v) ? "#eeeeee" : v >= 0.5 ? fill[1] : fill[0];
            core_buf_printf(b,
                            "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" "
                            "fill=\"%s\" stroke=\"white\" stroke-width=\"2\"/>\n",
                            x, y, cw, ch, c);
            const char *t = p->text ? p->text[j * p->nx + i] : "";
            if (t && *t)
                text(b, x + cw / 2, y + ch / 2 + 4, "middle", "font-size=\"11\"", t);
        }
    for (size_t i = 0; i < p->nx; i++)
        text(b, L + cw * ((double)i + 0.5), B + 16, "middle", NULL, p->xl[i]);
    for (size_t j = 0; j < p->ny; j++)
        text(b, L - 6, B - ch * ((double)j + 0.5) + 4, "end", NULL, p->yl[j]);
    axes_labels(b, p);
    if (!p->nx || !p->ny)
        text(b, (L + R) / 2, (T + B) / 2, "middle", "fill=\"#888\"", "no data");
    for (int k = 0; k < 2; k++) {
        core_buf_printf(b, "<rect x=\"%.1f\" y=\"%.1f\" width=\"14\" height=\"10\" fill=\"%s\"/>\n",
                        R + 10, T + 4 + 18.0 * (1 - k), fill[k]);
        text(b, R + 30, T + 13 + 18.0 * (1 - k), "start", "font-size=\"11\"", p->legend[k]);
    }
    core_buf_printf(b,
                    "<rect x=\"%.1f\" y=\"%.1f\" width=\"14\" height=\"10\" fill=\"#eeeeee\"/>\n",
                    R + 10, T + 40);
    text(b, R + 30, T + 49, "start", "font-size=\"11\"", "no run");
}

int io_plot_svg(const io_plot *p, core_buf *out)
{
    size_t before = out->len;
    header(out, p);
    switch (p->kind) {
    case KIND_BARS:
        write_bars(out, p);
        break;
    case KIND_MAP:
        write_map(out, p);
        break;
    default:
        write_xy(out, p);
        break;
    }
    core_buf_puts(out, "</svg>\n");
    return out->len > before && !out->failed ? CORE_OK : CORE_ENOMEM;
}
