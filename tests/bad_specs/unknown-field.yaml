name: unknown-field
axiom: F
rules:
  F: F+F--F+F
render:
  colour: "#000000"
