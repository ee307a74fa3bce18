#!/usr/bin/env bash
# Fidelity profiles (docs/job-files.md): the chosen profile sets its
# parameters in every run before the sweep, null removes a key, the sweep
# still wins, an unknown profile is a located error, and the profiles of one
# job give runs of different ids.
. "$SUFFSIM_SOURCE_DIR/tests/cli/lib.sh"

job() {
    cat >"$T/job.yaml" <<YAML
study: fid
type: sft
psd:
  file: $SRC/jobs/soils/psd2.yaml
  mass_scale: 0.05
  truncate: {below: 4.0, rule: lump}
container: {diameter_dmax: 3}
fidelity: $1
fidelities:
  default: {material.youngs_modulus: 5.0e+7}
  paper: {material.youngs_modulus: 5.0e+10, dem.dt: 1.0e-7, psd.truncate: null}
  odd: {sweep.parameters: 1}
sweep:
  parameters:
    container.diameter_dmax: [3, 4]
YAML
}
job default
run "$S" run "$T/job.yaml" --dry-run --db "$T/a.db"
expect_rc 0 "dry run, default"
grep -c '"youngs_modulus":50000000[,}]' "$T/out" | grep -qx 2 || fail "default profile: E = 5e7 in both runs"
grep -q '"truncate":{"below":4' "$T/out" || fail "default profile keeps the truncation"
grep -q '"fidelities"' "$T/out" && fail "fidelities must not enter the run parameters"
grep -c '"fidelity":"default"' "$T/out" | grep -qx 2 || fail "the profile's name is a run parameter"
grep -q '"diameter_dmax":4' "$T/out" || fail "the sweep still applies"
ids_default=$(awk 'NR>1{print $1}' "$T/out")

job paper
run "$S" run "$T/job.yaml" --dry-run --db "$T/b.db"
expect_rc 0 "dry run, paper"
grep -q '"youngs_modulus":50000000000' "$T/out" || fail "paper profile: E = 5e10"
grep -q '"dt":1e-07' "$T/out" || fail "paper profile: dem.dt = 1e-7"
grep -q '"truncate"' "$T/out" && fail "psd.truncate: null must remove the truncation"
ids_paper=$(awk 'NR>1{print $1}' "$T/out")
[ "$ids_default" != "$ids_paper" ] || fail "two profiles must give different run ids"

job papr
run "$S" run "$T/job.yaml" --dry-run --db "$T/c.db"
expect_rc 2 "unknown profile"
grep -q 'job.yaml:8:11: fidelity: no profile .papr. under fidelities (the job defines: default, paper, odd)' "$T/err" ||
    fail "unknown profile message: $(cat "$T/err")"

job odd
run "$S" run "$T/job.yaml" --dry-run --db "$T/d.db"
expect_rc 2 "a profile may not set the sweep"
grep -q "cannot be set by a fidelity profile" "$T/err" || fail "profile setting the sweep: $(cat "$T/err")"

# a fixed time step above the safe limit is refused with both numbers
cat >"$T/dt.yaml" <<YAML
study: dt
type: sft
psd: {file: $SRC/jobs/soils/psd2.yaml, mass_scale: 0.05, truncate: {below: 4.0, rule: lump}}
container: {diameter_dmax: 3}
dem: {dt: 1.0e-3}
measure: {sections: {enabled: false}}
YAML
run "$S" run "$T/dt.yaml" --db "$T/e.db" --results "$T/res"
expect_rc 1 "dt above the limit fails the run"
run "$S" status dt --db "$T/e.db"
grep -q "above the safe limit" "$T/out" || fail "dt above the limit: $(cat "$T/out")"
# laboratory heights beside the simulated ones: per-step relative error and its rms
cat >"$T/mh.yaml" <<YAML
study: mh
type: sft
psd: {file: $SRC/jobs/soils/psd2.yaml, mass_scale: 0.05}
container: {diameter_dmax: 3}
sft: {steps: 2, measured_height_cm: [5.0, 6.0, 7.0]}
measure: {sections: {enabled: false}}
YAML
run "$S" run "$T/mh.yaml" --db "$T/f.db" --results "$T/res"
expect_rc 0 "sft with measured heights"
run "$S" query --db "$T/f.db" --csv "SELECT count(*) FROM metrics a JOIN metrics b ON b.run_id = a.run_id
    AND b.name = 'step' || substr(a.name, 5, 1) || '.height_error' WHERE a.name GLOB 'step[12].bed_height'
    AND abs(b.value - 100 * (a.value - (0.04 + 0.01 * substr(a.name, 5, 1))) / (0.04 + 0.01 * substr(a.name, 5, 1))) < 1e-9"
grep -qx 2 "$T/out" || fail "stepK.height_error must be 100 (h - h_lab) / h_lab for both steps: $(cat "$T/out" "$T/err")"
run "$S" query --db "$T/f.db" --csv "SELECT count(*) FROM cells WHERE tbl = 'sft_steps' AND col = 'measured_height'"
grep -qx 2 "$T/out" || fail "sft_steps.measured_height: one per simulated step"
finish
