/* SVG writer for the host tools' plots. */
#include "svg.h"

#include <math.h>
#include <stdio.h>

static const char *COLORS[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b",
                               "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

/* Text content with XML's special characters escaped. */
static void put_text(FILE *f, const char *t)
{
    for (; t && *t; t++) {
        if (*t == '&') fputs("&amp;", f);
        else if (*t == '<') fputs("&lt;", f);
        else if (*t == '>') fputs("&gt;", f);
        else fputc(*t, f);
    }
}

static double nice_step(double span)
{
    double raw = span / 5.0, p = pow(10.0, floor(log10(raw))), m = raw / p;
    return (m < 1.5 ? 1.0 : m < 3.0 ? 2.0 : m < 7.0 ? 5.0 : 10.0) * p;
}

static void auto_range(const svg_panel *p, int ax, double *lo, double *hi)
{
    double a = INFINITY, b = -INFINITY;
    for (int i = 0; i < p->n_series; i++)
        for (int k = 0; k < p->s[i].n; k++) {
            double v = ax ? p->s[i].y[k] : p->s[i].x[k];
            if (!isfinite(v)) continue;
            if (v < a) a = v;
            if (v > b) b = v;
        }
    if (!(a <= b)) {
        a = 0;
        b = 1;
    }
    if (b - a < 1e-12) {
        a -= 0.5;
        b += 0.5;
    }
    double st = nice_step(b - a);
    *lo = floor(a / st) * st;
    *hi = ceil(b / st) * st;
}

static void panel(FILE *f, const svg_panel *p, double ox, double oy, double w, double h)
{
    double x0 = p->x0, x1 = p->x1, y0 = p->y0, y1 = p->y1;
    if (x0 == x1) auto_range(p, 0, &x0, &x1);
    if (y0 == y1) auto_range(p, 1, &y0, &y1);
    double L = ox + 70, R = ox + w - 20, T = oy + 40, B = oy + h - 50;
#define PX(v) (L + ((v) - x0) / (x1 - x0) * (R - L))
#define PY(v) (B - ((v) - y0) / (y1 - y0) * (B - T))
    fprintf(f, "<rect x='%.1f' y='%.1f' width='%.1f' height='%.1f' fill='none' stroke='#444'/>\n", L,
            T, R - L, B - T);
    double sx = nice_step(x1 - x0), sy = nice_step(y1 - y0);
    for (double v = ceil(x0 / sx) * sx; v <= x1 + 1e-9 * sx; v += sx) {
        fprintf(f, "<line x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='#ddd'/>\n", PX(v), T, PX(v), B);
        fprintf(f, "<text x='%.1f' y='%.1f' font-size='11' text-anchor='middle'>%g</text>\n", PX(v),
                B + 15, fabs(v) < 1e-12 * sx ? 0.0 : v);
    }
    for (double v = ceil(y0 / sy) * sy; v <= y1 + 1e-9 * sy; v += sy) {
        fprintf(f, "<line x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='#ddd'/>\n", L, PY(v), R, PY(v));
        fprintf(f, "<text x='%.1f' y='%.1f' font-size='11' text-anchor='end'>%g</text>\n", L - 5,
                PY(v) + 4, fabs(v) < 1e-12 * sy ? 0.0 : v);
    }
    fprintf(f, "<text x='%.1f' y='%.1f' font-size='14' text-anchor='middle'>", (L + R) / 2, T - 12);
    put_text(f, p->title);
    fprintf(f, "</text>\n<text x='%.1f' y='%.1f' font-size='12' text-anchor='middle'>", (L + R) / 2, B + 35);
    put_text(f, p->xlabel);
    fprintf(f, "</text>\n<text x='%.1f' y='%.1f' font-size='12' text-anchor='middle' transform='rotate(-90 %.1f %.1f)'>",
            ox + 18, (T + B) / 2, ox + 18, (T + B) / 2);
    put_text(f, p->ylabel);
    fputs("</text>\n", f);
    fprintf(f, "<clipPath id='c%d_%d'><rect x='%.1f' y='%.1f' width='%.1f' height='%.1f'/></clipPath>\n",
            (int)ox, (int)oy, L, T, R - L, B - T);
    for (int i = 0; i < p->n_series; i++) {
        const svg_series *s = &p->s[i];
        const char *c = COLORS[(s->color > 0 ? s->color - 1 : i) % 10];
        fprintf(f, "<g clip-path='url(#c%d_%d)'>", (int)ox, (int)oy);
        if (!s->markers || s->n > 1) {
            fprintf(f, "<polyline fill='none' stroke='%s' stroke-width='1.5'%s points='", c,
                    s->dashed ? " stroke-dasharray='5,3'" : "");
            for (int k = 0; k < s->n; k++)
                if (isfinite(s->x[k]) && isfinite(s->y[k]))
                    fprintf(f, "%.1f,%.1f ", PX(s->x[k]), PY(s->y[k]));
            fprintf(f, "'%s/>", s->markers ? " stroke-opacity='0'" : "");
        }
        if (s->markers)
            for (int k = 0; k < s->n; k++)
                if (isfinite(s->x[k]) && isfinite(s->y[k]))
                    fprintf(f, "<circle cx='%.1f' cy='%.1f' r='3' fill='%s'/>", PX(s->x[k]), PY(s->y[k]), c);
        fprintf(f, "</g>\n");
        if (s->label) {
            double ly = T + 14 + 14 * i;
            fprintf(f, "<line x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='%s' stroke-width='2'%s/>", R - 110,
                    ly - 4, R - 92, ly - 4, c, s->dashed ? " stroke-dasharray='5,3'" : "");
            fprintf(f, "<text x='%.1f' y='%.1f' font-size='11'>", R - 88, ly);
            put_text(f, s->label);
            fputs("</text>\n", f);
        }
    }
#undef PX
#undef PY
}

int svg_write(const char *path, const char *title, const svg_panel *panels, int n_panels, int cols)
{
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    if (cols < 1) cols = 1;
    int rows = (n_panels + cols - 1) / cols;
    double w = 460, h = 360;
    fprintf(f, "<svg xmlns='http://www.w3.org/2000/svg' width='%.0f' height='%.0f' font-family='sans-serif'>\n",
            w * cols, h * rows + 30);
    fprintf(f, "<rect width='100%%' height='100%%' fill='white'/>\n");
    fprintf(f, "<text x='%.0f' y='20' font-size='16' text-anchor='middle'>", w * cols / 2);
    put_text(f, title);
    fputs("</text>\n", f);
    for (int i = 0; i < n_panels; i++) panel(f, &panels[i], w * (i % cols), 30 + h * (i / cols), w, h);
    fprintf(f, "</svg>\n");
    return fclose(f) ? -1 : 0;
}
