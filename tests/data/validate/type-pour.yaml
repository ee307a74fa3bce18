# An unknown type: one error, not a second one about the first form.
study: type-pour
type: pour
psd: {fractions: [{d: 5, mass: 100}], total_mass: 0.1}
