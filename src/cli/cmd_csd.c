/*
 * cmd_csd.c - `suffsim csd --packing FILE`: the pore network of a sphere
 * packing (issue 17, items 2 and 3; src/analysis/csd.c): the constriction
 * size distribution by number and by surface per group of the face's
 * spheres (skeleton only, skeleton with fill, fill only), the controlling
 * constriction D_c* per depth window and of the whole layer, and with
 * --soil the share of each fraction of the soil finer than D_c* and the csd
 * verdict (docs/analysis.md, "Pore network").  The packing is read as
 * `suffsim ch --packing` reads it (ch_packing_open), with the run's
 * container when the file is a run's.
 */
#include "analysis.h"
#include "ch.h"
#include "cli.h"
#include "io.h"
#include "psd.h"
#include "suffsim_version.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct csd_args {
    ch_args ch; /* --packing, --scale, --cylinder-mm, --box, --fractions: as `ch` */
    int skeleton;
    double window_mm;
    const char *soil;
    int json;
} csd_args;

static void help(FILE *out)
{
    fprintf(out, "usage: suffsim csd --packing FILE [--scale S] [--cylinder-mm CX,CY,R | --box]\n"
                 "                   [--fractions LIST] [--skeleton K] [--window-mm MM]\n"
                 "                   [--soil SOIL.yaml] [--json]\n\n"
                 "The pore network of a sphere packing (docs/analysis.md, \"Pore network\"):\n"
                 "the regular triangulation of the spheres (CGAL), per tetrahedron a pore, per\n"
                 "face a constriction (the widest circle in the face, Fig. 6.7); the CSD by\n"
                 "number and by surface; D_c*, the largest grain that can cross a layer (the\n"
                 "widest path through the constrictions, Kenney et al. 1985), per window and\n"
                 "for the whole bed between D_max above the floor and D_max below the top.\n\n"
                 "  --packing FILE   a LIGGGHTS/LAMMPS dump, 'x y z r [fraction]' lines or a\n"
                 "                   run's ID.h5; a run's file brings its container\n"
                 "  --scale S        multiply the file's lengths by S to get metres (default 1)\n"
                 "  --cylinder-mm CX,CY,R  the container cylinder (default: the run's, or the\n"
                 "                   file's box)\n"
                 "  --box            the file's box, even for a run's file\n"
                 "  --fractions LIST only these fractions (1-based) build the network\n"
                 "  --skeleton K     fractions 1..K are the skeleton, the rest fill (groups of\n"
                 "                   the CSD; default: every sphere is skeleton)\n"
                 "  --window-mm MM   thickness of the D_c* windows (default 3 D_max)\n"
                 "  --soil FILE      a soil file (jobs/soils/*.yaml): per fraction the share of\n"
                 "                   its mass finer than the bed's D_c*, and the csd verdict\n"
                 "  --json           the \"suffsim.csd/1\" object instead of the table\n");
}

static int parse(int argc, char **argv, csd_args *a)
{
    memset(a, 0, sizeof *a);
    a->ch.scale = 1.0;
    a->ch.axis = 2;
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        char *end;
        if (!strcmp(o, "--json")) {
            a->json = 1;
            continue;
        }
        if (!strcmp(o, "--box")) {
            a->ch.box = 1;
            continue;
        }
        if (!v)
            return cli_usage_error("csd", "%s needs a value (suffsim csd --help)", o);
        if (!strcmp(o, "--packing")) {
            a->ch.packing = v;
        } else if (!strcmp(o, "--soil")) {
            a->soil = v;
        } else if (!strcmp(o, "--scale")) {
            a->ch.scale = strtod(v, &end);
            if (*end || !(a->ch.scale > 0))
                return cli_usage_error("csd", "--scale: a factor > 0, not '%s'", v);
        } else if (!strcmp(o, "--window-mm")) {
            a->window_mm = strtod(v, &end);
            if (*end || !(a->window_mm > 0))
                return cli_usage_error("csd", "--window-mm: a thickness > 0 in mm, not '%s'", v);
        } else if (!strcmp(o, "--skeleton")) {
            long k = strtol(v, &end, 10);
            if (*end || k < 1 || k > 64)
                return cli_usage_error("csd",
                                       "--skeleton: the last skeleton fraction, 1..64, "
                                       "not '%s'",
                                       v);
            a->skeleton = (int)k;
        } else if (!strcmp(o, "--cylinder-mm")) {
            const char *s = v;
            for (int k = 0; k < 3; k++) {
                a->ch.cyl[k] = strtod(s, &end);
                if (end == s || *end != (k < 2 ? ',' : '\0'))
                    return cli_usage_error("csd", "--cylinder-mm: CX,CY,R in mm, not '%s'", v);
                s = end + 1;
            }
            if (!(a->ch.cyl[2] > 0))
                return cli_usage_error("csd", "--cylinder-mm: the radius must be > 0");
            a->ch.cylinder = 1;
        } else if (!strcmp(o, "--fractions")) {
            char buf[256];
            snprintf(buf, sizeof buf, "%s", v);
            for (char *t = strtok(buf, ","); t; t = strtok(NULL, ",")) {
                long n = strtol(t, &end, 10);
                if (*end || n < 1 || n > 64)
                    return cli_usage_error("csd", "--fractions: 1-based fraction numbers, not '%s'",
                                           t);
                a->ch.fractions |= 1ull << (n - 1);
            }
        } else {
            return cli_usage_error("csd", "unknown option '%s' (suffsim csd --help)", o);
        }
        i++;
    }
    if (!a->ch.packing)
        return cli_usage_error("csd", "--packing FILE is required (suffsim csd --help)");
    if (a->ch.box && a->ch.cylinder)
        return cli_usage_error("csd", "--box analyses the file's box: not with --cylinder-mm");
    return CLI_EXIT_OK;
}

/* Keep the spheres of the selected fractions (all when none is selected). */
static int select_fractions(an_packing *p, uint64_t fractions, core_error *err)
{
    if (!fractions)
        return CORE_OK;
    size_t m = 0;
    for (size_t i = 0; i < p->n; i++) {
        int f = p->fraction ? p->fraction[i] : 0;
        if (f < 0 || f > 63 || !(fractions >> f & 1))
            continue;
        p->x[m] = p->x[i];
        p->y[m] = p->y[i];
        p->z[m] = p->z[i];
        p->r[m] = p->r[i];
        if (p->fraction)
            p->fraction[m] = f;
        m++;
    }
    p->n = m;
    if (m < 4)
        return core_error_set(err, CORE_EINVAL,
                              "--fractions leaves %zu spheres: a pore network needs 4", m);
    return CORE_OK;
}

/* The share (%) of a fraction's mass finer than d: a fraction of one
 * diameter is 0 or 100; over d_min .. d_max the mass is uniform in log d
 * (the PSD's straight line between sieves on the semi-log plot). */
static double share_finer(const psd_fraction *f, double d_mm)
{
    if (f->d_max <= f->d_min)
        return f->d_min < d_mm ? 100.0 : 0.0;
    if (d_mm <= f->d_min)
        return 0.0;
    if (d_mm >= f->d_max)
        return 100.0;
    return 100.0 * log(d_mm / f->d_min) / log(f->d_max / f->d_min);
}

typedef struct csd_out {
    double q[4][2][AN_CSD_NQ]; /* group, by number / by surface, percent */
    size_t count[4];
    size_t tangent3;
    psd soil;
    double share[PSD_MAX_FRACTIONS];
    double passing_mass; /* % of the soil's mass finer than D_c* */
    psd_pm_result pm;    /* the packing model's verdict on the soil, beside */
} csd_out;

static int read_soil(const char *file, psd *p, double *separation_mm, core_errlist *errs)
{
    io_doc *doc = NULL;
    io_doc_kind kind;
    int rc = io_load_document(file, &doc, &kind, errs);
    if (rc)
        return rc;
    io_psd_extra extra;
    rc = io_doc_psd_read(doc, kind, "--soil needs a soil", p, &extra, errs);
    if (!rc)
        *separation_mm = extra.separation_mm;
    io_doc_free(doc);
    return rc;
}

static void print_table(const csd_args *a, const an_packing *p, const an_pore_network *net,
                        const csd_out *o)
{
    printf("packing: %s, %zu spheres%s, D_max %.4g mm; region: %s\n", a->ch.packing, p->n,
           a->ch.fractions ? " (--fractions)" : "", net->dmax * 1e3, a->ch.region_source);
    printf("network: %zu tetrahedra, %zu faces, %zu in the region (%.1f %% tangent to three "
           "spheres), %zu hidden spheres\n",
           net->ntets, net->nfaces, net->nfaces_ok,
           net->nfaces_ok ? 100.0 * (double)o->tangent3 / (double)net->nfaces_ok : 0.0,
           net->nhidden);
    printf("\nCSD, constriction diameters [mm]: D by number, Ds by surface\n  %-14s %8s", "group",
           "count");
    for (int s = 0; s < 2; s++)
        for (size_t k = 0; k < AN_CSD_NQ; k++) {
            char h[16];
            snprintf(h, sizeof h, "%s%g", s ? "Ds" : "D", an_csd_report_q[k]);
            printf(" %7s", h);
        }
    printf("\n");
    for (int g = 0; g < 4; g++) {
        if (g > 0 && !a->skeleton)
            break;
        printf("  %-14s %8zu", an_csd_group_name(g - 1), o->count[g]);
        for (int s = 0; s < 2; s++)
            for (size_t k = 0; k < AN_CSD_NQ; k++)
                printf(" %7.3f", o->q[g][s][k] * 1e3);
        printf("\n");
    }
    printf("\nD_c*, the largest grain that crosses the layer (widest path)\n");
    printf("  %-22s %10s %10s\n", "layer z [mm]", "D_c* [mm]", "D_c*/D_max");
    for (size_t w = 0; w <= net->nwin; w++) {
        const an_dc_window *dw = w < net->nwin ? &net->win[w] : &net->bed;
        char z[64];
        snprintf(z, sizeof z, "%.1f .. %.1f%s", dw->z_lo * 1e3, dw->z_hi * 1e3,
                 w < net->nwin ? "" : " (bed)");
        printf("  %-22s %10.3f %10.4f\n", z, dw->dc * 1e3, dw->dc / net->dmax);
    }
    if (!(net->z_hi > net->z_lo))
        printf("  the bed is thinner than 2 D_max: no layer to cross\n");
    if (!a->soil)
        return;
    printf("\nsoil %s: the share of each fraction finer than the bed's D_c* = %.3f mm\n",
           o->soil.name, net->bed.dc * 1e3);
    printf("  %-6s %14s %12s\n", "Fi", "D [mm]", "finer [%]");
    for (size_t i = 0; i < o->soil.n; i++) {
        const psd_fraction *f = &o->soil.f[i];
        char d[40];
        if (f->d_max > f->d_min)
            snprintf(d, sizeof d, "%g..%g", f->d_min, f->d_max);
        else
            snprintf(d, sizeof d, "%g", f->d_min);
        printf("  %-6s %14s %12.1f%s\n", f->name, d, o->share[i],
               o->share[i] >= 100 ? "  passes"
               : o->share[i] > 0  ? "  partly"
                                  : "");
    }
    printf("verdict (csd): %s", o->passing_mass > 0 ? "unstable; pass: " : "stable");
    int any = 0;
    for (size_t i = 0; i < o->soil.n; i++)
        if (o->share[i] > 0) {
            printf("%s%s", any++ ? ", " : "", o->soil.f[i].name);
        }
    if (o->passing_mass > 0)
        printf(" (%.1f %% of the mass finer than D_c*)", o->passing_mass);
    printf("\nverdict (packing model, suffsim criteria): %s; suffusive: ",
           psd_verdict_name(o->pm.verdict));
    any = 0;
    for (size_t i = 0; i < o->soil.n; i++)
        if (o->pm.suffusive[i])
            printf("%s%s", any++ ? ", " : "", o->soil.f[i].name);
    printf("%s\n", any ? "" : "none");
}

static void put_window(io_json *j, const an_dc_window *w, double dmax)
{
    io_json_begin_object(j);
    io_json_put_number(j, "z_lo_mm", w->z_lo * 1e3);
    io_json_put_number(j, "z_hi_mm", w->z_hi * 1e3);
    io_json_put_number(j, "dc_mm", w->dc * 1e3);
    io_json_put_number(j, "dc_over_dmax", w->dc / dmax);
    io_json_end_object(j);
}

static void print_json(const csd_args *a, const an_packing *p, const an_pore_network *net,
                       const csd_out *o)
{
    core_buf b = {0};
    io_json j;
    io_json_init(&j, &b, 1);
    io_json_begin_object(&j);
    io_json_put_string(&j, "format", "suffsim.csd/1");
    io_json_put_string(&j, "suffsim_version", SUFFSIM_VERSION);
    io_json_put_string(&j, "packing", a->ch.packing);
    io_json_put_string(&j, "region", a->ch.region_source);
    ch_json_fractions(&j, a->ch.fractions);
    io_json_put_int(&j, "spheres", (long long)p->n);
    io_json_put_number(&j, "dmax_mm", net->dmax * 1e3);
    io_json_put_int(&j, "skeleton_fractions", a->skeleton);
    io_json_key(&j, "network");
    io_json_begin_object(&j);
    io_json_put_int(&j, "tetrahedra", (long long)net->ntets);
    io_json_put_int(&j, "faces", (long long)net->nfaces);
    io_json_put_int(&j, "faces_in_region", (long long)net->nfaces_ok);
    io_json_put_int(&j, "tangent_to_three", (long long)o->tangent3);
    io_json_put_int(&j, "hidden_spheres", (long long)net->nhidden);
    io_json_end_object(&j);
    io_json_key(&j, "csd");
    io_json_begin_array(&j);
    for (int g = 0; g < (a->skeleton ? 4 : 1); g++) {
        io_json_begin_object(&j);
        io_json_put_string(&j, "group", an_csd_group_name(g - 1));
        io_json_put_int(&j, "count", (long long)o->count[g]);
        for (int s = 0; s < 2; s++) {
            io_json_key(&j, s ? "by_surface_mm" : "by_number_mm");
            io_json_begin_object(&j);
            for (size_t k = 0; k < AN_CSD_NQ; k++) {
                char key[16];
                snprintf(key, sizeof key, "D%g", an_csd_report_q[k]);
                io_json_put_number(&j, key, o->q[g][s][k] * 1e3);
            }
            io_json_end_object(&j);
        }
        io_json_end_object(&j);
    }
    io_json_end_array(&j);
    io_json_key(&j, "windows");
    io_json_begin_array(&j);
    for (size_t w = 0; w < net->nwin; w++)
        put_window(&j, &net->win[w], net->dmax);
    io_json_end_array(&j);
    io_json_key(&j, "bed");
    put_window(&j, &net->bed, net->dmax);
    if (a->soil) {
        io_json_put_string(&j, "soil", o->soil.name);
        io_json_key(&j, "soil_fractions");
        io_json_begin_array(&j);
        for (size_t i = 0; i < o->soil.n; i++) {
            io_json_begin_object(&j);
            io_json_put_string(&j, "name", o->soil.f[i].name);
            io_json_put_number(&j, "d_min_mm", o->soil.f[i].d_min);
            io_json_put_number(&j, "d_max_mm", o->soil.f[i].d_max);
            io_json_put_number(&j, "finer_percent", o->share[i]);
            io_json_end_object(&j);
        }
        io_json_end_array(&j);
        io_json_put_number(&j, "mass_finer_percent", o->passing_mass);
        io_json_put_string(&j, "verdict", o->passing_mass > 0 ? "unstable" : "stable");
        io_json_key(&j, "packing_model");
        io_json_begin_object(&j);
        io_json_put_string(&j, "verdict", psd_verdict_name(o->pm.verdict));
        io_json_key(&j, "suffusive");
        io_json_begin_array(&j);
        for (size_t i = 0; i < o->soil.n; i++)
            if (o->pm.suffusive[i])
                io_json_string(&j, o->soil.f[i].name);
        io_json_end_array(&j);
        io_json_end_object(&j);
    }
    io_json_end_object(&j);
    fputs(b.data ? b.data : "{}", stdout);
    fputc('\n', stdout);
    core_buf_free(&b);
}

static int run(int argc, char **argv)
{
    csd_args a;
    int ex = parse(argc, argv, &a);
    if (ex != CLI_EXIT_OK)
        return ex;
    core_error err;
    core_error_clear(&err);
    an_packing p;
    an_packing_init(&p);
    double lo[3], hi[3];
    an_section_options so;
    csd_out *o = calloc(1, sizeof *o);
    an_pore_network net;
    memset(&net, 0, sizeof net);
    int rc = o ? CORE_OK : core_error_set(&err, CORE_ENOMEM, "out of memory");
    if (!rc)
        rc = ch_packing_open(&a.ch, &p, lo, hi, &so, &err);
    if (!rc)
        rc = select_fractions(&p, a.ch.fractions, &err);
    if (!rc && a.soil) {
        core_errlist errs;
        core_errlist_init(&errs);
        psd_init(&o->soil);
        double sep = 0.0;
        rc = read_soil(a.soil, &o->soil, &sep, &errs);
        if (!rc) {
            /* the packing model with its defaults, as `suffsim criteria SOIL` */
            psd_pm_options pmo = PSD_PM_OPTIONS_INIT;
            pmo.separation_mm = sep;
            rc = psd_packing_model(&o->soil, &pmo, &o->pm, &err);
            if (rc)
                core_error_locate(&err, a.soil, 0, 0, "");
        }
        if (rc) {
            if (errs.count)
                cli_print_errors(&errs);
            else
                cli_print_error(&err);
            core_errlist_free(&errs);
            an_packing_free(&p);
            free(o);
            return cli_exit_code(rc);
        }
        core_errlist_free(&errs);
    }
    an_csd_options opt = AN_CSD_OPTIONS_INIT;
    opt.skeleton_fractions = a.skeleton;
    opt.window = a.window_mm * 1e-3;
    if (a.ch.cylinder) {
        opt.cylinder = 1;
        opt.cx = a.ch.cyl[0] * 1e-3;
        opt.cy = a.ch.cyl[1] * 1e-3;
        opt.radius = a.ch.cyl[2] * 1e-3;
    }
    if (!rc)
        rc = an_pore_network_build(&p, &opt, &net, &err);
    for (int g = 0; !rc && g < 4; g++)
        for (int s = 0; !rc && s < 2; s++)
            rc = an_csd_quantiles(&net, g - 1, s, an_csd_report_q, AN_CSD_NQ, o->q[g][s],
                                  &o->count[g], &err);
    if (!rc) {
        for (size_t f = 0; f < net.nfaces; f++)
            o->tangent3 += net.face_ok[f] && net.cons_tangent3[f];
        for (size_t i = 0; a.soil && i < o->soil.n; i++) {
            o->share[i] = share_finer(&o->soil.f[i], net.bed.dc * 1e3);
            o->passing_mass += o->share[i] / 100.0 * o->soil.f[i].mass;
        }
        if (a.json)
            print_json(&a, &p, &net, o);
        else
            print_table(&a, &p, &net, o);
    } else {
        cli_print_error(&err);
    }
    an_pore_network_free(&net);
    an_packing_free(&p);
    free(o);
    return cli_exit_code(rc);
}

const cli_command cli_cmd_csd = {
    "csd",
    "pore network of a packing: constriction sizes (CSD) and the controlling D_c*",
    run,
    help,
};
