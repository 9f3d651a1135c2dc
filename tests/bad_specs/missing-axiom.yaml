name: missing-axiom
rules:
  F: F+F--F+F
