/*
 * test_plot.c - the SVG charts of `suffsim report` (src/io/plot.c): well
 * formed for every kind, non-finite points left out (never "nan" in the
 * output), text escaped, empty charts still a frame with a note.
 */
#include "harness.h"
#include "io.h"

#include <math.h>
#include <string.h>

static int count(const char *hay, const char *needle)
{
    int n = 0;
    for (const char *p = hay; (p = strstr(p, needle)); p += strlen(needle))
        n++;
    return n;
}

/* Every element opened is closed: a cheap well-formedness check. */
static void check_balanced(const char *svg)
{
    CHECK_EQ_INT(count(svg, "<svg "), 1);
    CHECK_EQ_INT(count(svg, "</svg>"), 1);
    CHECK_EQ_INT(count(svg, "<text"), count(svg, "</text>"));
    CHECK_EQ_INT(count(svg, "<title>"), count(svg, "</title>"));
    CHECK(!strstr(svg, "nan") && !strstr(svg, "inf") && !strstr(svg, "NaN"));
}

TEST(xy_lines_markers_bands)
{
    io_plot *p = io_plot_create("C_H <vs> REV & co", "x", "y");
    CHECK(p);
    double x[5] = {0.5, 1, 1.5, 2, 3}, y[5] = {40, 50, NAN, 70, 100};
    CHECK_EQ_INT(io_plot_xy(p, "run \"a\"", 5, x, y, 0), CORE_OK);
    CHECK_EQ_INT(io_plot_band(p, 0, 10, "excellent"), CORE_OK);
    CHECK_EQ_INT(io_plot_band(p, 20, 1e300, "bad"), CORE_OK);
    core_buf b;
    core_buf_init(&b);
    CHECK_EQ_INT(io_plot_svg(p, &b), CORE_OK);
    check_balanced(b.data);
    CHECK_CONTAINS(b.data, "C_H &lt;vs&gt; REV &amp; co");
    CHECK_CONTAINS(b.data, "run &quot;a&quot;");
    /* the NaN splits the line in two polylines; 4 finite markers */
    CHECK_EQ_INT(count(b.data, "<polyline"), 2);
    CHECK_EQ_INT(count(b.data, "<circle"), 4);
    CHECK_CONTAINS(b.data, "excellent");
    core_buf_free(&b);
    io_plot_destroy(p);
}

TEST(logx_skips_nonpositive)
{
    io_plot *p = io_plot_create("PSD", "d (mm)", "passing (%)");
    io_plot_logx(p, 1);
    io_plot_yrange(p, 0, 100);
    double x[4] = {0, 0.5, 5, 20}, y[4] = {0, 5, 20, 100};
    CHECK_EQ_INT(io_plot_xy(p, "PSD1", 4, x, y, IO_PLOT_MARKERS), CORE_OK);
    core_buf b;
    core_buf_init(&b);
    CHECK_EQ_INT(io_plot_svg(p, &b), CORE_OK);
    check_balanced(b.data);
    CHECK_EQ_INT(count(b.data, "<circle"), 3);
    CHECK_CONTAINS(b.data, ">0.1<"); /* decades from 0.1 to 100 */
    CHECK_CONTAINS(b.data, ">100<");
    core_buf_free(&b);
    io_plot_destroy(p);
}

TEST(empty_and_degenerate)
{
    io_plot *p = io_plot_create("empty", "x", "y");
    core_buf b;
    core_buf_init(&b);
    CHECK_EQ_INT(io_plot_svg(p, &b), CORE_OK);
    check_balanced(b.data);
    CHECK_CONTAINS(b.data, "no data");
    io_plot_destroy(p);
    /* one point, all NaN, a constant series: still finite coordinates */
    p = io_plot_create("one", "x", "y");
    double x1 = 3, y1 = 7, xn[2] = {NAN, 1}, yn[2] = {1, NAN}, xc[3] = {1, 2, 3}, yc[3] = {5, 5, 5};
    io_plot_xy(p, "one", 1, &x1, &y1, 0);
    io_plot_xy(p, "allbad", 2, xn, yn, 0);
    io_plot_xy(p, "const", 3, xc, yc, 0);
    core_buf_reset(&b);
    CHECK_EQ_INT(io_plot_svg(p, &b), CORE_OK);
    check_balanced(b.data);
    io_plot_destroy(p);
    core_buf_free(&b);
}

TEST(bars_and_map)
{
    io_plot *p = io_plot_create("Delta R_A", "fraction", "%");
    const char *lab[3] = {"F1", "F2*", "F<3>"};
    double v[3] = {13.9, -11.9, NAN};
    CHECK_EQ_INT(io_plot_bars(p, 3, lab, v), CORE_OK);
    core_buf b;
    core_buf_init(&b);
    CHECK_EQ_INT(io_plot_svg(p, &b), CORE_OK);
    check_balanced(b.data);
    CHECK_CONTAINS(b.data, "F&lt;3&gt;");
    CHECK_CONTAINS(b.data, "F1: 13.9</title>");
    io_plot_destroy(p);

    p = io_plot_create("REV map", "D/Dmax", "mass");
    const char *xl[2] = {"3", "5"}, *yl[2] = {"1/5 M", "M"};
    double m[4] = {0, 1, NAN, 1};
    const char *t[4] = {"-", "rule holds", "", "-"};
    CHECK_EQ_INT(io_plot_map(p, 2, xl, 2, yl, m, t, "no skeleton", "skeleton formed"), CORE_OK);
    CHECK_EQ_INT(io_plot_map(p, 2, xl, 2, yl, m, t, "a", "b"), CORE_EINVAL); /* set once */
    core_buf_reset(&b);
    CHECK_EQ_INT(io_plot_svg(p, &b), CORE_OK);
    check_balanced(b.data);
    CHECK_CONTAINS(b.data, "rule holds");
    CHECK_CONTAINS(b.data, "skeleton formed");
    CHECK_CONTAINS(b.data, "no run");
    io_plot_destroy(p);
    core_buf_free(&b);
}
