/*
 * analysis.h - the public interface of suffsim's homogeneity analysis
 * (issue 5; thesis chapter 5 and appendix C, Salehi Sadaghiani 2016).
 *
 *   packing (x, y, z, r, fraction)  --an_slicer-->  binary section images
 *   binary image  --an_label-->  connected components and their moments
 *   binary image  --an_ch_compute-->  coefficient of homogeneity C_H per
 *                                      division j = 1..u (appendix C.3)
 *   C_H of many sections  --an_ch_stats-->  mean, COV, Phoon class
 *   binary image  --an_fractal_dimension-->  box counting (appendix C.4)
 *   packing  --an_laguerre_cells-->  radical (Laguerre) cell volumes and
 *                                     cell porosities
 *
 * Conventions.  Lengths of packings are in metres (SI), as everywhere in
 * suffsim; the readers take a scale factor for files in other units.  Images
 * are row-major, one byte per pixel, nonzero = solid (particle), row 0 first.
 * Pixel coordinates in results follow MATLAB's regionprops: x is the 1-based
 * column, y the 1-based row, so the results can be compared with the thesis.
 * No function here prints or touches files: PNG files are read and written
 * by io (io_png_*), the CLI wires the two together.
 *
 * Every function that can fail returns 0 or a negative CORE_E* code and fills
 * the caller's core_error.  A result that is mathematically undefined (the 0/0
 * that MATLAB turns into NaN) is never a NaN here: it is flagged, and the
 * functions that return a single number return CORE_EUNDEF.
 */
#ifndef SUFFSIM_ANALYSIS_H
#define SUFFSIM_ANALYSIS_H

#include "core.h"

#include <stddef.h>
#include <stdint.h>

/* ---- binary images ---------------------------------------------------------- */

typedef struct an_image {
    int w, h;    /* columns, rows (either may be 0 only for an empty image) */
    uint8_t *px; /* w*h bytes, row-major, nonzero = solid */
} an_image;

/* Allocate a w x h image, all pores (0).  w, h >= 0. */
int an_image_create(an_image *img, int w, int h, core_error *err);
void an_image_destroy(an_image *img);
/* Solid area fraction (1 - porosity); 0 for an empty image. */
double an_image_solid_fraction(const an_image *img);
/* img turned by deg degrees (counterclockwise as shown; rotate.c): the
 * largest square inside the centred min(w, h) square at that turn, side
 * floor(min(w, h) / (|cos| + |sin|)), nearest-pixel values; a quarter turn
 * is exact.  out is created here. */
int an_image_rotate(const an_image *in, double deg, an_image *out, core_error *err);

/* ---- grey images and the photograph pipeline of appendix C.2 ---------------- */

typedef struct an_gray {
    int w, h;
    uint16_t *px;    /* w*h grey values, 0..maxval */
    unsigned maxval; /* 255 for 8-bit sources, 65535 for 16-bit */
} an_gray;

void an_gray_destroy(an_gray *g);
/* Otsu's threshold on a 256-bin histogram, as a level in [0, 1] (MATLAB
 * graythresh).  CORE_EUNDEF for an empty or single-valued image. */
int an_otsu_level(const an_gray *g, double *level, core_error *err);

typedef struct an_binarize_options {
    double level;       /* threshold in [0, 1]: solid iff value > level*maxval (im2bw) */
    int particles_dark; /* 0: bright pixels are particles; 1: dark (C.3's polarity) */
    long min_area;      /* remove 8-connected particles of fewer pixels (bwareaopen); 0 off */
    int fill_holes;     /* fill pores not 4-connected to the border (imfill 'holes') */
} an_binarize_options;
#define AN_BINARIZE_OPTIONS_INIT                                                                   \
    {                                                                                              \
        0.5, 0, 0, 0                                                                               \
    }

/* Threshold a grey image into out (created here; destroy with an_image_destroy). */
int an_binarize(const an_gray *g, const an_binarize_options *opt, an_image *out, core_error *err);
/* The two clean-up steps on their own, in place. */
int an_remove_specks(an_image *img, long min_area, core_error *err);
int an_fill_holes(an_image *img, core_error *err);

/* ---- connected components ------------------------------------------------------ */

/* One component.  Moments are sums over its pixels in the 1-based
 * coordinates of the labelled window (x = column, y = row). */
typedef struct an_region {
    double area;          /* pixels */
    double cx, cy;        /* centroid (MATLAB "Centroid") */
    double mxx, myy, mxy; /* central second moments / area (no 1/12 term) */
    int32_t first;        /* raster index of its first pixel */
} an_region;

typedef struct an_regions {
    size_t n;
    an_region *r; /* in raster order of their first pixel */
    size_t cap;
} an_regions;

void an_regions_init(an_regions *rs);
void an_regions_free(an_regions *rs);

/* Label the solid pixels of img with 4- or 8-connectivity (conn = 4 or 8),
 * in time linear in the number of pixels (a run-based union-find).  labels,
 * when not NULL, receives w*h labels: 0 for pores, 1..n for components in
 * raster order of their first pixel (MATLAB numbers them in column-major
 * order; nothing here depends on the order). */
int an_label(const an_image *img, int conn, int32_t *labels, an_regions *out, core_error *err);

/* regionprops quantities, exactly as MATLAB defines them (its
 * ComputeEllipseParams: the moments plus 1/12 for the pixel's own extent,
 * y pointing up). */
double an_region_equiv_diameter(const an_region *r); /* sqrt(4A/pi) */
double an_region_orientation(const an_region *r);    /* degrees, -90..90 */
double an_region_eccentricity(const an_region *r);   /* 0..1 */
void an_region_axes(const an_region *r, double *major, double *minor);

/* ---- coefficient of homogeneity (section 5.5, appendix C.3) ------------------ */

typedef enum an_ch_mode {
    AN_CH_CORRECTED = 0, /* the corrected default (docs/analysis.md) */
    AN_CH_MATLAB = 1     /* reproduces appendix C.3 quirk for quirk */
} an_ch_mode;
const char *an_ch_mode_name(an_ch_mode mode); /* "corrected", "matlab" */

/* What a C_H parameter sees of one sub-image. */
typedef struct an_subimage {
    const an_image *img; /* the whole image */
    int x0, y0, w, h;    /* the window (w or h may be 0 in matlab mode) */
    int side;            /* the nominal sub-image side u_width (px) */
    const an_region *r;  /* its components, labelled inside the window */
    size_t n;
    an_ch_mode mode;
} an_subimage;

/* A C_H parameter: per sub-image value (before normalisation by the maximum
 * over the sub-images).  Found by name; adding one is one file and one line
 * in the table of params.c. */
enum {
    AN_NEED_AREA = 0,   /* the parameter reads only n and r[].area (fast path) */
    AN_NEED_MOMENTS = 1 /* it reads centroids or second moments too */
};
typedef struct an_ch_param {
    const char *name; /* "number", "porosity", "diameter", ... */
    const char *summary;
    int (*value)(const an_subimage *s, double *out, core_error *err);
    int needs; /* AN_NEED_AREA or AN_NEED_MOMENTS */
} an_ch_param;

const an_ch_param *an_ch_param_find(const char *name);
/* The table, NULL-terminated. */
extern const an_ch_param *const an_ch_params[];

#define AN_CH_MAX_PARAMS 8
#define AN_CH_MAX_DIV 64

typedef struct an_ch_options {
    int max_div; /* u: divisions j = 1..u (thesis: 5) */
    an_ch_mode mode;
    int conn; /* 8 (thesis) or 4 */
    int nparams;
    const char *params[AN_CH_MAX_PARAMS]; /* names; thesis: number, porosity, diameter */
} an_ch_options;
#define AN_CH_OPTIONS_INIT                                                                         \
    {                                                                                              \
        5, AN_CH_CORRECTED, 8, 3,                                                                  \
        {                                                                                          \
            "number", "porosity", "diameter"                                                       \
        }                                                                                          \
    }

typedef struct an_ch_division {
    int j;               /* j x j sub-images */
    int side_px;         /* sub-image side (the REV size in px) */
    int crop_px;         /* side of the square analysed: j * side_px */
    int defined;         /* 0: C_H is undefined (a parameter was 0 in every sub-image) */
    int undefined_param; /* index into the option's params of the culprit, -1 if none */
    double ch;           /* C_H in percent; 0 when !defined (never NaN) */
} an_ch_division;

typedef struct an_ch_result {
    an_ch_mode mode; /* which mode made these numbers */
    int conn;
    int ndiv;
    an_ch_division div[AN_CH_MAX_DIV];
} an_ch_result;

/* C_H of a binary image for j = 1..opt->max_div.  An image too small for a
 * division (side 0) is CORE_ERANGE; undefined divisions are flagged, not an
 * error.  Options NULL = AN_CH_OPTIONS_INIT. */
int an_ch_compute(const an_image *img, const an_ch_options *opt, an_ch_result *res,
                  core_error *err);

/* The same with a reusable workspace: buffers are kept between calls, so a
 * stream of sections (or the benchmark) allocates nothing after the first.
 * One workspace per thread. */
typedef struct an_ch_workspace an_ch_workspace;
int an_ch_workspace_create(an_ch_workspace **ws, core_error *err);
void an_ch_workspace_destroy(an_ch_workspace *ws);
int an_ch_compute_ws(an_ch_workspace *ws, const an_image *img, const an_ch_options *opt,
                     an_ch_result *res, core_error *err);

/* C_H at one sub-image side instead of one number of divisions: the
 * top-left square of j = floor(min(w, h) / side_px) sub-images a side, so
 * that images of different widths are compared at the same physical scale
 * (issue 14: side_px = k D_max).  The crop is the corrected mode's in both
 * modes; opt->mode still picks the parameters' definitions, opt->max_div is
 * not read.  CORE_ERANGE when fewer than 2 x 2 sub-images fit; ws may be
 * NULL (one is made for the call). */
int an_ch_at_side(an_ch_workspace *ws, const an_image *img, const an_ch_options *opt, int side_px,
                  an_ch_division *div, core_error *err);

/* The same at nsides sides at once, with one build of the image's runs:
 * div[i] for side_px[i]; a side below 1 px or one that fits fewer than 2 x 2
 * times leaves div[i].j = 0 (not an error). */
int an_ch_at_sides(an_ch_workspace *ws, const an_image *img, const an_ch_options *opt,
                   const int *side_px, int nsides, an_ch_division *div, core_error *err);

/* Statistics of C_H over sections (section 5.5, Table 5.1 after Phoon 2008). */
typedef enum an_quality {
    AN_QUALITY_EXCELLENT = 0, /* COV < 10 % */
    AN_QUALITY_GOOD,          /* 10-15 % */
    AN_QUALITY_SATISFACTORY,  /* 15-20 % */
    AN_QUALITY_BAD            /* > 20 % */
} an_quality;
const char *an_quality_name(an_quality q);
an_quality an_quality_of_cov(double cov_percent);

typedef struct an_ch_stats {
    size_t n;         /* defined values used */
    size_t undefined; /* values left out because undefined */
    double mean;      /* percent */
    double sd;        /* sample standard deviation (N-1) */
    double cov;       /* sd / |mean| * 100, percent */
    an_quality quality;
} an_ch_stats;

/* Mean/COV over the defined values ch[i] (defined[i] != 0; defined NULL =
 * all).  CORE_EUNDEF with fewer than 2 defined values or a zero mean. */
int an_ch_stats_compute(const double *ch, const int *defined, size_t n, an_ch_stats *st,
                        core_error *err);

/* ---- fractal dimension (appendix C.4) --------------------------------------- */

/* Box-counting ("Hausdorff") dimension of the solid pixels of the window
 * (x0, y0, w, h) of img, exactly as hausDim.m: zero-pad to a power of two,
 * count occupied boxes of side 2^k, least-squares slope of log N against
 * log(1/e).  CORE_EUNDEF when the window has no solid pixel or is 1 x 1. */
int an_fractal_dimension(const an_image *img, int x0, int y0, int w, int h, double *d,
                         core_error *err);

/* ---- packings ---------------------------------------------------------------- */

typedef struct an_packing {
    size_t n, cap;
    double *x, *y, *z, *r; /* metres */
    int *fraction;         /* 0-based fraction index (LIGGGHTS type - 1), or 0 */
    double lo[3], hi[3];   /* the box (a reader fills it from the file or the spheres) */
    int periodic[3];
} an_packing;

void an_packing_init(an_packing *p);
void an_packing_free(an_packing *p);
int an_packing_add(an_packing *p, double x, double y, double z, double r, int fraction,
                   core_error *err);
double an_packing_dmax(const an_packing *p); /* largest diameter */

/* Parse a LIGGGHTS/LAMMPS text dump ("ITEM: ATOMS id type x y z ... radius");
 * the last snapshot is taken; BOX BOUNDS give the box and "pp" periodicity.
 * Coordinates are multiplied by scale (1 for SI dumps). */
int an_packing_parse_dump(const char *text, size_t len, double scale, an_packing *p,
                          core_error *err);
/* Parse lines "x y z r [fraction]" ('#' starts a comment); the box is the
 * spheres' bounding box.  fraction is 1-based in the file, as LIGGGHTS types. */
int an_packing_parse_xyzr(const char *text, size_t len, double scale, an_packing *p,
                          core_error *err);

/* ---- voxels and section images ---------------------------------------------- */

typedef struct an_grid {
    double lo[3]; /* corner of voxel (0,0,0) */
    double h;     /* voxel side */
    int n[3];     /* voxels along x, y, z */
} an_grid;

/* The analysed region: the packing's box, or the largest square prism
 * (cube = 0) or cube (cube = 1) inside a cylinder of axis z. */
int an_region_box(const an_packing *p, double lo[3], double hi[3]);
int an_region_cylinder(double cx, double cy, double radius, double zlo, double zhi, int cube,
                       double lo[3], double hi[3], core_error *err);

/* A grid of cubic voxels over [lo, hi] with px_per_dmax voxels across D_max
 * (or px_across voxels across the x extent when px_across > 0): h = D_max /
 * px_per_dmax, n = round(L / h) along each axis. */
int an_grid_make(const double lo[3], const double hi[3], double dmax, double px_per_dmax,
                 int px_across, an_grid *g, core_error *err);

typedef struct an_slicer an_slicer;

typedef struct an_slice_options {
    int axis;           /* 0, 1, 2: sections perpendicular to x, y or z */
    uint64_t fractions; /* bit f set = fraction f included; 0 = all */
    int supersample;    /* s x s samples per pixel: binary solid iff >= half of them
                         * (majority), coverage images count them; 1 = centres */
} an_slice_options;
#define AN_SLICE_OPTIONS_INIT                                                                      \
    {                                                                                              \
        2, 0, 1                                                                                    \
    }

/* Index the packing for sections of grid g (the packing is not copied: keep
 * it alive).  Periodic directions of p are sectioned with periodic images. */
int an_slicer_create(const an_packing *p, const an_grid *g, const an_slice_options *opt,
                     an_slicer **out, core_error *err);
void an_slicer_destroy(an_slicer *s);
/* Number of sections (voxel layers) along the axis, and the image size:
 * axis z: columns x, rows y; axis x: columns y, rows z; axis y: columns x, rows z. */
int an_slicer_count(const an_slicer *s);
void an_slicer_size(const an_slicer *s, int *w, int *h);
/* Render the section through the centres of voxel layer k into img (which
 * must be created with an_slicer_size).  Pixel centres are solid iff inside
 * (<=) a sphere. */
int an_slicer_render(an_slicer *s, int k, an_image *img, core_error *err);
/* The same layer as a coverage image: w*h bytes, 0..255 = the share of the
 * pixel's s x s sample points inside a sphere (an 8-bit section whose mean
 * is the area fraction to within the sampling error; 0/255 when s = 1). */
int an_slicer_render_coverage(an_slicer *s, int k, uint8_t *cov, core_error *err);
/* Render the section at coordinate c (metres) along the axis. */
int an_slicer_render_at(an_slicer *s, double c, an_image *img, core_error *err);
/* Layers at spacing (metres; <= 0 means D_max/2, the thesis's maximum,
 * section 5.5): fills up to cap indices into k, *count = how many. */
int an_slicer_layers(const an_slicer *s, double spacing, int *k, int cap, int *count);

/* ---- C_H of a packing's sections (section 5.5) ------------------------------ */

typedef struct an_section_options {
    an_slice_options slice; /* axis, fractions, supersampling */
    double spacing;         /* metres between sections; <= 0: D_max / 2 */
    double px_per_dmax;     /* resolution (or px_across > 0: pixels across x) */
    int px_across;
    an_ch_options ch;
    /* Called with every section image (e.g. to write it); may be NULL. */
    int (*on_section)(void *ctx, size_t index, int layer, const an_image *img, core_error *err);
    void *ctx;
    /* D_max (metres) the resolution and the spacing refer to; <= 0: the
     * packing's largest diameter.  A run gives its PSD's D_max (psd_dmax). */
    double dmax;
} an_section_options;
#define AN_SECTION_OPTIONS_INIT                                                                    \
    {                                                                                              \
        AN_SLICE_OPTIONS_INIT, 0.0, 20.0, 0, AN_CH_OPTIONS_INIT, NULL, NULL, 0.0                   \
    }

typedef struct an_section {
    int layer;             /* voxel layer index along the axis */
    double coord;          /* its plane, metres */
    double solid_fraction; /* 1 - porosity of the section */
    an_ch_result ch;
} an_section;

typedef struct an_sections {
    an_grid grid;
    int axis;
    double dmax; /* metres */
    size_t n;
    an_section *s;
    /* per division j (index j-1): statistics of C_H over the sections;
     * stats_rc[j-1] is CORE_EUNDEF where fewer than 2 were defined */
    int ndiv;
    an_ch_stats stats[AN_CH_MAX_DIV];
    int stats_rc[AN_CH_MAX_DIV];
    double mean_porosity; /* over the sections */
} an_sections;

/* Section p over the region [lo, hi] (NULL: the packing's box) and compute
 * C_H of every section and its mean, COV and Phoon class per division. */
int an_sections_ch(const an_packing *p, const double *lo, const double *hi,
                   const an_section_options *opt, an_sections *out, core_error *err);
void an_sections_free(an_sections *s);

/* ---- 3D C_H of a voxel volume (issue 17, item 1; thesis section 7.2) ------- */

/* A binary voxel volume: nx * ny * nz bytes, voxel (x, y, z) at
 * x + nx (y + ny z), nonzero = solid.  A stack of section images, z the
 * page: page z, row y, column x. */
typedef struct an_volume {
    int nx, ny, nz;
    uint8_t *vx;
} an_volume;

int an_volume_create(an_volume *v, int nx, int ny, int nz, core_error *err);
void an_volume_destroy(an_volume *v);
double an_volume_solid_fraction(const an_volume *v);

/* Label the solid voxels with 6- or 26-connectivity (conn = 6 or 26):
 * labels receives nx ny nz labels, 0 for pores, 1..*n for components in
 * raster order (x fastest) of their first voxel. */
int an_label3d(const an_volume *v, int conn, int32_t *labels, size_t *n, core_error *err);

/* The voxel volume of a packing: every z layer of the slicer s (axis z, no
 * supersampling) rendered as an_slicer_render does, into v (created with
 * the slicer's size and an_slicer_count layers).  labels (may be NULL; nx ny
 * nz entries) receives per solid voxel 1 + the index of the sphere image it
 * lies in (the first listed where spheres overlap; a periodic sphere's
 * images are distinct particles, as a scan of the box would see them),
 * below 1 + an_slicer_images(s). */
int an_slicer_voxelize(an_slicer *s, an_volume *v, int32_t *labels, core_error *err);
size_t an_slicer_images(const an_slicer *s);

typedef struct an_ch3d_options {
    int max_div; /* u: j x j x j sub-volumes, j = 1..u */
    int conn;    /* 26 or 6: labelling of an unlabelled volume */
    int nparams;
    const char *params[3]; /* a subset of number, porosity, diameter */
} an_ch3d_options;
#define AN_CH3D_OPTIONS_INIT                                                                       \
    {                                                                                              \
        5, 26, 3,                                                                                  \
        {                                                                                          \
            "number", "porosity", "diameter"                                                       \
        }                                                                                          \
    }

/* 3D C_H (docs/analysis.md, "3D C_H"): for j = 1..u the cube of side
 * n - n mod j at voxel (0, 0, 0) (n = min(nx, ny, nz)) divided into j^3
 * sub-volumes; per sub-volume the number of particles whose centroid (of
 * their voxels in the whole volume) lies in it, its porosity (pore voxels /
 * side^3) and the mean volume-equivalent diameter (6 V / pi)^(1/3) of those
 * particles (0 without one); then eq. 5.5 as in 2D (an_ch_compute).
 * labels: per voxel 0 or the particle 1..nlabels (an_slicer_voxelize), or
 * NULL: labelled here with opt->conn.  res->div[j-1].side_px is the
 * sub-volume side in voxels, crop_px the cube's; res->conn the labelling's
 * connectivity (0 when labels were given); res->mode AN_CH_CORRECTED.
 * *nparticles (may be NULL): the particles with at least one voxel. */
int an_ch3d_compute(const an_volume *v, const int32_t *labels, size_t nlabels,
                    const an_ch3d_options *opt, an_ch_result *res, size_t *nparticles,
                    core_error *err);

/* ---- Laguerre (radical) cells ----------------------------------------------- */

typedef struct an_cells {
    size_t n;
    double *volume;   /* cell volume, m^3 */
    double *porosity; /* 1 - sphere volume / cell volume */
    double mean_porosity;
    double cov_porosity; /* sample sd / mean * 100, percent */
    double total_volume;
} an_cells;

void an_cells_free(an_cells *c);
/* Radical tessellation of p inside its box (walls; periodic directions are
 * wrapped), by clipping each cell with the radical planes of its neighbours
 * (Voro++'s method).  Spheres must lie with their centres in the box. */
int an_laguerre_cells(const an_packing *p, an_cells *out, core_error *err);

/* ---- the pore network: pores, constrictions, D_c* ---------------------------- */

/* From the regular (weighted Delaunay) triangulation of the spheres (CGAL,
 * rtri.cc): per tetrahedron a pore, the largest sphere tangent to its four
 * spheres; per face a constriction, the largest circle in the plane of its
 * three sphere centres, inside their triangle, that overlaps none of the
 * three (Fig. 6.7: the circle tangent to the three; where that circle's
 * centre falls outside the triangle, the widest opening on an edge).  The
 * constriction graph has a node per tetrahedron and an edge per face shared
 * by two; D_c* of a layer is its widest path from above the layer to below
 * it (the largest particle that can cross it, Kenney et al. 1985).
 * docs/analysis.md, "Pore network", gives the definitions and the choices. */

enum { AN_CSD_SKELETON = 0, AN_CSD_MIXED = 1, AN_CSD_FILL = 2 }; /* groups of a face */

typedef struct an_csd_options {
    int skeleton_fractions; /* spheres with fraction < it are skeleton; 0: every sphere */
    int cylinder;           /* 1: the region is the cylinder (cx, cy, radius) */
    double cx, cy, radius;  /* m */
    double window;          /* D_c* window thickness, m; 0: 3 D_max */
} an_csd_options;
#define AN_CSD_OPTIONS_INIT                                                                        \
    {                                                                                              \
        0, 0, 0.0, 0.0, 0.0, 0.0                                                                   \
    }

typedef struct an_dc_window {
    double z_lo, z_hi; /* m */
    double dc;         /* the widest path's narrowest constriction, m (0: no path) */
    int64_t face;      /* that constriction's face, or -1 */
} an_dc_window;

typedef struct an_pore_network {
    size_t nspheres, nhidden; /* hidden: in no tetrahedron (overlaps) */
    size_t ntets;
    uint32_t *tet;    /* 4 per tetrahedron, sphere indices ascending; tets sorted */
    double *tet_z;    /* centroid height, m */
    double *pore_d;   /* inscribed sphere diameter, m (0: none) */
    double *pore_c;   /* 3 per tetrahedron: its centre */
    uint8_t *node_ok; /* inside the region: a node of the graph */
    size_t nfaces;
    uint32_t *face;         /* 3 per face, sphere indices ascending; faces sorted */
    int64_t *face_tet;      /* 2 per face: the tetrahedra either side, -1 on the hull */
    double *cons_d;         /* constriction diameter, m (0: the spheres close it) */
    double *cons_c;         /* 3 per face: its centre */
    uint8_t *cons_tangent3; /* 1: the circle touches all three spheres */
    uint8_t *cons_group;    /* AN_CSD_SKELETON / _MIXED / _FILL */
    uint8_t *face_ok;       /* between two nodes, circle inside the region: CSD and graph */
    size_t nfaces_ok;
    int64_t *by_width; /* the nfaces_ok faces of the graph, widest first */
    double dmax;       /* largest sphere diameter, m */
    double z_lo, z_hi; /* the analysed layer: floor + D_max .. bed top - D_max */
    size_t nwin;
    an_dc_window *win; /* windows of opt->window from z_lo up */
    an_dc_window bed;  /* the whole layer z_lo .. z_hi */
} an_pore_network;

void an_pore_network_free(an_pore_network *net);
/* Triangulate p, compute every pore and constriction, mark the region and
 * find D_c* per window and for the whole layer.  An empty or too small
 * packing (fewer than 4 spheres) is an error. */
int an_pore_network_build(const an_packing *p, const an_csd_options *opt, an_pore_network *net,
                          core_error *err);
/* D_c* of the layer z_lo .. z_hi: the widest path from the graph's nodes
 * whose centroid lies above it to those below, through nodes inside it. */
int an_pore_network_dc(const an_pore_network *net, double z_lo, double z_hi, an_dc_window *out,
                       core_error *err);

/* The constriction of three spheres: the largest circle in their plane,
 * inside the triangle of their centres, overlapping none; diameter *d (0
 * when the spheres close the face), centre c; returns 1 when the circle
 * touches all three, 0 when it touches two and lies on an edge, -1 for
 * collinear centres. */
int an_constriction(const double c0[3], const double c1[3], const double c2[3], const double r[3],
                    double *d, double c[3]);
/* The pore of four spheres: the smallest sphere tangent to all four from
 * outside; diameter *d (0 when none exists), centre c.  Returns 0, or -1 for
 * a flat tetrahedron. */
int an_pore(const double c[4][3], const double r[4], double *d, double centre[3]);

/* The CSD: percent of the region's constrictions of group (-1: all) finer
 * than each of d[0..nd), by number (by_surface 0) or by their circles' area. */
void an_csd_percent_finer(const an_pore_network *net, int group, int by_surface, const double *d,
                          size_t nd, double *pct);
/* The CSD's sizes D_q at the percents q[0..nq) (the smallest constriction
 * with at least q % of the group's count, or area, at or below it); *count
 * the group's constrictions.  Sizes are 0 when the group has none. */
int an_csd_quantiles(const an_pore_network *net, int group, int by_surface, const double *q,
                     size_t nq, double *d, size_t *count, core_error *err);
/* The percents at which suffsim reports a CSD (suffsim csd, the job's csd
 * table): 5, 15, 35, 50, 85 and 95. */
#define AN_CSD_NQ 6
extern const double an_csd_report_q[AN_CSD_NQ];
/* A group's name as reported: -1 "all", then "skeleton", "skeleton+fill",
 * "fill" (AN_CSD_SKELETON ... AN_CSD_FILL); NULL for any other. */
const char *an_csd_group_name(int group);

#endif /* SUFFSIM_ANALYSIS_H */
