# Two mistakes: no container, and a soil file that does not exist.
study: two-mistakes
type: pa
psd: {file: soils/no-such-soil.yaml, total_mass: 0.1}
