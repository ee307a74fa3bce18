#!/usr/bin/env bash
# Issue 16, item 1: defaults that work.
#  - the researcher's inline pour (3 fractions of 3-10 mm, 0.5 kg, every
#    default: E, dt, overlap guard, deposition, compaction, no `measure`
#    block) finishes on seeds 1..5, each with its sections' C_H;
#  - when the overlap guard trips, the run's error names the job-file knobs
#    that help and the Young's modulus at which the overlap would have passed.
. "$SUFFSIM_SOURCE_DIR/tests/cli/lib.sh"
cat > "$T/pour.yaml" <<'YAML'
study: first-week-pour
type: pa
psd:
  density: 2650
  total_mass: 0.5
  fractions:
    - {name: F1, range: [7, 10], mass: 50}
    - {name: F2, range: [5, 7], mass: 30}
    - {name: F3, range: [3, 5], mass: 20}
container: {diameter: 60}
sweep:
  parameters:
    seed: [1, 2, 3, 4, 5]
YAML
db="$T/s.db"
run "$S" run "$T/pour.yaml" --db "$db" --results "$T/results" -j 2 --progress off
expect_rc 0 "the five-seed pour with the defaults"
run "$S" query --db "$db" --csv "SELECT seed, status FROM runs WHERE study = 'first-week-pour' ORDER BY seed"
[ "$(grep -c ',done$' "$T/out")" -eq 5 ] || fail "not every seed is done: $(cat "$T/out")"
# no measure block: the sections and their C_H are computed all the same
run "$S" query --db "$db" --csv "SELECT count(*) FROM metrics m JOIN runs r ON r.id = m.run_id WHERE r.study = 'first-week-pour' AND m.name = 'ch' AND m.value > 0 AND m.value <= 100"
grep -qx 5 "$T/out" || fail "C_H missing without a measure block: $(cat "$T/out")"
run "$S" query --db "$db" --csv "SELECT DISTINCT json_extract(params, '$.material.youngs_modulus') FROM runs WHERE study = 'first-week-pour'"
grep -qx 50000000.0 "$T/out" || grep -qx 5.0e+07 "$T/out" || grep -qx 50000000 "$T/out" || fail "the default E is not 5e7: $(cat "$T/out")"

# The guard made to trip (a limit of 0.03 of the smaller radius): the error
# names E, dt, the limit and the deposition, and the E it gives passes.
cat > "$T/trip.yaml" <<'YAML'
study: trip
type: pa
psd:
  density: 2650
  total_mass: 0.05
  fractions:
    - {name: F1, range: [7, 10], mass: 60}
    - {name: F2, range: [3, 5], mass: 40}
container: {diameter: 40}
dem: {overlap_limit: 0.03}
YAML
run "$S" run "$T/trip.yaml" --db "$db" --results "$T/results" -j 1 --progress off
expect_rc 1 "the tripped guard"
for k in "overlap by" "material.youngs_modulus >= " "dem.dt_fraction" "dem.overlap_limit" \
         "deposition.method: pluviation or stream"; do
    grep -qF "$k" "$T/err" || fail "the error does not name '$k': $(cat "$T/err")"
done
/usr/bin/env python3 - "$T/err" <<'PY' || fail "the suggested E does not pass the limit"
import re, sys
t = open(sys.argv[1]).read()
m = re.search(r"([0-9.e+-]+) of the smaller radius \(limit ([0-9.e+-]+)\)", t)
e = re.search(r"material\.youngs_modulus >= ([0-9.e+-]+) Pa \(now ([0-9.e+-]+)", t)
ratio, limit = float(m.group(1)), float(m.group(2))
need, now = float(e.group(1)), float(e.group(2))
assert ratio > limit and now == 5e7, (ratio, limit, now)
assert ratio * (now / need) ** 0.4 < limit, (ratio, limit, now, need)
assert need < 1.05 * now * (ratio / limit) ** 2.5, (need, now, ratio, limit)
PY
finish
