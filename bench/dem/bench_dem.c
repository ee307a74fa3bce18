/*
 * bench_dem.c - the suffsim side of bench/dem-vs-liggghts: builds one of the
 * reference problems of /work/shared/reference/dem-benchmarks.md (A
 * monodisperse pour, B PSD2 after F4, C PSD2 after F5) or the dense wide
 * beds of issue 13 (D: C's soil poured to a settled bed, then a fixed window
 * of steps on that bed; D6: the same with F6), inserts it, writes
 * the inserted state as a LIGGGHTS data file (so both codes start from the
 * same spheres), runs it (to the settling criterion, or a fixed number of
 * steps) and prints one line of key=value pairs.
 *
 *   suffsim_dem_bench --case A|B|C|D|D6 [--smoke] [--threads N] [--data FILE]
 *                     [--steps N] [--mass KG] [--window N] [--skin M] [--skin-steps N]
 *                     [--save-bed FILE] [--load-bed FILE] [--bed-time T]
 *   (--load-bed with --data writes the loaded bed, velocities and spins too,
 *   as the LIGGGHTS data file)
 *
 * D, D6: settled when the translational v_eq = sqrt(2 KE_trans / M) is below
 * 1 mm/s (checked every 1000 steps, not before t_min; the pa job's
 * criterion: the rotational energy of a few spinning fines keeps the full
 * v_eq above it for seconds), then --window steps (5000) timed on their own:
 * the dense-bed throughput.  Also printed: the CPU time to the bed and the
 * peak resident memory.
 *   suffsim_dem_bench --scale N [--steps S] [--threads T]
 *
 * --scale: the linear-scaling measurement: N spheres of the B soil (PSD2
 * after F4) placed at random at solid fraction 0.30 in a periodic cube (as
 * problem D), no gravity, random velocities of 0.1 m/s, S steps (200).
 * Memory: maxrss_kb is the process's peak; world_bytes_per_particle is the
 * peak above the process's before the first per-particle array, per
 * particle (bytes_per_particle: the whole peak per particle).
 */
#include "dem.h"

#include <math.h>
#include <stdio.h>
#include <sys/resource.h>
#include <stdlib.h>
#include <string.h>

typedef struct frac {
    double rmin, rmax, share;
} frac;

typedef struct bcase {
    const char *name;
    double density, mass; /* kg/m^3, kg (0: count given) */
    size_t count;         /* monodisperse count */
    double R, ins_R, zlo, zhi;
    double t_min; /* settling not checked before this time */
    int nfrac;
    frac f[6];
    uint64_t fixed_steps; /* 0: run to the settling criterion */
    int dense;            /* D: translational criterion, then a window */
} bcase;

static int make_case(const char *name, int smoke, bcase *c)
{
    memset(c, 0, sizeof *c);
    /* The cases as a table, a case per block: clang-format would put each of the
     * 13 fields of an initializer on a line of its own. */
    /* clang-format off */
    if (strcmp(name, "A") == 0) {
        *c = (bcase){"A", 2500, 0, smoke ? 600 : 10000, 0.070, 0.068, 0.010, 0.100, 0.3, 1,
                     {{0.002, 0.002, 1.0}}, 0, 0};
        if (smoke) {
            c->R = 0.02;
            c->ins_R = 0.019;
        }
    } else if (strcmp(name, "B") == 0) {
        *c = (bcase){"B", 2520, smoke ? 0.4 : 7.5, 0, 0.050, 0.049, 0.005, 1.20, 0.6, 4,
                     {{0.008, 0.010, 0.6878}, {0.00315, 0.008, 0.1908}, {0.0025, 0.0025, 0.0408},
                      {0.0015, 0.0015, 0.0806}},
                     0, 0};
        if (smoke)
            c->zhi = 0.25;
    } else if (strcmp(name, "C") == 0) {
        /* kgv5 shares of appendix B.1; 1 kg in a 3 D_max cylinder, fixed steps */
        *c = (bcase){"C", 2520, smoke ? 0.1 : 1.0, 0, 0.030, 0.029, 0.005, 0.50, 0.6, 5,
                     {{0.008, 0.010, 0.6674}, {0.00315, 0.008, 0.1851}, {0.0025, 0.0025, 0.0396},
                      {0.0015, 0.0015, 0.0783}, {0.0005, 0.00065, 0.0296}},
                     smoke ? 300 : 5000, 0};
        if (smoke)
            c->zhi = 0.2;
    } else if (strcmp(name, "D") == 0) {
        /* C's soil and cylinder (PSD2 F1..F5, kgv5 shares, 1 kg, 60 mm), to the bed */
        *c = (bcase){"D", 2520, smoke ? 0.05 : 1.0, 0, 0.030, 0.029, 0.005, 0.50, 0.3, 5,
                     {{0.008, 0.010, 0.6674}, {0.00315, 0.008, 0.1851}, {0.0025, 0.0025, 0.0396},
                      {0.0015, 0.0015, 0.0783}, {0.0005, 0.00065, 0.0296}},
                     0, 1};
        if (smoke)
            c->zhi = 0.1;
    } else if (strcmp(name, "D6") == 0) {
        /* PSD2 F1..F6 (psd2.yaml's shares, size ratio 40), 0.25 kg in the same
         * cylinder: about 3.5e4 grains, 3e4 of them F6 */
        *c = (bcase){"D6", 2520, smoke ? 0.01 : 0.25, 0, 0.030, 0.029, 0.005, 0.50, 0.3, 6,
                     {{0.008, 0.010, 0.6424}, {0.00315, 0.008, 0.1782}, {0.0025, 0.0025, 0.0381},
                      {0.0015, 0.0015, 0.0753}, {0.0005, 0.00065, 0.0285},
                      {0.00025, 0.000375, 0.0375}},
                     0, 1};
        if (smoke)
            c->zhi = 0.1;
    } else {
        return -1;
    }
    /* clang-format on */
    return 0;
}

/* realloc or exit: the benchmark has nothing to go on with when memory runs out. */
static void *xrealloc(void *p, size_t size)
{
    void *q = realloc(p, size);
    if (!q) {
        fprintf(stderr, "suffsim_dem_bench: out of memory (%zu bytes)\n", size);
        exit(1);
    }
    return q;
}

/* Radii of the case: per fraction, uniform radii drawn until its mass share
 * is reached (the last sphere is kept when it brings the mass closer). */
static size_t make_radii(const bcase *c, double **out, int **groups)
{
    size_t n = 0, cap = 1024;
    double *r = xrealloc(NULL, cap * sizeof *r);
    int *g = xrealloc(NULL, cap * sizeof *g);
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
                r = xrealloc(r, cap * sizeof *r);
                g = xrealloc(g, cap * sizeof *g);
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

/* with_v: a Velocities section too (a loaded bed: LIGGGHTS starts from its
 * motion; the contact history cannot be carried, LIGGGHTS starts without) */
static int write_data(const char *file, const dem_world *w, const bcase *c, int with_v)
{
    FILE *f = fopen(file, "w");
    if (!f)
        return -1;
    dem_particles p;
    dem_world_get_particles(w, &p);
    double top = 0.0;
    for (size_t i = 0; i < p.n; i++)
        top = fmax(top, p.x[i][2] + p.radius[i]);
    fprintf(f, "suffsim bench case %s: inserted state\n\n%zu atoms\n1 atom types\n\n", c->name,
            p.n);
    fprintf(f, "%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n%.17g %.17g zlo zhi\n\nAtoms\n\n",
            -c->R - 0.001, c->R + 0.001, -c->R - 0.001, c->R + 0.001, -0.001,
            fmax(top, c->zhi) + 0.5);
    for (size_t i = 0; i < p.n; i++)
        fprintf(f, "%llu 1 %.17g %.17g %.17g %.17g %.17g\n", (unsigned long long)p.id[i] + 1,
                2 * p.radius[i], c->density, p.x[i][0], p.x[i][1], p.x[i][2]);
    if (with_v) {
        fprintf(f, "\nVelocities\n\n");
        for (size_t i = 0; i < p.n; i++)
            fprintf(f, "%llu %.17g %.17g %.17g %.17g %.17g %.17g\n",
                    (unsigned long long)p.id[i] + 1, p.v[i][0], p.v[i][1], p.v[i][2], p.omega[i][0],
                    p.omega[i][1], p.omega[i][2]);
    }
    return fclose(f);
}

/* --skin, --skin-steps: the neighbour list's skin (m, 0: the smallest
 * radius) and its adaptive length (dem_options.skin_steps) */
static double g_skin = 0.0, g_skin_steps = 0.0;
/* --save-bed FILE: the world at the bed, for --load-bed FILE (the window on
 * it alone, to time the dense phase again without the pour) */
static const char *g_save_bed = NULL, *g_load_bed = NULL;
/* --bed-time T: the bed is also reached at T s of simulated time (settled=0) */
static double g_bed_time = 0.0;

static void die(const char *what, const core_error *e)
{
    fprintf(stderr, "suffsim_dem_bench: %s: %s\n", what, e->msg);
    exit(1);
}

static int scale_run(size_t n, uint64_t steps, int threads)
{
    /* the process's peak before any per-particle array (the C library, the
     * loader): what the world costs per particle is the peak above it */
    struct rusage ru0;
    getrusage(RUSAGE_SELF, &ru0);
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
    free(r); /* the input radii: the world holds its own */
    r = NULL;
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
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    printf("scale particles=%zu steps=%llu seconds=%.3f pps=%.6g cpu_seconds=%.3f cpu_pps=%.6g "
           "box=%.4g contacts=%zu pairs=%zu maxrss_kb=%ld base_rss_kb=%ld bytes_per_particle=%.0f "
           "world_bytes_per_particle=%.0f insert_seconds=%.3f threads=%d\n",
           n, (unsigned long long)steps, loop, (double)n * steps / loop, cpu,
           (double)n * steps / cpu, L, cs.contacts, cs.pairs, ru.ru_maxrss, ru0.ru_maxrss,
           ru.ru_maxrss * 1024.0 / (double)n, (ru.ru_maxrss - ru0.ru_maxrss) * 1024.0 / (double)n,
           t_ins, threads);
    dem_world_destroy(w);
    return 0;
}

/* The case's world: material, walls, radii, the inserted state (written as
 * a LIGGGHTS data file when `data` is set), the time step. */
static dem_world *setup_world(const bcase *cp, int threads, const char *data, double *t_ins_out,
                              dem_timestep_info *ti_out)
{
    bcase c = *cp;
    core_error e;
    core_error_clear(&e);
    dem_options o = DEM_OPTIONS_INIT;
    o.threads = threads;
    /* LIGGGHTS has no overlap check: with E = 5e6 Pa a falling 10 mm sphere
     * can press a 1.5 mm fine deep into its neighbour (dem-benchmarks.md:
     * fines are squeezed out and thrown up); only stop when a fine is
     * entirely inside its neighbour */
    o.overlap_limit = 2.0;
    o.skin = g_skin;
    o.skin_steps = g_skin_steps;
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
    dem_insert_spec ins = {
        DEM_REGION_CYLINDER, {0, 0, c.zlo}, {0, 0, c.zhi}, {0, 0}, c.ins_R, 42, 1, 100000};
    double t0 = core_time_wall();
    if (dem_world_insert(w, &ins, n, radii, NULL, groups, NULL, &e))
        die("insert", &e);
    double t_ins = core_time_wall() - t0;
    if (data && write_data(data, w, &c, 0)) {
        fprintf(stderr, "suffsim_dem_bench: cannot write %s\n", data);
        exit(1);
    }
    dem_timestep_info ti;
    if (dem_world_timestep(w, &ti, &e))
        die("timestep", &e);
    *t_ins_out = t_ins;
    *ti_out = ti;
    free(radii);
    free(groups);
    return w;
}

static double veq_trans(const dem_world *w)
{
    dem_energy en;
    dem_world_get_energy(w, &en);
    dem_particles p;
    dem_world_get_particles(w, &p);
    double mass = 0.0;
    for (size_t i = 0; i < p.n; i++)
        mass += p.mass[i];
    return mass > 0 ? sqrt(2.0 * en.kinetic_trans / mass) : 0.0;
}

static double bed_porosity(const dem_world *w, const bcase *c, double *H_out, double *dmax_out)
{
    double dmax = 0.0;
    dem_particles p;
    dem_world_get_particles(w, &p);
    for (size_t i = 0; i < p.n; i++)
        dmax = fmax(dmax, 2 * p.radius[i]);
    double H = dem_world_bed_height(w, 0, 0, c->R, dmax);
    *H_out = H;
    *dmax_out = dmax;
    return H > 0 ? 1.0 - dem_world_solid_volume(w) / (M_PI * c->R * c->R * H) : NAN;
}

/* D, D6: to the settled bed (translational v_eq), then a timed window */
static int dense_run(const bcase *c, int smoke, int threads, const char *data, uint64_t window)
{
    core_error e;
    core_error_clear(&e);
    double t_ins;
    dem_timestep_info ti;
    dem_world *w;
    int loaded = 0;
    if (g_load_bed) {
        FILE *f = fopen(g_load_bed, "rb");
        if (!f) {
            fprintf(stderr, "suffsim_dem_bench: cannot read %s\n", g_load_bed);
            exit(1);
        }
        fseek(f, 0, SEEK_END);
        long len = ftell(f);
        fseek(f, 0, SEEK_SET);
        void *buf = malloc((size_t)len);
        if (fread(buf, 1, (size_t)len, f) != (size_t)len)
            exit(1);
        fclose(f);
        if (dem_world_load(&w, buf, (size_t)len, &e))
            die("load", &e);
        free(buf);
        dem_world_set_threads(w, threads);
        t_ins = 0;
        if (dem_world_timestep(w, &ti, &e))
            die("timestep", &e);
        loaded = 1;
        /* --data with --load-bed: the saved bed for LIGGGHTS (the window on
         * the same dense state in both codes) */
        if (data && write_data(data, w, c, 1)) {
            fprintf(stderr, "suffsim_dem_bench: cannot write %s\n", data);
            exit(1);
        }
    } else {
        w = setup_world(c, threads, data, &t_ins, &ti);
    }
    uint64_t max_steps = smoke ? 3000 : 3000000, steps = 0, every = 1000;
    if (g_bed_time > 0) {
        uint64_t cap = (uint64_t)ceil(g_bed_time / ti.dt / every - 1e-9) * every;
        if (cap < max_steps)
            max_steps = cap;
    }
    uint64_t rb0 = dem_world_rebuilds(w);
    double t0 = core_time_wall(), c0 = core_time_cpu();
    int settled = 0;
    while (!loaded && steps < max_steps) {
        if (dem_world_step(w, every, &e))
            die("step", &e);
        steps += every;
        if (getenv("SUFFSIM_BENCH_TRACE")) {
            dem_energy en;
            dem_world_get_energy(w, &en);
            dem_particles q;
            dem_world_get_particles(w, &q);
            double vmax = 0, rv = 0, zv = 0;
            size_t fast = 0;
            for (size_t i = 0; i < q.n; i++) {
                double v =
                    sqrt(q.v[i][0] * q.v[i][0] + q.v[i][1] * q.v[i][1] + q.v[i][2] * q.v[i][2]);
                fast += v > 0.1;
                if (v > vmax) {
                    vmax = v;
                    rv = q.radius[i];
                    zv = q.x[i][2];
                }
            }
            fprintf(stderr,
                    "t=%.4f veq_trans=%.4g ke_trans=%.4g ke_rot=%.4g rebuilds=%llu vmax=%.3g "
                    "(r %.3g mm, z %.3g mm) above_0.1m/s=%zu\n",
                    dem_world_get_time(w), veq_trans(w), en.kinetic_trans, en.kinetic_rot,
                    (unsigned long long)(dem_world_rebuilds(w) - rb0), vmax, rv * 1e3, zv * 1e3,
                    fast);
        }
        if (dem_world_get_time(w) + 1e-12 >= (smoke ? 0.0 : c->t_min) && veq_trans(w) < 1e-3) {
            settled = 1;
            break;
        }
    }
    settled |= loaded;
    double bed_s = core_time_wall() - t0, bed_cpu = core_time_cpu() - c0;
    if (g_save_bed) {
        void *buf;
        size_t len;
        if (dem_world_save(w, &buf, &len, &e))
            die("save", &e);
        FILE *f = fopen(g_save_bed, "wb");
        if (!f || fwrite(buf, 1, len, f) != len || fclose(f)) {
            fprintf(stderr, "suffsim_dem_bench: cannot write %s\n", g_save_bed);
            exit(1);
        }
        core_free(buf);
    }
    uint64_t rb_bed = dem_world_rebuilds(w) - rb0;
    double t1 = core_time_wall(), c1 = core_time_cpu();
    if (window && dem_world_step(w, window, &e))
        die("window", &e);
    double win_s = core_time_wall() - t1, win_cpu = core_time_cpu() - c1;
    uint64_t rb_win = dem_world_rebuilds(w) - rb0 - rb_bed;
    double H, dmax, por = bed_porosity(w, c, &H, &dmax);
    dem_particles p;
    dem_world_get_particles(w, &p);
    dem_contact_stats cs;
    dem_world_get_contact_stats(w, &cs);
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    double n = (double)p.n;
    printf(
        "case=%s particles=%zu steps=%llu dt=%.6g settled=%d bed_seconds=%.3f bed_cpu_seconds=%.3f "
        "bed_rebuilds=%llu window_steps=%llu window_seconds=%.3f window_cpu_seconds=%.3f "
        "window_rebuilds=%llu pps=%.6g cpu_pps=%.6g window_pps=%.6g window_cpu_pps=%.6g "
        "cpu_seconds=%.3f maxrss_kb=%ld bytes_per_particle=%.0f bed_height=%.6g porosity=%.6g "
        "coordination=%.4g insert_seconds=%.3f threads=%d R=%.6g d_max=%.6g fixed=0 "
        "t_min=%.6g window=%llu\n",
        c->name, p.n, (unsigned long long)steps, ti.dt, settled, bed_s, bed_cpu,
        (unsigned long long)rb_bed, (unsigned long long)window, win_s, win_cpu,
        (unsigned long long)rb_win, n * steps / bed_s, n * steps / bed_cpu,
        window ? n * window / win_s : 0.0, window ? n * window / win_cpu : 0.0, bed_cpu + win_cpu,
        ru.ru_maxrss, ru.ru_maxrss * 1024.0 / n, H, por, cs.coordination, t_ins, threads, c->R,
        dmax, smoke ? 0.0 : c->t_min, (unsigned long long)window);
    dem_world_destroy(w);
    return settled ? 0 : 3;
}

int main(int argc, char **argv)
{
    const char *cname = "A", *data = NULL;
    int smoke = 0, threads = 1;
    long long steps_opt = -1;
    double mass_opt = 0;
    long long window_opt = -1;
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
        else if (strcmp(argv[i], "--save-bed") == 0 && i + 1 < argc)
            g_save_bed = argv[++i];
        else if (strcmp(argv[i], "--load-bed") == 0 && i + 1 < argc)
            g_load_bed = argv[++i];
        else if (strcmp(argv[i], "--bed-time") == 0 && i + 1 < argc)
            g_bed_time = atof(argv[++i]);
        else if (strcmp(argv[i], "--skin") == 0 && i + 1 < argc)
            g_skin = atof(argv[++i]);
        else if (strcmp(argv[i], "--skin-steps") == 0 && i + 1 < argc)
            g_skin_steps = atof(argv[++i]);
        else if (strcmp(argv[i], "--window") == 0 && i + 1 < argc)
            window_opt = atoll(argv[++i]);
        else if (strcmp(argv[i], "--scale") == 0 && i + 1 < argc)
            scale = (size_t)atoll(argv[++i]);
        else {
            fprintf(stderr,
                    "usage: suffsim_dem_bench --case A|B|C|D|D6 [--smoke] [--threads N] "
                    "[--data FILE] [--steps N] [--mass KG] [--window N] [--skin M] "
                    "[--skin-steps N] [--save-bed FILE] [--load-bed FILE] [--bed-time T]\n");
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
    if (c.dense && steps_opt < 0)
        return dense_run(&c, smoke, threads, data,
                         window_opt >= 0 ? (uint64_t)window_opt
                         : smoke         ? 200
                                         : 5000);
    double t_ins;
    dem_timestep_info ti;
    dem_world *w = setup_world(&c, threads, data, &t_ins, &ti);
    core_error e;
    core_error_clear(&e);
    double t0;
    if (steps_opt == 0) { /* --steps 0: the inserted state only (and its data file) */
        dem_particles p0;
        dem_world_get_particles(w, &p0);
        printf("case=%s particles=%zu steps=0 dt=%.6g R=%.6g d_max=%.6g insert_seconds=%.3f\n",
               c.name, p0.n, ti.dt, c.R, 2 * c.f[0].rmax, t_ins);
        dem_world_destroy(w);
        return 0;
    }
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
           (double)p.n * steps / cpu, settled, H, por, cs.coordination, t_ins, threads, c.R, dmax,
           (unsigned long long)c.fixed_steps, smoke ? 0.0 : c.t_min);
    dem_world_destroy(w);
    return 0;
}
