name: iterations-over-the-schema
axiom: F
rules: {F: F+F}
iterations: 100
