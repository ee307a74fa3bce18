/*
 * bench_dem.c - the suffsim side of bench/dem-vs-liggghts: builds one of the
 * reference problems of /work/shared/reference/dem-benchmarks.md (A
 * monodisperse pour, B PSD2 after F4, C PSD2 after F5), inserts it, writes
 * the inserted state as a LIGGGHTS data file (so both codes start from the
 * same spheres), runs it (to the settling criterion, or a fixed number of
 * steps) and prints one line of key=value pairs.
 *
 *   suffsim_dem_bench --case A|B|C [--smoke] [--threads N] [--data FILE]
 *                     [--steps N] [--mass KG]
 *   suffsim_dem_bench --scale N [--steps S] [--threads T]
 *
 * --scale: the linear-scaling measurement: N spheres of the B soil (PSD2
 * after F4) placed at random at solid fraction 0.30 in a periodic cube (as
 * problem D), no gravity, random velocities of 0.1 m/s, S steps (200).
 */
#include "dem.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct frac {
    double rmin, rmax, share;
} frac;

typedef struct bcase {
    const char *name;
    double density, mass;    /* kg/m^3, kg (0: count given) */
    size_t count;            /* monodisperse count */
    double R, ins_R, zlo, zhi;
    double t_min;            /* settling not checked before this time */
    int nfrac;
    frac f[5];
    uint64_t fixed_steps;    /* 0: run to the settling criterion */
} bcase;

static int make_case(const char *name, int smoke, bcase *c)
{
    memset(c, 0, sizeof *c);
    if (strcmp(name, "A") == 0) {
        *c = (bcase){"A", 2500, 0, smoke ? 600 : 10000, 0.070, 0.068, 0.010, 0.100, 0.3, 1,
                     {{0.002, 0.002, 1.0}}, 0};
        if (smoke) {
            c->R = 0.02;
            c->ins_R = 0.019;
        }
    } else if (strcmp(name, "B") == 0) {
        *c = (bcase){"B", 2520, smoke ? 0.4 : 7.5, 0, 0.050, 0.049, 0.005, 1.20, 0.6, 4,
                     {{0.008, 0.010, 0.6878}, {0.00315, 0.008, 0.1908}, {0.0025, 0.0025, 0.0408},
                      {0.0015, 0.0015, 0.0806}},
                     0};
        if (smoke)
            c->zhi = 0.25;
    } else if (strcmp(name, "C") == 0) {
        /* kgv5 shares of appendix B.1; 1 kg in a 3 D_max cylinder, fixed steps */
        *c = (bcase){"C", 2520, smoke ? 0.1 : 1.0, 0, 0.030, 0.029, 0.005, 0.50, 0.6, 5,
                     {{0.008, 0.010, 0.6674}, {0.00315, 0.008, 0.1851}, {0.0025, 0.0025, 0.0396},
                      {0.0015, 0.0015, 0.0783}, {0.0005, 0.00065, 0.0296}},
                     smoke ? 300 : 5000};
        if (smoke)
            c->zhi = 0.2;
    } else {
        return -1;
    }
    return 0;
}

/* Radii of the case: per fraction, uniform radii drawn until its mass share
 * is reached (the last sphere is kept when it brings the mass closer). */
static size_t make_radii(const bcase *c, double **out, int **groups)
{
    size_t n = 0, cap = 1024;
    double *r = malloc(cap * sizeof *r);
    int *g = malloc(cap * sizeof *g);
    core_rng rng;
    core_rng_init(&rng, 2016, 4);
    for (int k = 0; k < c->nfrac; k++) {
        double target = c->mass > 0 ? c->f[k].share * c->mass : 0.0, m = 0.0;
        size_t count = c->mass > 0 ? SIZE_MAX : c->count;
        for (size_t i = 0; i < count; i++) {
            double rad = c->f[k].rmin == c->f[k].rmax
                             ? c->f[k].rmin
                             : core_rng_range(&rng, c->f[k].rmin, c->f[k].rmax);
            double mi = c->density * 4.0 / 3.0 * M_PI * rad * rad * rad;
            if (c->mass > 0 && m + 0.5 * mi > target)
                break;
            if (n == cap) {
                cap *= 2;
                r = realloc(r, cap * sizeof *r);
                g = realloc(g, cap * sizeof *g);
            }
            r[n] = rad;
            g[n] = k;
            n++;
            m += mi;
        }
    }
    *out = r;
    *groups = g;
    return n;
}

static int write_data(const char *file, const dem_world *w, const bcase *c)
{
    FILE *f = fopen(file, "w");
    if (!f)
        return -1;
    dem_particles p;
    dem_world_get_particles(w, &p);
    double top = 0.0;
    for (size_t i = 0; i < p.n; i++)
        top = fmax(top, p.x[i][2] + p.radius[i]);
    fprintf(f, "suffsim bench case %s: inserted state\n\n%zu atoms\n1 atom types\n\n", c->name, p.n);
    fprintf(f, "%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n%.17g %.17g zlo zhi\n\nAtoms\n\n",
            -c->R - 0.001, c->R + 0.001, -c->R - 0.001, c->R + 0.001, -0.001,
            fmax(top, c->zhi) + 0.5);
    for (size_t i = 0; i < p.n; i++)
        fprintf(f, "%llu 1 %.17g %.17g %.17g %.17g %.17g\n", (unsigned long long)p.id[i] + 1,
                2 * p.radius[i], c->density, p.x[i][0], p.x[i][1], p.x[i][2]);
    return fclose(f);
}

static void die(const char *what, const core_error *e)
{
    fprintf(stderr, "suffsim_dem_bench: %s: %s\n", what, e->msg);
    exit(1);
}

static int scale_run(size_t n, uint64_t steps, int threads)
{
    bcase c;
    make_case("B", 0, &c);
    c.mass = 1e9; /* shares only */
    /* radii with the B shares by mass: draw fraction by its number share */
    double num[4], tot = 0;
    for (int k = 0; k < 4; k++) {
        double rm = 0.5 * (c.f[k].rmin + c.f[k].rmax);
        num[k] = c.f[k].share / (rm * rm * rm);
        tot += num[k];
    }
    double *r = malloc(n * sizeof *r), vol = 0;
    core_rng rng;
    core_rng_init(&rng, 2016, 5);
    for (size_t i = 0; i < n; i++) {
        double u = core_rng_uniform(&rng) * tot;
        int k = 0;
        while (k < 3 && u > num[k]) {
            u -= num[k];
            k++;
        }
        r[i] = c.f[k].rmin == c.f[k].rmax ? c.f[k].rmin
                                          : core_rng_range(&rng, c.f[k].rmin, c.f[k].rmax);
        vol += 4.0 / 3.0 * M_PI * r[i] * r[i] * r[i];
    }
    double L = cbrt(vol / 0.30);
    core_error e;
    core_error_clear(&e);
    dem_options o = DEM_OPTIONS_INIT;
    o.gravity[2] = 0;
    o.threads = threads;
    for (int k = 0; k < 3; k++) {
        o.periodic[k] = 1;
        o.box_hi[k] = L;
    }
    dem_world *w;
    dem_material m = DEM_MATERIAL_INIT;
    m.density = 2520;
    if (dem_world_create(&w, &o, &e) || dem_world_add_material(w, &m, NULL, &e))
        die("create", &e);
    dem_insert_spec ins = {DEM_REGION_BOX, {0, 0, 0}, {L, L, L}, {0, 0}, 0, 42, 2, 100000};
    double t0 = core_time_wall();
    if (dem_world_insert(w, &ins, n, r, NULL, NULL, NULL, &e))
        die("insert", &e);
    double t_ins = core_time_wall() - t0;
    for (uint64_t id = 0; id < n; id++) {
        double v[3];
        for (int k = 0; k < 3; k++)
            v[k] = core_rng_range(&rng, -0.1, 0.1);
        if (dem_world_set_velocity(w, id, v, NULL, &e))
            die("velocity", &e);
    }
    if (dem_world_step(w, 1, &e))
        die("step", &e);
    t0 = core_time_wall();
    double c0 = core_time_cpu();
    if (dem_world_step(w, steps, &e))
        die("step", &e);
    double loop = core_time_wall() - t0, cpu = core_time_cpu() - c0;
    dem_contact_stats cs;
    dem_world_get_contact_stats(w, &cs);
    printf("scale particles=%zu steps=%llu seconds=%.3f pps=%.6g cpu_seconds=%.3f cpu_pps=%.6g "
           "box=%.4g contacts=%zu insert_seconds=%.3f threads=%d\n",
           n, (unsigned long long)steps, loop, (double)n * steps / loop, cpu,
           (double)n * steps / cpu, L, cs.contacts, t_ins, threads);
    free(r);
    dem_world_destroy(w);
    return 0;
}

int main(int argc, char **argv)
{
    const char *cname = "A", *data = NULL;
    int smoke = 0, threads = 1;
    long long steps_opt = -1;
    double mass_opt = 0;
    size_t scale = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--case") == 0 && i + 1 < argc)
            cname = argv[++i];
        else if (strcmp(argv[i], "--smoke") == 0)
            smoke = 1;
        else if (strcmp(argv[i], "--threads") == 0 && i + 1 < argc)
            threads = atoi(argv[++i]);
        else if (strcmp(argv[i], "--data") == 0 && i + 1 < argc)
            data = argv[++i];
        else if (strcmp(argv[i], "--steps") == 0 && i + 1 < argc)
            steps_opt = atoll(argv[++i]);
        else if (strcmp(argv[i], "--mass") == 0 && i + 1 < argc)
            mass_opt = atof(argv[++i]);
        else if (strcmp(argv[i], "--scale") == 0 && i + 1 < argc)
            scale = (size_t)atoll(argv[++i]);
        else {
            fprintf(stderr, "usage: suffsim_dem_bench --case A|B|C [--smoke] [--threads N] "
                            "[--data FILE] [--steps N] [--mass KG]\n");
            return 2;
        }
    }
    if (scale)
        return scale_run(scale, steps_opt > 0 ? (uint64_t)steps_opt : 200, threads);
    bcase c;
    if (make_case(cname, smoke, &c)) {
        fprintf(stderr, "suffsim_dem_bench: unknown case '%s'\n", cname);
        return 2;
    }
    if (mass_opt > 0 && c.mass > 0)
        c.mass = mass_opt;
    if (steps_opt >= 0)
        c.fixed_steps = (uint64_t)steps_opt;
    core_error e;
    core_error_clear(&e);
    dem_options o = DEM_OPTIONS_INIT;
    o.threads = threads;
    /* LIGGGHTS has no overlap check: with E = 5e6 Pa a falling 10 mm sphere
     * can press a 1.5 mm fine deep into its neighbour (dem-benchmarks.md:
     * fines are squeezed out and thrown up); only stop when a fine is
     * entirely inside its neighbour */
    o.overlap_limit = 2.0;
    dem_world *w;
    if (dem_world_create(&w, &o, &e))
        die("create", &e);
    /* Table 4.1 with E = 5e6 (dem-benchmarks.md, common settings) */
    dem_material m = DEM_MATERIAL_INIT;
    m.density = c.density;
    int mid;
    if (dem_world_add_material(w, &m, &mid, &e))
        die("material", &e);
    dem_wall_spec fl = DEM_WALL_SPEC_INIT, cy = DEM_WALL_SPEC_INIT;
    cy.type = "cylinder";
    cy.radius = c.R;
    if (dem_world_add_wall(w, &fl, NULL, &e) || dem_world_add_wall(w, &cy, NULL, &e))
        die("walls", &e);
    double *radii;
    int *groups;
    size_t n = make_radii(&c, &radii, &groups);
    dem_insert_spec ins = {DEM_REGION_CYLINDER, {0, 0, c.zlo}, {0, 0, c.zhi}, {0, 0}, c.ins_R,
                           42, 1, 100000};
    double t0 = core_time_wall();
    if (dem_world_insert(w, &ins, n, radii, NULL, groups, NULL, &e))
        die("insert", &e);
    double t_ins = core_time_wall() - t0;
    if (data && write_data(data, w, &c)) {
        fprintf(stderr, "suffsim_dem_bench: cannot write %s\n", data);
        return 1;
    }
    dem_timestep_info ti;
    if (dem_world_timestep(w, &ti, &e))
        die("timestep", &e);
    uint64_t steps = 0;
    int settled = 1;
    t0 = core_time_wall();
    double c0 = core_time_cpu();
    if (c.fixed_steps) {
        if (dem_world_step(w, c.fixed_steps, &e))
            die("step", &e);
        steps = c.fixed_steps;
    } else {
        uint64_t max_steps = smoke ? 3000 : 2000000;
        int rc = dem_world_settle(w, 1e-3, 1000, smoke ? 0.0 : c.t_min, max_steps, &steps, &e);
        if (rc == CORE_EFAIL && strstr(e.msg, "not settled"))
            settled = 0;
        else if (rc)
            die("settle", &e);
    }
    double loop = core_time_wall() - t0, cpu = core_time_cpu() - c0;
    double dmax = 0.0;
    dem_particles p;
    dem_world_get_particles(w, &p);
    for (size_t i = 0; i < p.n; i++)
        dmax = fmax(dmax, 2 * p.radius[i]);
    double H = dem_world_bed_height(w, 0, 0, c.R, dmax);
    double por = H > 0 ? 1.0 - dem_world_solid_volume(w) / (M_PI * c.R * c.R * H) : NAN;
    dem_contact_stats cs;
    dem_world_get_contact_stats(w, &cs);
    printf("case=%s particles=%zu steps=%llu dt=%.6g seconds=%.3f pps=%.6g cpu_seconds=%.3f "
           "cpu_pps=%.6g settled=%d "
           "bed_height=%.6g porosity=%.6g coordination=%.4g insert_seconds=%.3f threads=%d R=%.6g "
           "d_max=%.6g fixed=%llu t_min=%.6g\n",
           c.name, p.n, (unsigned long long)steps, ti.dt, loop, (double)p.n * steps / loop, cpu,
           (double)p.n * steps / cpu, settled,
           H, por, cs.coordination, t_ins, threads, c.R, dmax, (unsigned long long)c.fixed_steps,
           smoke ? 0.0 : c.t_min);
    free(radii);
    free(groups);
    dem_world_destroy(w);
    return 0;
}
