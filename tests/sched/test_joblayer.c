/*
 * test_joblayer.c - what the job layer adds between the engine and the run:
 * the job-file hints of an engine error (issue 16, item 1).
 */
#include "harness.h"
#include "job_extra.h"

#include <stdio.h>

static core_error unstable_pair(double ratio, double limit)
{
    core_error e;
    core_error_clear(&e);
    core_error_set(&e, CORE_EFAIL,
                   "unstable: at step 4145 particles 125 and 12 (r = 0.002039, 0.004414 m) "
                   "overlap by %.4g m, %.3g of the smaller radius (limit %.3g), dt = "
                   "1.197e-05 s (safe limit 1.792e-05 s)",
                   ratio * 0.002039, ratio, limit);
    return e;
}

TEST(the_overlap_guard_names_the_knobs_and_the_youngs_modulus_that_passes)
{
    pack_pour_options o = PACK_POUR_OPTIONS_INIT;
    o.material.youngs = 5e6;
    o.overlap_limit = 0.4;
    o.deposition.method = "cloud";
    core_error e = unstable_pair(0.404, 0.4);
    CHECK_EQ_INT(jx_unstable_hint(&o, CORE_EFAIL, &e), CORE_EFAIL);
    /* the engine's own words stay first */
    CHECK(strncmp(e.msg, "unstable: at step 4145", 22) == 0);
    CHECK_CONTAINS(e.msg, "material.youngs_modulus >= ");
    CHECK_CONTAINS(e.msg, "dem.dt_fraction");
    CHECK_CONTAINS(e.msg, "dem.overlap_limit");
    CHECK_CONTAINS(e.msg, "deposition.method: pluviation or stream (now cloud;");
    /* the value: E (0.404 / 0.4)^(5/2) = 5.126e6, rounded up to 5.2e6; with a
     * 20 % margin E (0.404 / 0.32)^(5/2) = 8.96e6 -> 9e6 */
    double pass = 0;
    const char *p = strstr(e.msg, "material.youngs_modulus >= ");
    CHECK(p && sscanf(p, "material.youngs_modulus >= %lg", &pass) == 1);
    CHECK_NEAR(pass, 5.2e6, 1);
    CHECK(pass >= jx_youngs_for_overlap(5e6, 0.404, 0.4));
    CHECK_CONTAINS(e.msg, "9e+06 leaves a 20 % margin");
    /* at that E the overlap (~E^-2/5) is under the limit */
    CHECK(0.404 * pow(5e6 / pass, 0.4) < 0.4);
}

TEST(the_hint_follows_the_deposition_method)
{
    pack_pour_options o = PACK_POUR_OPTIONS_INIT;
    o.deposition.method = "pluviation";
    o.deposition.pluviation.drop_height = 0.05;
    core_error e = unstable_pair(0.45, 0.4);
    jx_unstable_hint(&o, CORE_EFAIL, &e);
    CHECK_CONTAINS(e.msg, "deposition.pluviation.drop_height (now 50 mm)");
    o.deposition.method = "stream";
    e = unstable_pair(0.45, 0.4);
    jx_unstable_hint(&o, CORE_EFAIL, &e);
    CHECK_CONTAINS(e.msg, "deposition.stream.velocity");
}

TEST(a_wall_overlap_names_the_knobs_without_a_value)
{
    pack_pour_options o = PACK_POUR_OPTIONS_INIT;
    core_error e;
    core_error_clear(&e);
    core_error_set(&e, CORE_EFAIL,
                   "unstable: at step 2624 particle 213 (r = 0.001666 m) overlaps a wall by more "
                   "than 0.02 of its radius, dt = 1.197e-05 s (safe limit 1.792e-05 s)");
    jx_unstable_hint(&o, CORE_EFAIL, &e);
    CHECK_CONTAINS(e.msg, "a stiffer material.youngs_modulus");
    CHECK_CONTAINS(e.msg, "dem.dt_fraction");
    CHECK(!strstr(e.msg, ">= "));
}

TEST(other_errors_are_left_as_they_are)
{
    pack_pour_options o = PACK_POUR_OPTIONS_INIT;
    core_error e;
    core_error_clear(&e);
    core_error_set(&e, CORE_EFAIL, "the bed did not settle within 30 s of simulated time");
    jx_unstable_hint(&o, CORE_EFAIL, &e);
    CHECK_STR(e.msg, "the bed did not settle within 30 s of simulated time");
    core_error_set(&e, CORE_EINVAL, "unstable: but not the engine's code");
    jx_unstable_hint(&o, CORE_EINVAL, &e);
    CHECK_STR(e.msg, "unstable: but not the engine's code");
    CHECK_EQ_INT(jx_unstable_hint(&o, CORE_OK, NULL), CORE_OK);
}

/* The run that found it (sft-psd2-full at 1/5 M): an overlap of 1.004 radii
 * prints as "1 of the smaller radius (limit 1)", and the hint asked for
 * "youngs_modulus >= 5e+07 (now 5e+07)", the modulus that had just failed. */
TEST(the_hint_never_asks_for_the_youngs_modulus_that_failed)
{
    pack_pour_options o = PACK_POUR_OPTIONS_INIT;
    o.material.youngs = 5e7;
    o.overlap_limit = 1.0;
    o.deposition.method = "stream";
    core_error e;
    core_error_clear(&e);
    core_error_set(&e, CORE_EFAIL,
                   "unstable: at step 22457 particles 2025 and 8 (r = 0.0005888, 0.009281 m) "
                   "overlap by 0.0005912 m, 1 of the smaller radius (limit 1), dt = 3.8e-06 s "
                   "(safe limit 5.974e-06 s)");
    jx_unstable_hint(&o, CORE_EFAIL, &e);
    double pass = 0;
    const char *p = strstr(e.msg, "material.youngs_modulus >= ");
    CHECK(p && sscanf(p, "material.youngs_modulus >= %lg", &pass) == 1);
    /* 5e7 (0.0005912 / 0.0005888)^(5/2) = 5.051e7, rounded up to 5.1e7 */
    CHECK_NEAR(pass, 5.1e7, 1);
    CHECK_CONTAINS(e.msg, "(now 5e+07;");
}
