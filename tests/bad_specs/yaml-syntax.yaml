name: yaml-syntax
axiom: F
rules:
  F: [F+F
angle: 60
