/*
 * test_core.c - error records, error lists, allocation failure injection,
 * string buffers, the Philox generator and SHA-256.
 */
#include "core.h"
#include "harness.h"

#include <stdlib.h>

TEST(error_format_names_file_line_column_and_path)
{
    core_error e;
    char buf[2048];
    core_error_clear(&e);
    core_error_set(&e, CORE_EINVAL, "expected a number, found \"abc\" (string)");
    core_error_locate(&e, "job.yaml", 12, 9, "psd.fractions[3].mass");
    CHECK_STR(core_error_format(&e, buf, sizeof buf),
              "job.yaml:12:9: psd.fractions[3].mass: expected a number, found \"abc\" (string)");
    core_error_locate(&e, NULL, 0, 0, NULL);
    CHECK_STR(core_error_format(&e, buf, sizeof buf), "expected a number, found \"abc\" (string)");
    CHECK_STR(core_strerror(CORE_EINVAL), "CORE_EINVAL");
}

TEST(errlist_keeps_every_error_up_to_its_limit)
{
    core_errlist l;
    core_error e;
    core_errlist_init(&l);
    l.limit = 3;
    core_error_clear(&e);
    for (int i = 0; i < 5; i++) {
        core_error_set(&e, CORE_EINVAL, "error %d", i);
        CHECK(core_errlist_push(&l, &e) == CORE_OK);
    }
    CHECK_EQ_INT(l.count, 3);
    CHECK_EQ_INT(l.dropped, 2);
    CHECK_STR(l.items[2].msg, "error 2");
    core_errlist_free(&l);
}

TEST(injected_allocation_failure_is_reported_not_fatal)
{
    core_buf b;
    core_buf_init(&b);
    core_mem_fail_after(0);
    CHECK(core_buf_puts(&b, "x") == CORE_ENOMEM);
    CHECK(b.failed);
    core_mem_fail_after(-1);
    core_buf_free(&b);
    core_mem_fail_after(1);
    void *p = core_malloc(10);
    CHECK(p != NULL);
    CHECK(core_malloc(10) == NULL);
    core_mem_fail_after(-1);
    core_free(p);
}

TEST(buf_printf_handles_long_strings)
{
    core_buf b;
    core_buf_init(&b);
    char big[1000];
    memset(big, 'a', sizeof big - 1);
    big[sizeof big - 1] = '\0';
    CHECK(core_buf_printf(&b, "<%s>%d", big, 42) == CORE_OK);
    CHECK_EQ_INT(b.len, 1003);
    CHECK(b.data[0] == '<' && b.data[1000] == '>' && strcmp(b.data + 1001, "42") == 0);
    char *s = core_buf_take(&b);
    CHECK(b.data == NULL);
    core_free(s);
}

/* Known-answer vectors of Philox4x32-10 from Random123's kat_vectors file. */
TEST(philox_matches_random123_known_answers)
{
    uint32_t out[4];
    uint32_t c0[4] = {0, 0, 0, 0}, k0[2] = {0, 0};
    core_philox4x32_10(c0, k0, out);
    CHECK(out[0] == 0x6627e8d5u && out[1] == 0xe169c58du && out[2] == 0xbc57ac4cu &&
          out[3] == 0x9b00dbd8u);
    uint32_t c1[4] = {0xffffffffu, 0xffffffffu, 0xffffffffu, 0xffffffffu};
    uint32_t k1[2] = {0xffffffffu, 0xffffffffu};
    core_philox4x32_10(c1, k1, out);
    CHECK(out[0] == 0x408f276du && out[1] == 0x41c83b0eu && out[2] == 0xa20bc7c6u &&
          out[3] == 0x6d5451fdu);
    uint32_t c2[4] = {0x243f6a88u, 0x85a308d3u, 0x13198a2eu, 0x03707344u};
    uint32_t k2[2] = {0xa4093822u, 0x299f31d0u};
    core_philox4x32_10(c2, k2, out);
    CHECK(out[0] == 0xd16cfe09u && out[1] == 0x94fdccebu && out[2] == 0x5001e420u &&
          out[3] == 0x24126ea1u);
}

TEST(rng_stream_is_a_pure_function_of_seed_stream_and_position)
{
    core_rng a, b;
    core_rng_init(&a, 42, 7);
    core_rng_init(&b, 42, 7);
    double first[10];
    for (int i = 0; i < 10; i++)
        first[i] = core_rng_uniform(&a);
    /* Interleaving draws from another stream does not change this one. */
    core_rng other;
    core_rng_init(&other, 42, 8);
    for (int i = 0; i < 10; i++) {
        (void)core_rng_uniform(&other);
        CHECK(core_rng_uniform(&b) == first[i]);
    }
    core_rng_init(&b, 42, 8);
    CHECK(core_rng_uniform(&b) != first[0]);
    core_rng_init(&b, 43, 7);
    CHECK(core_rng_uniform(&b) != first[0]);
}

TEST(rng_uniform_has_the_moments_of_u01)
{
    core_rng r;
    core_rng_init(&r, 1, 0);
    const int n = 200000;
    double s = 0, s2 = 0, lo = 1, hi = 0;
    for (int i = 0; i < n; i++) {
        double u = core_rng_uniform(&r);
        s += u;
        s2 += u * u;
        if (u < lo)
            lo = u;
        if (u > hi)
            hi = u;
    }
    double mean = s / n, var = s2 / n - mean * mean;
    /* 5 sigma bounds: sd(mean) = sqrt(1/12/n) = 6.5e-4. */
    CHECK_NEAR(mean, 0.5, 5 * 6.5e-4);
    CHECK_NEAR(var, 1.0 / 12.0, 2e-3);
    CHECK(lo >= 0.0 && hi < 1.0);
    uint64_t counts[7] = {0};
    for (int i = 0; i < 70000; i++)
        counts[core_rng_below(&r, 7)]++;
    for (int k = 0; k < 7; k++)
        CHECK_NEAR((double)counts[k], 10000.0, 500.0);
}

TEST(substreams_differ_for_different_labels)
{
    CHECK(core_rng_substream(1, 0) != core_rng_substream(1, 1));
    CHECK(core_rng_substream(1, 0) != core_rng_substream(2, 0));
    CHECK(core_rng_substream(5, 9) == core_rng_substream(5, 9));
}

/* FIPS 180-2 appendix B examples. */
TEST(sha256_matches_fips_examples)
{
    char hex[65];
    core_sha256_hex("abc", 3, hex);
    CHECK_STR(hex, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    core_sha256_hex("", 0, hex);
    CHECK_STR(hex, "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    const char *m = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
    core_sha256_hex(m, strlen(m), hex);
    CHECK_STR(hex, "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    char *a = malloc(1000000);
    memset(a, 'a', 1000000);
    core_sha256_ctx c;
    core_sha256_init(&c);
    for (int i = 0; i < 1000; i++)
        core_sha256_update(&c, a + i * 1000, 1000);
    uint8_t d[32];
    core_sha256_final(&c, d);
    free(a);
    CHECK(d[0] == 0xcd && d[1] == 0xc7 && d[31] == 0xd0);
}

TEST(edit_distance_counts_single_edits)
{
    CHECK_EQ_INT(core_edit_distance("mass", "mas"), 1);
    CHECK_EQ_INT(core_edit_distance("diameter", "diamter"), 1);
    CHECK_EQ_INT(core_edit_distance("kitten", "sitting"), 3);
    CHECK_EQ_INT(core_edit_distance("", "abc"), 3);
}

TEST(t_distribution_matches_the_printed_tables)
{
    /* two-sided 95 % (one-sided 0.975) and one-sided 95 % quantiles, e.g.
     * NIST/SEMATECH e-Handbook, Table of the t distribution */
    CHECK_NEAR(core_t_quantile(0.975, 1), 12.706, 5e-4);
    CHECK_NEAR(core_t_quantile(0.975, 4), 2.776, 5e-4);
    CHECK_NEAR(core_t_quantile(0.95, 4), 2.132, 5e-4);
    CHECK_NEAR(core_t_quantile(0.95, 9), 1.833, 5e-4);
    CHECK_NEAR(core_t_quantile(0.95, 1000), 1.646, 1e-3);
    CHECK_NEAR(core_t_cdf(0.0, 3), 0.5, 1e-15);
    CHECK_NEAR(core_t_cdf(2.132, 4) + core_t_cdf(-2.132, 4), 1.0, 1e-12);
    CHECK(isnan(core_t_quantile(1.5, 3)));
}
