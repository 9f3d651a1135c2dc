name: rules-not-indented
axiom: F
rules:
F: F+F
