name: non-positive-scale
axiom: F
rules:
  F: F+F--F+F
scale: -1/3
