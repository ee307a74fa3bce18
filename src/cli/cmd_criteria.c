/*
 * cmd_criteria.c - `suffsim criteria FILE [--json]`: the internal-stability
 * assessment of a soil: characteristic diameters, the packing-model
 * criterion of the thesis (section 6.3) as a table like Tables 6.1/6.2/6.5,
 * the classic geometric criteria (the columns of Table 1.1), and, when the
 * job gives SFT heights, the experimental homogeneity coefficient (eq. 5.6).
 *
 * The --json object is documented in docs/criteria-json.md; its layout is
 * versioned by its "format" member and only ever extended.
 */
#include "cli.h"
#include "io.h"
#include "psd.h"
#include "suffsim_version.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void help(FILE *out)
{
    fprintf(out,
            "usage: suffsim criteria FILE [--json] [--separation MM] [--washout-limit PCT]\n\n"
            "Assess the internal stability (suffusion) of a soil.  FILE is a soil file\n"
            "(jobs/soils/*.yaml) or a job file with a psd block.\n\n"
            "  --json           print one JSON object (docs/criteria-json.md) instead of tables\n"
            "  --separation MM  the separation point D_s (mm) if known; only fractions finer\n"
            "                   than D_s are then called mobile\n"
            "  --washout-limit PCT\n"
            "                   packing model: unstable only when the suffusive fractions are\n"
            "                   more than PCT %% of the mass, marginal when they are less\n"
            "                   (thesis 6.3: \"more than 3 %%\"); 0: unstable whenever a\n"
            "                   fraction is suffusive.  Default: the job's\n"
            "                   criteria.packing_model.washout_limit, else 3\n\n"
            "Criteria: the packing model (Salehi Sadaghiani 2016, sec. 6.3), Kenney & Lau\n"
            "(1985/86), Kezdi (1979), Sherard (1979), Burenkova (1993), Wan & Fell (2008),\n"
            "Istomina (1957).\n");
}

typedef struct assessment {
    psd p;
    io_psd_extra extra;
    psd_assessment r;
    int srt_at, asl_at; /* the SFT steps read, 0 = the heights were given */
    double counts[PSD_MAX_FRACTIONS];
} assessment;

static const double kPercents[] = {10, 15, 20, 30, 50, 60, 85, 90};

/* separation, washout: from the command line, < 0 = not given. */
static int assess(const char *file, double separation, double washout, assessment *a,
                  core_errlist *errs)
{
    io_doc *doc = NULL;
    io_doc_kind kind;
    memset(a, 0, sizeof *a);
    int rc = io_load_document(file, &doc, &kind, errs);
    if (rc)
        return rc;
    io_node *root = io_doc_root(doc);
    rc = io_doc_psd_read(doc, kind, "nothing to assess", &a->p, &a->extra, errs);
    if (rc)
        goto out;
    psd_assess_options opt;
    if ((rc = io_assess_options_read(doc, kind == IO_DOC_JOB ? root : NULL, &a->p, &opt, errs)))
        goto out;
    opt.pm.separation_mm = separation > 0 ? separation : a->extra.separation_mm;
    if (washout >= 0)
        opt.pm.washout_limit = washout;
    a->srt_at = opt.has_ch_exp ? opt.ch.srt_at : 0;
    a->asl_at = opt.has_ch_exp ? opt.ch.asl_at : 0;
    core_error e;
    core_error_clear(&e);
    if ((rc = psd_assess(&a->p, &opt, &a->r, &e))) {
        core_errlist_push(errs, &e);
        goto out;
    }
    if (a->extra.total_mass_kg > 0)
        psd_expected_counts(&a->p, a->extra.total_mass_kg, a->counts);
out:
    io_doc_free(doc);
    return rc;
}

static void list_flags(FILE *out, const psd *p, const int *flags)
{
    int any = 0;
    for (size_t i = 0; i < p->n; i++)
        if (flags[i]) {
            fprintf(out, "%s%s", any ? ", " : "", p->f[i].name);
            any = 1;
        }
    if (!any)
        fprintf(out, "none");
}

static void print_text(FILE *out, const char *file, const assessment *a)
{
    const psd *p = &a->p;
    const psd_pm_result *r = &a->r.pm;
    fprintf(out, "soil: %s (%s), %zu fractions, D_max %g mm, D_min %g mm, density %g kg/m3\n",
            p->name[0] ? p->name : "(unnamed)",
            a->extra.source_file[0] ? a->extra.source_file : file, p->n, psd_dmax(p), psd_dmin(p),
            p->density);
    if (p->cut_rule != PSD_CUT_NONE)
        fprintf(out, "truncated below %g mm (%s): %zu fraction(s), %.4g %% of the mass %s\n",
                p->cut_mm, psd_cut_rule_name(p->cut_rule), p->cut_count, p->cut_mass,
                p->cut_rule == PSD_CUT_LUMP ? "moved to the finest kept fraction" : "dropped");
    for (size_t i = 0; i < sizeof kPercents / sizeof *kPercents; i++)
        fprintf(out, "%sD%g %.4g", i ? "  " : "", kPercents[i], psd_dx(p, kPercents[i]));
    fprintf(out, " mm\nC_U = D60/D10 = %.4g   C_C = D30^2/(D10 D60) = %.4g\n\n", psd_cu(p),
            psd_cc(p));

    fprintf(out, "Packing-model criterion (thesis 6.3): W = %g x D_F1 = %g mm, R_A = %g D_Fi W\n",
            a->r.pm_opt.rev_width_dmax, r->width, a->r.pm_opt.rows);
    fprintf(out, "  %-5s %8s %8s %10s %8s %8s %8s  %s\n", "Fi", "D_Fi", "3xD_Fi", "R_A", "f(R_A)",
            "PDF", "dR_A", a->extra.total_mass_kg > 0 ? "expected particles" : "");
    fprintf(out, "  %-5s %8s %8s %10s %8s %8s %8s\n", "[-]", "[mm]", "[mm]", "[mm2]", "[%]", "[%]",
            "[%]");
    for (size_t i = 0; i < p->n; i++) {
        fprintf(out, "  %-5s %8.4g %8.4g %10.6g %8.2f %8.2f %+8.2f", p->f[i].name, p->f[i].d_rep,
                r->three_d[i], r->ra[i], r->f_ra[i], r->pdf[i], r->dra[i]);
        if (a->extra.total_mass_kg > 0)
            fprintf(out, "  %.0f", a->counts[i]);
        fprintf(out, "%s%s\n", r->suffusive[i] ? "  suffusive" : "",
                r->mobile[i] ? "  mobile" : "");
    }
    double sf = 0, sp = 0, sd = 0;
    for (size_t i = 0; i < p->n; i++) {
        sf += r->f_ra[i];
        sp += r->pdf[i];
        sd += r->dra[i];
    }
    if (fabs(sd) < 5e-9)
        sd = 0.0;
    fprintf(out, "  %-5s %8s %8s %10.6g %8.2f %8.2f %+8.2f\n", "sum", "", "", r->sum_ra, sf, sp,
            sd);
    fprintf(out, "positive areas:");
    for (size_t k = 0; k < r->nareas; k++) {
        size_t f0 = r->area_first[k], f1 = r->area_last[k];
        if (f0 == f1)
            fprintf(out, "%s %s", k ? " |" : "", p->f[f0].name);
        else
            fprintf(out, "%s %s..%s", k ? " |" : "", p->f[f0].name, p->f[f1].name);
    }
    fprintf(out, "%s\n", r->nareas ? "" : " none");
    for (size_t k = 0; k + 1 < r->nareas; k++) {
        /* each area against the nearest coarser one that is held */
        const psd_fraction *c = &p->f[r->area_last[r->filter_area[k]]];
        const psd_fraction *f = &p->f[r->area_first[k + 1]];
        fprintf(out, "  D_%s / D_%s = %g / %g = %.2f %s %.2f: %s\n", c->name, f->name, c->d_rep,
                f->d_rep, r->ratio[k], r->ratio_ok[k] ? "<=" : ">", r->filter_ratio,
                r->ratio_ok[k] ? "filter stable" : "not filter stable");
    }
    fprintf(out, "verdict: %s; suffusive: ", psd_verdict_name(r->verdict));
    list_flags(out, p, r->suffusive);
    fprintf(out, " (%.4g %% of the mass", r->suffusive_mass);
    if (r->washout_limit > 0)
        fprintf(out, "; unstable above %g %%", r->washout_limit);
    fprintf(out, "); mobile: ");
    list_flags(out, p, r->mobile);
    if (r->separation_mm > 0)
        fprintf(out, " (finer than D_s = %g mm)", r->separation_mm);
    fprintf(out, "\n\nGeometric criteria (the columns of thesis Table 1.1)\n");
    fprintf(out, "  %-16s %-3s %s\n", "criterion", "", "numbers behind the verdict");
    fprintf(
        out,
        "  %-16s %-3s min H/F = %.3g at F = %.3g %% (D = %.3g mm), F <= %g %%; S >= 1.3, U < 1.0\n",
        "Kenney & Lau", psd_verdict_letter(a->r.kl.verdict), a->r.kl.min_hf, a->r.kl.at_f,
        a->r.kl.at_d, a->r.kl.f_max);
    fprintf(out, "  %-16s %-3s max D15c/D85f = %.3g at split %.3g mm (%.3g %% passing); S <= 4\n",
            "Kezdi", psd_verdict_letter(a->r.kz.verdict), a->r.kz.max_ratio, a->r.kz.at_d,
            a->r.kz.at_p);
    fprintf(out, "  %-16s %-3s D15c/D85f = %.3g split at %g mm (%.3g %% passing); S <= 4, U > 5\n",
            "Sherard", psd_verdict_letter(a->r.sh.verdict), a->r.sh.ratio, a->r.sh.split_mm,
            a->r.sh.passing);
    fprintf(out, "  %-16s %-3s h' = D90/D60 = %.3g, h'' = D90/D15 = %.3g; S for %.3g < h' < %.3g\n",
            "Burenkova", psd_verdict_letter(a->r.bu.verdict), a->r.bu.h1, a->r.bu.h2, a->r.bu.lower,
            a->r.bu.upper);
    fprintf(out, "  %-16s %-3s P(unstable) = %.3g (Z = %.3g); S <= 0.25, U >= 0.75\n", "Wan & Fell",
            psd_verdict_letter(a->r.wf.verdict), a->r.wf.probability, a->r.wf.z);
    fprintf(out, "  %-16s %-3s C_U = %.3g; S <= 10, U > 20\n", "Istomina",
            psd_verdict_letter(a->r.is.verdict), a->r.is.cu);
    fprintf(out, "  %-16s %-3s (above)\n", "packing model", psd_verdict_letter(r->verdict));
    if (a->r.has_ch_exp) {
        fprintf(out, "\nExperimental homogeneity coefficient (eq. 5.6): ");
        if (a->r.ch_rc)
            fprintf(out, "undefined: %s\n", a->r.ch_msg);
        else
            fprintf(out, "C_H,Exp = %.1f %%\n", 100.0 * a->r.ch_exp);
        fprintf(out, "  h_max,ASL = %g cm%s, h_max,SRT = %g cm%s, h_field = %.4g cm\n",
                a->r.h_max_asl, a->asl_at ? " (ASL step read)" : "", a->r.h_max_srt,
                a->srt_at ? " (SRT step read)" : "", a->r.h_field);
    }
}

static void json_names(io_json *j, const psd *p, const int *flags)
{
    io_json_begin_array(j);
    for (size_t i = 0; i < p->n; i++)
        if (flags[i])
            io_json_string(j, p->f[i].name);
    io_json_end_array(j);
}

static void json_verdict(io_json *j, psd_verdict v)
{
    io_json_put_string(j, "verdict", psd_verdict_name(v));
}

/* One criterion of the "criteria" object: "name": {"verdict": ..., then its
 * numbers in order}. */
typedef struct json_num {
    const char *key;
    double v;
} json_num;

static void json_criterion(io_json *j, const char *name, psd_verdict v, const json_num *nums,
                           size_t n)
{
    io_json_key(j, name);
    io_json_begin_object(j);
    json_verdict(j, v);
    for (size_t i = 0; i < n; i++)
        io_json_put_number(j, nums[i].key, nums[i].v);
    io_json_end_object(j);
}
#define JSON_CRITERION(j, name, v, nums)                                                           \
    json_criterion(j, name, v, nums, sizeof(nums) / sizeof *(nums))

static void print_json(FILE *out, const char *file, const assessment *a)
{
    core_buf b;
    io_json j;
    const psd *p = &a->p;
    const psd_pm_result *r = &a->r.pm;
    core_buf_init(&b);
    io_json_init(&j, &b, 1);
    io_json_begin_object(&j);
    io_json_put_string(&j, "format", "suffsim.criteria/1");
    io_json_put_string(&j, "suffsim_version", SUFFSIM_VERSION);
    io_json_put_string(&j, "file", file);
    io_json_put_string(&j, "soil_file", a->extra.source_file[0] ? a->extra.source_file : file);

    io_json_key(&j, "psd");
    io_json_begin_object(&j);
    io_json_put_string(&j, "name", p->name);
    io_json_put_number(&j, "density_kg_m3", p->density);
    io_json_put_number(&j, "d_max_mm", psd_dmax(p));
    io_json_put_number(&j, "d_min_mm", psd_dmin(p));
    io_json_key(&j, "truncation");
    if (p->cut_rule == PSD_CUT_NONE) {
        io_json_null(&j);
    } else {
        io_json_begin_object(&j);
        io_json_put_number(&j, "below_mm", p->cut_mm);
        io_json_put_string(&j, "rule", psd_cut_rule_name(p->cut_rule));
        io_json_put_int(&j, "fractions_removed", (long long)p->cut_count);
        io_json_put_number(&j, "mass_percent", p->cut_mass);
        io_json_end_object(&j);
    }
    io_json_put_number_or_null(&j, "total_mass_kg", a->extra.total_mass_kg > 0,
                               a->extra.total_mass_kg);
    io_json_key(&j, "fractions");
    io_json_begin_array(&j);
    for (size_t i = 0; i < p->n; i++) {
        io_json_begin_object(&j);
        io_json_put_string(&j, "name", p->f[i].name);
        io_json_put_number(&j, "d_min_mm", p->f[i].d_min);
        io_json_put_number(&j, "d_max_mm", p->f[i].d_max);
        io_json_put_number(&j, "d_rep_mm", p->f[i].d_rep);
        io_json_put_number(&j, "mass_percent", p->f[i].mass);
        io_json_put_number_or_null(&j, "expected_count", a->extra.total_mass_kg > 0, a->counts[i]);
        io_json_end_object(&j);
    }
    io_json_end_array(&j);
    io_json_key(&j, "characteristic_diameters_mm");
    io_json_begin_object(&j);
    for (size_t i = 0; i < sizeof kPercents / sizeof *kPercents; i++) {
        char k[8];
        snprintf(k, sizeof k, "D%g", kPercents[i]);
        io_json_put_number(&j, k, psd_dx(p, kPercents[i]));
    }
    io_json_end_object(&j);
    io_json_put_number(&j, "cu", psd_cu(p));
    io_json_put_number(&j, "cc", psd_cc(p));
    io_json_end_object(&j);

    io_json_key(&j, "packing_model");
    io_json_begin_object(&j);
    io_json_put_number(&j, "rev_width_mm", r->width);
    io_json_put_number(&j, "rows", a->r.pm_opt.rows);
    io_json_put_number(&j, "filter_ratio", r->filter_ratio);
    io_json_put_number(&j, "sum_ra_mm2", r->sum_ra);
    io_json_key(&j, "fractions");
    io_json_begin_array(&j);
    for (size_t i = 0; i < p->n; i++) {
        io_json_begin_object(&j);
        io_json_put_string(&j, "name", p->f[i].name);
        io_json_put_number(&j, "d_rep_mm", p->f[i].d_rep);
        io_json_put_number(&j, "three_d_mm", r->three_d[i]);
        io_json_put_number(&j, "ra_mm2", r->ra[i]);
        io_json_put_number(&j, "f_ra_percent", r->f_ra[i]);
        io_json_put_number(&j, "pdf_percent", r->pdf[i]);
        io_json_put_number(&j, "delta_ra_percent", r->dra[i]);
        io_json_put_bool(&j, "suffusive", r->suffusive[i]);
        io_json_put_bool(&j, "mobile", r->mobile[i]);
        io_json_end_object(&j);
    }
    io_json_end_array(&j);
    io_json_key(&j, "positive_areas");
    io_json_begin_array(&j);
    for (size_t k = 0; k < r->nareas; k++) {
        io_json_begin_object(&j);
        io_json_put_string(&j, "first", p->f[r->area_first[k]].name);
        io_json_put_string(&j, "last", p->f[r->area_last[k]].name);
        io_json_end_object(&j);
    }
    io_json_end_array(&j);
    io_json_key(&j, "area_ratios");
    io_json_begin_array(&j);
    for (size_t k = 0; k + 1 < r->nareas; k++) {
        io_json_begin_object(&j);
        io_json_put_string(&j, "coarse", p->f[r->area_last[r->filter_area[k]]].name);
        io_json_put_string(&j, "fine", p->f[r->area_first[k + 1]].name);
        io_json_put_number(&j, "ratio", r->ratio[k]);
        io_json_put_bool(&j, "filter_stable", r->ratio_ok[k]);
        io_json_end_object(&j);
    }
    io_json_end_array(&j);
    json_verdict(&j, r->verdict);
    io_json_key(&j, "suffusive");
    json_names(&j, p, r->suffusive);
    io_json_put_number(&j, "suffusive_mass_percent", r->suffusive_mass);
    io_json_put_number(&j, "washout_limit_percent", r->washout_limit);
    io_json_key(&j, "mobile");
    json_names(&j, p, r->mobile);
    io_json_put_number_or_null(&j, "separation_mm", r->separation_mm > 0, r->separation_mm);
    io_json_end_object(&j);

    io_json_key(&j, "criteria");
    io_json_begin_object(&j);
    const json_num kl[] = {{"min_h_over_f", a->r.kl.min_hf},
                           {"at_passing_percent", a->r.kl.at_f},
                           {"at_d_mm", a->r.kl.at_d},
                           {"f_max_percent", a->r.kl.f_max}};
    JSON_CRITERION(&j, "kenney_lau", a->r.kl.verdict, kl);
    const json_num kz[] = {{"max_d15c_over_d85f", a->r.kz.max_ratio},
                           {"at_d_mm", a->r.kz.at_d},
                           {"at_passing_percent", a->r.kz.at_p}};
    JSON_CRITERION(&j, "kezdi", a->r.kz.verdict, kz);
    const json_num sh[] = {{"split_mm", a->r.sh.split_mm},
                           {"passing_percent", a->r.sh.passing},
                           {"d15c_over_d85f", a->r.sh.ratio}};
    JSON_CRITERION(&j, "sherard", a->r.sh.verdict, sh);
    const json_num bu[] = {{"d90_over_d60", a->r.bu.h1},
                           {"d90_over_d15", a->r.bu.h2},
                           {"lower", a->r.bu.lower},
                           {"upper", a->r.bu.upper}};
    JSON_CRITERION(&j, "burenkova", a->r.bu.verdict, bu);
    const json_num wf[] = {{"probability", a->r.wf.probability}, {"z", a->r.wf.z}};
    JSON_CRITERION(&j, "wan_fell", a->r.wf.verdict, wf);
    const json_num is[] = {{"cu", a->r.is.cu}};
    JSON_CRITERION(&j, "istomina", a->r.is.verdict, is);
    io_json_end_object(&j);

    /* Table 1.1's letters, in its column order */
    io_json_key(&j, "table_1_1");
    io_json_begin_object(&j);
    const char *columns[7] = {"sherard",  "kenney_lau", "kezdi",        "burenkova",
                              "wan_fell", "istomina",   "packing_model"};
    const psd_verdict letters[7] = {a->r.sh.verdict, a->r.kl.verdict, a->r.kz.verdict,
                                    a->r.bu.verdict, a->r.wf.verdict, a->r.is.verdict,
                                    r->verdict};
    for (int k = 0; k < 7; k++)
        io_json_put_string(&j, columns[k], psd_verdict_letter(letters[k]));
    io_json_end_object(&j);

    io_json_key(&j, "experimental_homogeneity");
    if (!a->r.has_ch_exp) {
        io_json_null(&j);
    } else {
        io_json_begin_object(&j);
        io_json_put_number(&j, "h_max_asl", a->r.h_max_asl);
        io_json_put_number(&j, "h_max_srt", a->r.h_max_srt);
        io_json_put_number(&j, "h_field", a->r.h_field);
        io_json_put_number_or_null(&j, "ch_exp_percent", !a->r.ch_rc, 100.0 * a->r.ch_exp);
        io_json_put_string(&j, "undefined_reason", a->r.ch_rc ? a->r.ch_msg : NULL);
        io_json_end_object(&j);
    }
    io_json_end_object(&j);
    core_buf_puts(&b, "\n");
    fputs(b.data, out);
    core_buf_free(&b);
}

static int run(int argc, char **argv)
{
    const char *file = NULL;
    int json = 0;
    double separation = 0.0, washout = -1.0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--json") == 0) {
            json = 1;
        } else if (strcmp(argv[i], "--separation") == 0) {
            char *end;
            if (i + 1 >= argc)
                return cli_usage_error("criteria", "--separation needs a diameter in mm");
            separation = strtod(argv[++i], &end);
            if (*end || !(separation > 0))
                return cli_usage_error("criteria",
                                       "--separation: expected a positive number "
                                       "of mm, found '%s'",
                                       argv[i]);
        } else if (strcmp(argv[i], "--washout-limit") == 0) {
            char *end;
            if (i + 1 >= argc)
                return cli_usage_error("criteria", "--washout-limit needs a percentage");
            washout = strtod(argv[++i], &end);
            if (end == argv[i] || *end || !(washout >= 0) || !isfinite(washout))
                return cli_usage_error("criteria",
                                       "--washout-limit: expected a percentage >= 0, "
                                       "found '%s'",
                                       argv[i]);
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cli_usage_error("criteria", "unknown option '%s'", argv[i]);
        } else if (file) {
            return cli_usage_error("criteria", "one FILE at a time (found '%s' and '%s')", file,
                                   argv[i]);
        } else {
            file = argv[i];
        }
    }
    if (!file)
        return cli_usage_error("criteria", "no FILE given");
    core_errlist errs;
    core_errlist_init(&errs);
    assessment *a = core_calloc(1, sizeof *a);
    if (!a)
        return CLI_EXIT_FAIL;
    int rc = assess(file, separation, washout, a, &errs);
    if (rc) {
        cli_print_errors(&errs);
        core_errlist_free(&errs);
        core_free(a);
        return cli_exit_code(rc == CORE_EIO ? CORE_EINVAL : rc);
    }
    if (json)
        print_json(stdout, file, a);
    else
        print_text(stdout, file, a);
    core_errlist_free(&errs);
    core_free(a);
    return CLI_EXIT_OK;
}

const cli_command cli_cmd_criteria = {
    "criteria", "internal-stability assessment of a soil (suffusion criteria)", run, help};
