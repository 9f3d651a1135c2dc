name: Invalid Name
axiom: F
rules:
  F: F+F--F+F
