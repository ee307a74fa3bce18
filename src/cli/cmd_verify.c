/*
 * cmd_verify.c - `suffsim verify [--json] [--full] [GROUP...]`: the DEM
 * engine's verification suite (normal impacts of both contact laws and
 * oblique impacts against theory, energy conservation, the weight of a
 * settled column, the packing fraction of a pour, the extremes), so that a
 * user can check a build on their own machine.  Prints per check the
 * measured value, the theoretical value and the relative error; exit 1 if
 * any check fails.
 */
#include "cli.h"
#include "dem.h"
#include "io.h"
#include "suffsim_version.h"

#include <string.h>

static void help(FILE *out)
{
    fprintf(out, "usage: suffsim verify [--json] [--full] [GROUP...]\n\n"
                 "Run the DEM verification suite and compare with theory.  Groups:\n"
                 "  impact    normal impact sphere-sphere and sphere-wall: Hertz contact duration\n"
                 "            and restitution for e = 0.1, 0.3, 0.5, 0.9 (1 %%)\n"
                 "  hooke     the same impacts with the linear spring-dashpot (dem.contact_law:\n"
                 "            hooke): closed-form duration and restitution, also at 2 m/s (1 %%)\n"
                 "  oblique   oblique impacts of Chung & Ooi (2011) in gross sliding: rebound\n"
                 "            angle and spin (2 %%)\n"
                 "  energy    e = 1, no friction: total energy over 1e5 steps (1e-4)\n"
                 "  column    a settled column in a cylinder: floor force = weight (0.1 %%)\n"
                 "  pour      monodisperse pour: core solid fraction (poured range / RCP)\n"
                 "  extremes  size ratio 100:1, E 1e5..7e10 Pa, dt 0.5/0.9/1.5 x limit\n\n"
                 "  --json    one JSON object (format suffsim.verify/1)\n"
                 "  --full    the longer variants (more particles)\n\n"
                 "Exit status: 0 all checks pass, 1 a check failed, 2 bad usage.\n");
}

typedef struct verify_out {
    int json;
    io_json *j;
} verify_out;

static int sink(void *ctx, const dem_verify_result *r)
{
    verify_out *o = ctx;
    if (!o->json) {
        printf("%-44s %-4s measured %-12.6g theory %-12.6g rel.err %-10.3g tol %-8.3g %s\n",
               r->name, r->pass ? "pass" : "FAIL", r->measured, r->theory, r->rel_err, r->tolerance,
               r->note);
        fflush(stdout);
        return 0;
    }
    io_json *j = o->j;
    io_json_begin_object(j);
    io_json_put_string(j, "name", r->name);
    io_json_put_string(j, "quantity", r->quantity);
    io_json_put_number(j, "measured", r->measured);
    io_json_put_number(j, "theory", r->theory);
    io_json_put_number(j, "rel_err", r->rel_err);
    io_json_put_number(j, "tolerance", r->tolerance);
    io_json_put_bool(j, "pass", r->pass);
    io_json_put_string(j, "note", r->note);
    io_json_end_object(j);
    return 0;
}

static int run(int argc, char **argv)
{
    int json = 0, full = 0, ngroups = 0;
    const char *groups[16];
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--json") == 0)
            json = 1;
        else if (strcmp(argv[i], "--full") == 0)
            full = 1;
        else if (argv[i][0] == '-')
            return cli_usage_error("verify", "unknown option '%s'", argv[i]);
        else if (ngroups < 16) {
            int known = 0;
            char names[256];
            size_t len = 0;
            names[0] = '\0';
            for (const char *const *g = dem_verify_groups(); *g; g++) {
                known |= strcmp(*g, argv[i]) == 0;
                if (len < sizeof names)
                    len += (size_t)snprintf(names + len, sizeof names - len, "%s%s",
                                            len ? ", " : "", *g);
            }
            if (!known)
                return cli_usage_error("verify", "unknown group '%s' (known: %s)", argv[i], names);
            groups[ngroups++] = argv[i];
        }
    }
    if (ngroups == 0)
        for (const char *const *g = dem_verify_groups(); *g && ngroups < 16; g++)
            groups[ngroups++] = *g;
    core_buf b;
    io_json j;
    verify_out o = {json, &j};
    core_buf_init(&b);
    if (json) {
        io_json_init(&j, &b, 1);
        io_json_begin_object(&j);
        io_json_put_string(&j, "format", "suffsim.verify/1");
        io_json_put_string(&j, "suffsim_version", SUFFSIM_VERSION);
        io_json_put_bool(&j, "full", full);
        io_json_key(&j, "results");
        io_json_begin_array(&j);
    }
    int failed_total = 0, rc = CORE_OK;
    core_error err;
    core_error_clear(&err);
    double t0 = core_time_wall();
    for (int g = 0; g < ngroups && !rc; g++) {
        int failed = 0;
        rc = dem_verify_run(groups[g], full, sink, &o, &failed, &err);
        failed_total += failed;
    }
    if (json) {
        io_json_end_array(&j);
        io_json_put_int(&j, "failed", failed_total);
        io_json_put_string(&j, "error", rc ? err.msg : NULL);
        io_json_put_number(&j, "wall_seconds", core_time_wall() - t0);
        io_json_end_object(&j);
        core_buf_puts(&b, "\n");
        fputs(b.data, stdout);
    } else {
        printf("%d check(s) failed; %.1f s\n", failed_total, core_time_wall() - t0);
    }
    core_buf_free(&b);
    if (rc) {
        cli_print_error(&err);
        return CLI_EXIT_FAIL;
    }
    return failed_total ? CLI_EXIT_FAIL : CLI_EXIT_OK;
}

const cli_command cli_cmd_verify = {"verify", "run the DEM verification suite against theory", run,
                                    help};
