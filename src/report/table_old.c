/*
 * table_old.c - the report's runs of earlier versions of the job file that
 * did not end done: what they were and why they ended.
 */
#include "report_int.h"

#include <stdio.h>
#include <string.h>

/* The runs of earlier versions of the job file that did not end done: what
 * they were and why they ended, apart from the job's own runs. */
int rp_section_old_runs(report *R)
{
    if (!R->nold)
        return CORE_OK;
    core_buf_printf(&R->html,
                    "<h2>Runs of earlier versions of the job file</h2>\n<p>%zu run(s) of this "
                    "study that its job file no longer has (its parameters were changed since) "
                    "and that did not end done; they are in no figure or table above. "
                    "<code>suffsim forget %s --failed</code> removes the failed ones.</p>\n"
                    "<table><tr><th>run</th><th>status</th><th>parameters</th><th>error</th>"
                    "</tr>\n",
                    R->nold, R->opt->study);
    for (size_t r = 0; r < R->nold; r++) {
        const rrun *u = &R->old[r];
        core_buf_printf(&R->html, "<tr><td><code>%s</code></td><td class=\"%s\">%s</td><td>", u->id,
                        u->status, u->status);
        core_buf_puts_xml(&R->html, u->label);
        core_buf_puts(&R->html, "</td><td style=\"text-align:left\">");
        core_buf_puts_xml(&R->html, u->error);
        core_buf_puts(&R->html, "</td></tr>\n");
    }
    core_buf_puts(&R->html, "</table>\n");
    return CORE_OK;
}
