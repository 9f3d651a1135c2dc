name: koch-curve
axiom: F
rules:
  F: F+F--F+F
