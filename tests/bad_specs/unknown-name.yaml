name: unknown-name
axiom: F
rules:
  F: F+F--F+F
angle: 60
scale: 1/x
