name: duplicate-key
axiom: F
rules:
  F: F+F--F+F
  F: F-F++F-F
