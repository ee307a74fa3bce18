/*
 * sections.h - the sections of the report, in the order of the page, one
 * line each: REPORT_SECTION(name) is int rp_section_name(report *R) in a
 * file of its own, which adds its heading, text, tables and figures to
 * R->html when the study has what it shows (and nothing otherwise).
 * Adding a figure is its file plus its line here.  No include guard: it is
 * included once per use, with REPORT_SECTION defined.
 */
REPORT_SECTION(psd)       /* fig_psd.c: the soils' grading curves */
REPORT_SECTION(criterion) /* fig_criterion.c: Delta R_A of the packing-model criterion */
REPORT_SECTION(sft)       /* fig_sft.c: SFT height and ANNP against the step */
REPORT_SECTION(rev_map)   /* fig_rev_map.c: skeleton over mass x diameter */
REPORT_SECTION(ch)        /* fig_ch.c: C_H and its COV against the REV size */
REPORT_SECTION(csd)       /* fig_csd.c: D_c* / D_max of the bed per case (measure.csd) */
REPORT_SECTION(tradeoff)  /* fig_tradeoff.c: cost against error of the fidelity knobs */
REPORT_SECTION(st)        /* table_st.c: suffusion tests, predicted against measured */
REPORT_SECTION(sft_lab)   /* sft_lab.c: SFTs against laboratory data (and sft-lab.md) */
REPORT_SECTION(runs)      /* table_runs.c: the runs and their key metrics */
REPORT_SECTION(old_runs)  /* table_old.c: runs of earlier versions of the job file */
