name: bad-colour
axiom: F
rules:
  F: F+F--F+F
render:
  stroke: navy
