/*
 * test_pack.c - lattices, overlap-corrected porosity, the SFT rules, the REV
 * rule and the MFBA growth factor.
 */
#include "harness.h"
#include "io.h"
#include "pack.h"

#include <math.h>
#include <stdlib.h>

TEST(simple_cubic_lattice_has_porosity_one_minus_pi_over_six)
{
    static const pack_lattice_kind kinds[] = {PACK_LATTICE_SC, PACK_LATTICE_BCC, PACK_LATTICE_FCC};
    static const double exact[] = {1.0 - M_PI / 6.0, 1.0 - M_PI * sqrt(3.0) / 8.0,
                                   1.0 - M_PI / (3.0 * sqrt(2.0))};
    for (int k = 0; k < 3; k++) {
        pack_spheres s;
        pack_porosity p;
        core_error e;
        pack_spheres_init(&s);
        CHECK(pack_lattice_generate(kinds[k], 0.002, 5, 4, 3, &s, &e) == CORE_OK);
        CHECK(pack_porosity_compute(&s, &p, &e) == CORE_OK);
        CHECK_NEAR(p.apparent, exact[k], 1e-12);
        CHECK_NEAR(p.corrected, exact[k], 1e-12); /* touching spheres do not overlap */
        CHECK_NEAR(1.0 - pack_lattice_solid_fraction(kinds[k]), exact[k], 1e-15);
        pack_spheres_free(&s);
    }
    /* Touching neighbours: SC has 6, BCC 8, FCC 12 per sphere. */
}

/* A spherical cap of height h of a sphere of radius r: pi h^2 (3r - h) / 3. */
static double cap(double r, double h)
{
    return M_PI * h * h * (3 * r - h) / 3.0;
}

TEST(overlap_corrected_porosity_is_exact_for_two_overlapping_spheres)
{
    double r1 = 0.01, r2 = 0.006, d = 0.013;
    /* Independent route: the lens is two caps; the plane of intersection is
     * at distance a = (d^2 + r1^2 - r2^2) / (2d) from centre 1. */
    double a = (d * d + r1 * r1 - r2 * r2) / (2 * d);
    double lens = cap(r1, r1 - a) + cap(r2, r2 - (d - a));
    CHECK_NEAR(pack_lens_volume(r1, r2, d), lens, 1e-18);
    pack_spheres s;
    pack_porosity p;
    core_error e;
    pack_spheres_init(&s);
    pack_spheres_push(&s, 0.05, 0.05, 0.05, r1, 0);
    pack_spheres_push(&s, 0.05 + d, 0.05, 0.05, r2, 1);
    s.box_hi[0] = s.box_hi[1] = s.box_hi[2] = 0.1;
    CHECK(pack_porosity_compute(&s, &p, &e) == CORE_OK);
    double vs = 4.0 / 3.0 * M_PI * (r1 * r1 * r1 + r2 * r2 * r2);
    CHECK_NEAR(p.apparent, 1 - vs / 1e-3, 1e-15);
    CHECK_NEAR(p.corrected, 1 - (vs - lens) / 1e-3, 1e-15);
    CHECK_EQ_INT(p.overlapping_pairs, 1);
    /* The same pair across a periodic boundary. */
    s.x[0] = 0.004;
    s.x[1] = 0.004 - d + 0.1;
    s.periodic[0] = 1;
    CHECK(pack_porosity_compute(&s, &p, &e) == CORE_OK);
    CHECK_NEAR(p.overlap_volume, lens, 1e-18);
    /* Contained and apart. */
    CHECK_NEAR(pack_lens_volume(0.01, 0.002, 0.005), 4.0 / 3.0 * M_PI * 8e-9, 1e-21);
    CHECK(pack_lens_volume(0.01, 0.002, 0.0121) == 0.0);
    pack_spheres_free(&s);
}

TEST(multilevel_pair_search_finds_every_overlap_of_a_wide_psd)
{
    /* 1500 spheres, radii 0.05..5 mm (100:1), random positions: the overlap
     * sum equals the brute-force O(N^2) sum, periodic and not. */
    for (int periodic = 0; periodic < 2; periodic++) {
        core_rng rng;
        core_rng_init(&rng, 11, (uint64_t)periodic);
        pack_spheres s;
        pack_spheres_init(&s);
        const double L = 0.04;
        for (int i = 0; i < 1500; i++) {
            double r = 5e-5 * pow(100.0, core_rng_uniform(&rng) * core_rng_uniform(&rng));
            pack_spheres_push(&s, L * core_rng_uniform(&rng), L * core_rng_uniform(&rng),
                              L * core_rng_uniform(&rng), r, 0);
        }
        s.box_hi[0] = s.box_hi[1] = s.box_hi[2] = L;
        s.periodic[0] = s.periodic[1] = s.periodic[2] = periodic;
        pack_porosity p;
        core_error e;
        CHECK(pack_porosity_compute(&s, &p, &e) == CORE_OK);
        double brute = 0;
        size_t pairs = 0;
        for (size_t i = 0; i < s.n; i++)
            for (size_t j = i + 1; j < s.n; j++) {
                double d3[3] = {s.x[j] - s.x[i], s.y[j] - s.y[i], s.z[j] - s.z[i]};
                for (int a = 0; a < 3 && periodic; a++)
                    d3[a] -= L * nearbyint(d3[a] / L);
                double d = sqrt(d3[0] * d3[0] + d3[1] * d3[1] + d3[2] * d3[2]);
                double v = pack_lens_volume(s.r[i], s.r[j], d);
                if (v > 0) {
                    brute += v;
                    pairs++;
                }
            }
        CHECK(pairs > 50);
        CHECK_EQ_INT(p.overlapping_pairs, pairs);
        CHECK_NEAR(p.overlap_volume, brute, 1e-12 * brute);
        pack_spheres_free(&s);
    }
}

/* Thesis Table 5.3 (SRT column) and Tables A.2-A.5 (SFT1..4 of PSD1): the
 * skeleton F1..F4 (D_s = F4) under the 2 % plateau rule. */
/* Issue 14, item 3: the solid volume of a core cylinder, against closed forms
 * and a point count. */
TEST(solid_volume_in_a_cylinder_matches_closed_forms_and_a_point_count)
{
    pack_spheres s;
    pack_spheres_init(&s);
    CHECK(pack_spheres_push(&s, 0, 0, 0, 1.0, 0) == 0);
    /* a sphere on the axis of a thinner cylinder: (4 pi / 3)(r^3 - (r^2 - c^2)^(3/2)) */
    for (double c = 0.2; c < 1.0; c += 0.2) {
        double want = 4.0 * M_PI / 3.0 * (1.0 - pow(1.0 - c * c, 1.5));
        double got = pack_cylinder_solid_volume(&s, 0, 0, c, -5, 5);
        CHECK_MSG(fabs(got - want) < 1e-9 * want, "c %g: %.12g, want %.12g", c, got, want);
    }
    /* wholly inside, cut at its equator: half of it, exactly */
    CHECK_NEAR(pack_cylinder_solid_volume(&s, 0, 0, 3.0, -5, 0), 2.0 * M_PI / 3.0, 1e-12);
    CHECK_NEAR(pack_cylinder_solid_volume(&s, 5, 0, 3.0, -5, 5), 0.0, 0);
    /* off the axis, crossing the wall and cut by a plane: a 240^3 point count */
    const double cases[][4] = {{0.9, 1.5, -5, 5}, {1.6, 1.5, -0.3, 0.6}, {0.3, 0.5, -5, 0.2}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        double d = cases[k][0], rc = cases[k][1], zlo = cases[k][2], zhi = cases[k][3];
        s.x[0] = d;
        double got = pack_cylinder_solid_volume(&s, 0, 0, rc, zlo, zhi);
        const int n = 240;
        const double h = 2.0 / n;
        long in = 0;
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++)
                for (int l = 0; l < n; l++) {
                    double x = -1 + (i + 0.5) * h, y = -1 + (j + 0.5) * h, z = -1 + (l + 0.5) * h;
                    if (x * x + y * y + z * z < 1 && (x + d) * (x + d) + y * y < rc * rc &&
                        z > zlo && z < zhi)
                        in++;
                }
        double want = in * h * h * h;
        CHECK_MSG(fabs(got - want) < 2e-3 * want, "d %g rc %g z %g..%g: %.6g, count %.6g", d, rc,
                  zlo, zhi, got, want);
    }
    pack_spheres_free(&s);
}

TEST(plateau_rule_finds_the_thesis_separation_point)
{
    static const double t53[] = {15.20, 19.70, 20.55, 21.70, 21.50, 21.90, 21.70};
    static const double a2[] = {15.2, 19.7, 20.5, 21.7, 21.5, 21.9, 20.9, 21.4};
    static const double a3[] = {15.5, 19.6, 20.6, 21.1, 21.2, 21.3, 20.6, 21.4};
    static const double a4[] = {15.3, 20.1, 20.6, 21.1, 21.2, 21.3, 20.6, 21.4};
    CHECK_EQ_INT(pack_sft_separation_plateau(t53, 7, 0.02), 4);
    CHECK_EQ_INT(pack_sft_separation_plateau(a2, 8, 0.02), 4);
    CHECK_EQ_INT(pack_sft_separation_plateau(a3, 8, 0.02), 4);
    CHECK_EQ_INT(pack_sft_separation_plateau(a4, 8, 0.02), 4);
    CHECK_EQ_INT(pack_sft_separation_plateau(t53, 0, 0.02), 0);
}

TEST(annp_rule_takes_the_largest_jump)
{
    static const double annp[] = {3.1, 3.6, 4.0, 4.3, 7.9, 8.2};
    CHECK_EQ_INT(pack_sft_separation_annp(annp, 6), 4);
    static const double flat[] = {5, 4, 3};
    CHECK_EQ_INT(pack_sft_separation_annp(flat, 3), 0);
}

TEST(sft_step_masses_keep_each_fraction_mass)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/jobs/soils/psd2.yaml", th_source_dir());
    core_errlist errs;
    io_doc *doc;
    io_doc_kind kind;
    psd p;
    core_errlist_init(&errs);
    CHECK(io_load_document(path, &doc, &kind, &errs) == CORE_OK);
    CHECK(io_psd_read(doc, io_doc_root(doc), "", &p, NULL, &errs) == CORE_OK);
    io_doc_free(doc);
    core_errlist_free(&errs);
    /* Appendix B.1: M = 5.405 kg; F1 = 3.472 kg in every step; frakmass. */
    static const double frakmass[6] = {3.472, 4.435, 4.641, 5.048, 5.202, 5.405};
    for (size_t k = 1; k <= 6; k++) {
        double m[6], tot;
        core_error e;
        CHECK(pack_sft_step_masses(&p, 5.405, k, m, &tot, &e) == CORE_OK);
        CHECK_NEAR(m[0], 3.472, 5e-4);
        CHECK_NEAR(tot, frakmass[k - 1], 3e-3);
    }
}

TEST(rev_rule_is_eqs_4_3_and_4_4)
{
    pack_rev_rule r;
    pack_rev_rule_eval(3.5, 5.0, &r);
    CHECK_NEAR(r.mass_limit_kg, 3.39, 1e-12); /* 1.01 x 5 - 1.66 */
    CHECK(r.satisfied);
    pack_rev_rule_eval(3.3, 4.0, &r);
    CHECK_NEAR(r.mass_limit_kg, 3.2, 0); /* eq. 4.3 dominates below ratio 4.8 */
    CHECK(r.mass_ok && !r.diameter_ok && !r.satisfied);
    pack_rev_rule_eval(5.0, 7.0, &r);
    CHECK_NEAR(r.mass_limit_kg, 5.41, 1e-12);
    CHECK(!r.mass_ok);
}

TEST(mfba_growrate_slows_near_the_target_pressure)
{
    double p0 = pack_mfba_growrate(0, 10e6), pt = pack_mfba_growrate(10e6, 10e6);
    CHECK_NEAR(p0, pow(1.01, 1.0001), 1e-15);
    CHECK_NEAR(pt, pow(1.01, 1e-4), 1e-15);
    CHECK(pack_mfba_growrate(20e6, 10e6) < 1.0);
    CHECK(p0 > pt && pt > 1.0);
}

TEST(lattice_neighbour_counts_are_the_coordination_numbers)
{
    static const pack_lattice_kind kinds[] = {PACK_LATTICE_SC, PACK_LATTICE_BCC, PACK_LATTICE_FCC};
    static const int coord[] = {6, 8, 12};
    for (int k = 0; k < 3; k++) {
        pack_spheres s;
        core_error e;
        pack_spheres_init(&s);
        CHECK(pack_lattice_generate(kinds[k], 0.001, 4, 4, 4, &s, &e) == CORE_OK);
        int *nb = calloc(s.n, sizeof *nb);
        /* A gap of 1 % of r: touching neighbours only (the next shell of SC is
         * at 2 sqrt(2) r, of BCC at 2.31 r, of FCC at 2.83 r). */
        CHECK(pack_neighbours(&s, 1e-5, NULL, nb, &e) == CORE_OK);
        for (size_t i = 0; i < s.n; i++)
            CHECK_EQ_INT(nb[i], coord[k]);
        free(nb);
        pack_spheres_free(&s);
    }
}

static psd mono(double d_mm)
{
    psd p;
    psd_init(&p);
    p.density = 2500;
    p.n = 1;
    p.f[0] = (psd_fraction){"F1", d_mm, d_mm, d_mm, 100, PSD_DRAW_RADIUS};
    return p;
}

TEST(psd_particles_reach_each_fraction_mass_within_half_a_particle)
{
    psd p;
    psd_init(&p);
    p.density = 2500;
    p.n = 2;
    p.f[0] = (psd_fraction){"F1", 8, 10, 8, 70, PSD_DRAW_RADIUS};
    p.f[1] = (psd_fraction){"F2", 2, 2, 2, 30, PSD_DRAW_RADIUS};
    double *r;
    int *f;
    size_t n;
    core_error e;
    CHECK(pack_psd_particles(&p, 0.5, 3, 0, &r, &f, &n, &e) == CORE_OK);
    double m[2] = {0, 0}, mmax[2] = {0, 0};
    for (size_t i = 0; i < n; i++) {
        double mi = 2500 * 4.0 / 3.0 * M_PI * r[i] * r[i] * r[i];
        m[f[i]] += mi;
        if (mi > mmax[f[i]])
            mmax[f[i]] = mi;
        if (f[i] == 0)
            CHECK(r[i] >= 4e-3 && r[i] <= 5e-3);
        else
            CHECK(r[i] == 1e-3);
    }
    CHECK(fabs(m[0] - 0.35) <= 0.5 * mmax[0] + 1e-12);
    CHECK(fabs(m[1] - 0.15) <= 0.5 * mmax[1] + 1e-12);
    /* Same seed, same particles; another seed, others. */
    double *r2;
    int *f2;
    size_t n2;
    CHECK(pack_psd_particles(&p, 0.5, 3, 0, &r2, &f2, &n2, &e) == CORE_OK);
    CHECK(n2 == n && memcmp(r, r2, n * sizeof *r) == 0);
    core_free(r2);
    core_free(f2);
    CHECK(pack_psd_particles(&p, 0.5, 4, 0, &r2, &f2, &n2, &e) == CORE_OK);
    CHECK(r2[0] != r[0]);
    core_free(r2);
    core_free(f2);
    core_free(r);
    core_free(f);
}

TEST(compaction_lowers_the_bed)
{
    psd p = mono(4.0);
    pack_pour_options o = PACK_POUR_OPTIONS_INIT;
    pack_pour_result loose, dense;
    core_error e;
    o.container_diameter = 0.03;
    double mass = 300 * 2500 * 4.0 / 3.0 * M_PI * 8e-9; /* 300 spheres */
    int rc = pack_pour(&p, mass, &o, &loose, &e);
    CHECK_MSG(rc == CORE_OK, "pour: %s", e.msg);
    o.compaction.stress = 2000.0; /* Pa: 4e-4 of E = 5 MPa */
    rc = pack_pour(&p, mass, &o, &dense, &e);
    CHECK_MSG(rc == CORE_OK, "compaction: %s", e.msg);
    if (rc == CORE_OK) {
        CHECK_EQ_INT(loose.n, 300);
        CHECK(loose.bed_height > 0.01 && loose.bed_height < 0.06);
        CHECK(loose.porosity > 0.3 && loose.porosity < 0.55);
        CHECK_NEAR(dense.bed_height_poured, loose.bed_height, 1e-12); /* same pour */
        CHECK(dense.bed_height < loose.bed_height);
        CHECK_NEAR(dense.plate_stress, 2000.0, 0.05 * 2000.0);
        CHECK(dense.coordination > loose.coordination);
        CHECK(loose.annp >= loose.coordination);
    }
    pack_pour_result_free(&loose);
    pack_pour_result_free(&dense);
}

TEST(unloading_lifts_the_plate_and_the_bed_rebounds_a_little)
{
    /* The same pour compacted twice, once with unloading: the loaded state
     * of the second is the first's end, and without the plate the bed
     * springs back elastically (2.2 % here, at 4e-4 of E: most of this
     * soft bed's compaction is elastic) but stays below its poured height. */
    psd p = mono(4.0);
    pack_pour_options o = PACK_POUR_OPTIONS_INIT;
    pack_pour_result loaded, unloaded;
    core_error e;
    o.container_diameter = 0.03;
    o.compaction.stress = 2000.0;
    double mass = 300 * 2500 * 4.0 / 3.0 * M_PI * 8e-9;
    int rc = pack_pour(&p, mass, &o, &loaded, &e);
    CHECK_MSG(rc == CORE_OK, "compaction: %s", e.msg);
    o.compaction.unload = 1;
    int rc2 = pack_pour(&p, mass, &o, &unloaded, &e);
    CHECK_MSG(rc2 == CORE_OK, "unloading: %s", e.msg);
    if (rc == CORE_OK && rc2 == CORE_OK) {
        CHECK_EQ_INT(loaded.bed_height_loaded == 0.0, 1); /* not unloaded */
        CHECK_NEAR(unloaded.bed_height_loaded, loaded.bed_height, 1e-12);
        CHECK_NEAR(unloaded.porosity_loaded, loaded.porosity, 1e-12);
        CHECK(unloaded.bed_height > unloaded.bed_height_loaded);
        CHECK(unloaded.bed_height < 1.05 * unloaded.bed_height_loaded);
        CHECK(unloaded.bed_height < unloaded.bed_height_poured);
        CHECK(unloaded.porosity > unloaded.porosity_loaded);
        CHECK(unloaded.steps > loaded.steps);
        fprintf(stderr, "loaded %.6f m, unloaded %.6f m (rebound %.3f %%), poured %.6f m\n",
                unloaded.bed_height_loaded, unloaded.bed_height,
                100 * (unloaded.bed_height / unloaded.bed_height_loaded - 1),
                unloaded.bed_height_poured);
    }
    pack_pour_result_free(&loaded);
    pack_pour_result_free(&unloaded);
}

TEST(sft_heights_rise_with_each_skeleton_fraction_and_give_a_separation_point)
{
    /* A small gap-graded soil: two coarse skeleton fractions and a fine
     * fill that enters their pores.  Heights must rise with F2 and stay
     * within the plateau when the fill is added. */
    psd p;
    psd_init(&p);
    p.density = 2500;
    p.n = 3;
    p.f[0] = (psd_fraction){"F1", 8, 10, 8, 70, PSD_DRAW_RADIUS};
    p.f[1] = (psd_fraction){"F2", 5, 6, 5, 20, PSD_DRAW_RADIUS};
    p.f[2] = (psd_fraction){"F3", 2.5, 2.5, 2.5, 10, PSD_DRAW_RADIUS};
    pack_pour_options o = PACK_POUR_OPTIONS_INIT;
    o.container_diameter = 0.05;
    o.max_time = 5.0;
    pack_sft_result r;
    core_error e;
    int rc = pack_sft(&p, 0.06, 3, &o, 0.02, NULL, NULL, &r, &e);
    CHECK_MSG(rc == CORE_OK, "%s", e.msg);
    if (rc == CORE_OK) {
        CHECK_EQ_INT(r.nsteps, 3);
        CHECK(r.step[1].height > r.step[0].height);
        CHECK(r.step[2].porosity < r.step[1].porosity); /* the fill goes into the pores */
        CHECK_EQ_INT(r.separation_plateau, 2);          /* the fill does not raise the bed */
        CHECK_EQ_INT(r.separation_annp, 2);             /* the fines bring the ANNP jump */
        CHECK_NEAR(r.step[0].mass_kg, 0.042, 0.005);
        CHECK_NEAR(r.step[2].relative_height, 1.0, 0.03);
    }
}

TEST(mfba_reaches_the_target_pressure_within_5_percent)
{
    psd p;
    psd_init(&p);
    p.density = 2500;
    p.n = 2;
    p.f[0] = (psd_fraction){"F1", 8, 10, 8, 80, PSD_DRAW_RADIUS};
    p.f[1] = (psd_fraction){"F2", 4, 4, 4, 20, PSD_DRAW_RADIUS};
    pack_mfba_options o = PACK_MFBA_OPTIONS_INIT;
    o.box_side = 0.04;
    o.target_pressure = 1000.0; /* p/E = 2e-4 as the thesis's 10 MPa at 50 GPa */
    pack_mfba_result r;
    core_error e;
    int rc = pack_mfba(&p, &o, &r, &e);
    CHECK_MSG(rc == CORE_OK, "%s", e.msg);
    if (rc == CORE_OK) {
        CHECK_NEAR(r.pressure_grown, 1000.0, 50.0);
        CHECK(r.grows > 5);
        double phi = 1.0 - r.porosity.corrected;
        CHECK_MSG(phi > 0.5 && phi < 0.7, "solid fraction %g", phi);
        /* Overlaps make the apparent porosity lower than the real one. */
        CHECK(r.porosity.apparent < r.porosity.corrected);
        CHECK(r.porosity.corrected - r.porosity.apparent < 0.02);
        CHECK(r.coordination > 3.0);
    }
    pack_mfba_result_free(&r);
}

TEST(log_mass_draw_spreads_the_mass_evenly_over_log_d)
{
    /* PSD1's F3, 6.3-16 mm: drawn with the mass even in log d, half the mass
     * lies below the geometric mean sqrt(6.3 x 16) = 10.04 mm; drawn uniform
     * in radius, most of it lies above */
    psd p;
    psd_init(&p);
    p.density = 2500;
    p.n = 1;
    p.f[0] = (psd_fraction){"F3", 6.3, 16.0, 6.3, 100.0, PSD_DRAW_LOG_MASS};
    double *r, below[2] = {0, 0}, total[2] = {0, 0};
    int *f;
    size_t n;
    core_error e;
    for (int k = 0; k < 2; k++) {
        p.f[0].draw = k ? PSD_DRAW_RADIUS : PSD_DRAW_LOG_MASS;
        CHECK(pack_psd_particles(&p, 40.0, 5, 0, &r, &f, &n, &e) == CORE_OK);
        for (size_t i = 0; i < n; i++) {
            double m = r[i] * r[i] * r[i];
            CHECK(r[i] >= 3.15e-3 && r[i] <= 8e-3);
            total[k] += m;
            if (2 * r[i] < sqrt(6.3 * 16.0) * 1e-3)
                below[k] += m;
        }
        core_free(r);
        core_free(f);
    }
    CHECK_NEAR(below[0] / total[0], 0.5, 0.03);
    CHECK(below[1] / total[1] < 0.2);
}
