/*
 * sha256.c - SHA-256 (FIPS 180-4), for run ids, job hashes and archive
 * manifests: Nettle's (nettle-dev), behind core's names so that no other
 * module includes Nettle.  Checked in tests against the FIPS example vectors
 * and sha256sum.
 */
#include "core.h"

#include <stdio.h>

void core_sha256_init(core_sha256_ctx *c)
{
    sha256_init(&c->ctx);
}

void core_sha256_update(core_sha256_ctx *c, const void *data, size_t len)
{
    if (len)
        sha256_update(&c->ctx, len, data);
}

void core_sha256_final(core_sha256_ctx *c, uint8_t out[32])
{
    sha256_digest(&c->ctx, SHA256_DIGEST_SIZE, out);
}

void core_sha256(const void *data, size_t len, uint8_t out[32])
{
    core_sha256_ctx c;
    core_sha256_init(&c);
    core_sha256_update(&c, data, len);
    core_sha256_final(&c, out);
}

void core_sha256_hex(const void *data, size_t len, char hex[65])
{
    uint8_t d[32];
    core_sha256(data, len, d);
    for (int i = 0; i < 32; i++)
        snprintf(hex + 2 * (size_t)i, 3, "%02x", d[i]);
}
