/*
 * core.h - the public interface of suffsim's core module.
 *
 * Everything every other module needs and nothing more: return codes and the
 * error record (libgit2 style: functions return int, 0 on success, a negative
 * CORE_E* code on failure, and fill a caller-owned error record), a growable
 * list of errors for validators that report every problem they find, the
 * logger (the only way code below src/cli may say anything), checked memory
 * allocation with fault injection for tests, a counter-based random number
 * generator (Philox4x32-10 from Random123) keyed by run seed and stream, a
 * growable string buffer, and clocks.
 *
 * This module depends on nothing else in suffsim.
 */
#ifndef SUFFSIM_CORE_H
#define SUFFSIM_CORE_H

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <nettle/sha2.h>

/* ---- return codes ------------------------------------------------------ */

enum {
    CORE_OK = 0,
    CORE_ENOMEM = -1, /* an allocation failed */
    CORE_EINVAL = -2, /* invalid input: bad file, bad value, bad usage */
    CORE_EIO = -3,    /* an operating-system or library I/O call failed */
    CORE_ERANGE = -4, /* a value is outside what the computation supports */
    CORE_EFAIL = -5,  /* a computation failed (instability, no convergence) */
    CORE_EUNDEF = -6, /* a result is mathematically undefined (e.g. 0/0) */
    CORE_EINTR = -7,  /* interrupted by a signal or a stop request */
    CORE_EEXIST = -8  /* the thing already exists or is locked by another */
};

/* The name of a return code, e.g. "CORE_EINVAL" (PETSc/SUNDIALS style). */
const char *core_strerror(int code);

/* ---- the error record -------------------------------------------------- */

#define CORE_ERR_MSG 1024
#define CORE_ERR_FILE 512
#define CORE_ERR_PATH 256

/* What went wrong and where.  file/line/column locate the offending input
 * (line and column are 1-based; 0 means unknown), path is the key path inside
 * a structured document ("psd.fractions[3].mass"), empty when not applicable. */
typedef struct core_error {
    int code;                 /* a CORE_E* code, CORE_OK when clear */
    char msg[CORE_ERR_MSG];   /* what was expected and what was found */
    char file[CORE_ERR_FILE]; /* the input file, "" when none */
    int line;                 /* 1-based line, 0 unknown */
    int column;               /* 1-based column, 0 unknown */
    char path[CORE_ERR_PATH]; /* key path, "" when none */
} core_error;

void core_error_clear(core_error *err);
/* Set code and message; keeps file/line/column/path as they are.  Returns code
 * so that `return core_error_set(err, CORE_EINVAL, "...")` reads naturally.
 * err may be NULL (the error is then only returned). */
int core_error_set(core_error *err, int code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
int core_error_setv(core_error *err, int code, const char *fmt, va_list ap);
/* Set the location fields. */
void core_error_locate(core_error *err, const char *file, int line, int column, const char *path);
/* Format as "file:line:column: path: message" (parts that are unknown are
 * left out) into buf; returns buf. */
char *core_error_format(const core_error *err, char *buf, size_t size);

/* A growable list of errors, for validators that report every problem. */
typedef struct core_errlist {
    core_error *items;
    size_t count;
    size_t cap;
    size_t limit;   /* stop recording after this many (0 = 100) */
    size_t dropped; /* errors not recorded because of the limit */
} core_errlist;

void core_errlist_init(core_errlist *list);
void core_errlist_free(core_errlist *list);
/* Append a copy of err; returns CORE_OK or CORE_ENOMEM. */
int core_errlist_push(core_errlist *list, const core_error *err);
/* Record an error made from code, fmt and ap, located at file:line:column
 * and path (NULL or 0 where unknown); a NULL list records nothing. */
void core_errlist_pushv(core_errlist *list, int code, const char *file, int line, int column,
                        const char *path, const char *fmt, va_list ap);

/* ---- logging ----------------------------------------------------------- */

typedef enum core_log_level {
    CORE_LOG_DEBUG = 0,
    CORE_LOG_INFO = 1,
    CORE_LOG_WARN = 2,
    CORE_LOG_ERROR = 3
} core_log_level;

typedef void (*core_log_sink)(core_log_level level, const char *msg, void *ctx);

/* Install the sink (NULL restores the default: stderr) and the threshold. */
void core_log_set_sink(core_log_sink sink, void *ctx);
void core_log_set_level(core_log_level level);
core_log_level core_log_get_level(void);
void core_log(core_log_level level, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* ---- memory ------------------------------------------------------------ */

/* malloc/calloc/realloc that return NULL on failure (never abort) and can be
 * made to fail on purpose: after core_mem_fail_after(n) the (n+1)-th
 * allocation from now fails, and all after it (n < 0 switches this off).
 * Used by the tests to check every allocation failure path. */
void *core_malloc(size_t size);
void *core_calloc(size_t count, size_t size);
void *core_realloc(void *ptr, size_t size);
void core_free(void *ptr);
char *core_strdup(const char *s);
char *core_strndup(const char *s, size_t n);
void core_mem_fail_after(long n);

/* Grow *items (element size elem) so that it holds at least need elements;
 * *cap is updated.  Returns CORE_OK or CORE_ENOMEM (then *items is intact). */
int core_grow(void **items, size_t *cap, size_t need, size_t elem);

/* ---- string buffer ----------------------------------------------------- */

typedef struct core_buf {
    char *data; /* always NUL-terminated when non-NULL */
    size_t len;
    size_t cap;
    int failed; /* set once an append failed for lack of memory */
} core_buf;

void core_buf_init(core_buf *b);
void core_buf_free(core_buf *b);
void core_buf_reset(core_buf *b);
int core_buf_append(core_buf *b, const char *s, size_t n);
int core_buf_puts(core_buf *b, const char *s);
/* n bytes of binary data (nothing, and src may be NULL, when n is 0). */
int core_buf_write(core_buf *b, const void *src, size_t n);
int core_buf_printf(core_buf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* s as XML or HTML text or attribute value: < > & " escaped, and the control
 * characters XML 1.0 forbids (below 0x20 but tab, newline and carriage
 * return) left out.  The SVG charts and the HTML report both write with it. */
int core_buf_puts_xml(core_buf *b, const char *s);
/* Take ownership of the string (the buffer is left empty). */
char *core_buf_take(core_buf *b);

/* ---- random numbers ---------------------------------------------------- */

/* A Philox4x32-10 stream.  The key is the run seed (64 bits); the counter's
 * upper 64 bits are the stream id and its lower 64 bits the position in the
 * stream.  So the n-th number of stream s of seed k is a pure function of
 * (k, s, n): it depends neither on the thread nor on the order of calls in
 * other streams. */
typedef struct core_rng {
    uint64_t seed;
    uint64_t stream;
    uint64_t counter;  /* next block */
    uint32_t block[4]; /* current output block */
    int used;          /* words of block consumed, 4 = empty */
} core_rng;

void core_rng_init(core_rng *rng, uint64_t seed, uint64_t stream);
/* One Philox4x32-10 block for a counter (4 words) and key (2 words). */
void core_philox4x32_10(const uint32_t ctr[4], const uint32_t key[2], uint32_t out[4]);
uint32_t core_rng_u32(core_rng *rng);
uint64_t core_rng_u64(core_rng *rng);
/* Uniform in [0, 1), 53 random bits. */
double core_rng_uniform(core_rng *rng);
/* Uniform in [lo, hi). */
double core_rng_range(core_rng *rng, double lo, double hi);
/* Uniform integer in [0, n), unbiased (n > 0). */
uint64_t core_rng_below(core_rng *rng, uint64_t n);
/* Standard normal (Box-Muller, both values used in turn is not kept: one
 * value per call, so the position in the stream is deterministic). */
double core_rng_normal(core_rng *rng);
/* Derive a child stream id from a parent stream and a label (e.g. a
 * fraction index): a 64-bit mix, so distinct labels give distinct streams. */
uint64_t core_rng_substream(uint64_t stream, uint64_t label);

/* ---- hashing ----------------------------------------------------------- */

/* SHA-256 of a byte string (FIPS 180-4); hex must hold 65 chars. */
void core_sha256(const void *data, size_t len, uint8_t out[32]);
void core_sha256_hex(const void *data, size_t len, char hex[65]);

/* Streaming: Nettle's context (sha256.c is the only file that calls Nettle). */
typedef struct core_sha256_ctx {
    struct sha256_ctx ctx;
} core_sha256_ctx;
void core_sha256_init(core_sha256_ctx *c);
void core_sha256_update(core_sha256_ctx *c, const void *data, size_t len);
void core_sha256_final(core_sha256_ctx *c, uint8_t out[32]);

/* ---- time -------------------------------------------------------------- */

double core_time_wall(void);  /* seconds, monotonic clock */
double core_time_cpu(void);   /* seconds of CPU used by this process */
double core_time_epoch(void); /* seconds since 1970 (real-time clock) */
/* ISO 8601 UTC ("2026-12-13T19:20:42Z") into buf (>= 21 bytes). */
char *core_time_iso(double epoch, char *buf, size_t size);

/* ---- small numeric helpers ---------------------------------------------- */

/* Student's t distribution with df degrees of freedom (stats.c): the CDF
 * P(T <= t) and the quantile t_p (P(T <= t_p) = p), e.g. the one-sided 95 %
 * bound of a mean of n values is mean + t_0.95(n - 1) sd / sqrt(n). */
double core_t_cdf(double t, double df);
double core_t_quantile(double p, double df);

/* Levenshtein edit distance between two short strings (for "did you mean"). */
int core_edit_distance(const char *a, const char *b);

/* Create the directory path and its parents (is_file: those of the file
 * path); an existing one is fine.  CORE_EIO with the directory named. */
int core_mkdirs(const char *path, int is_file, core_error *err);

#endif /* SUFFSIM_CORE_H */
