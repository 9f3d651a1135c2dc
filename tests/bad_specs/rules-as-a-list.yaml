name: rules-as-a-list
axiom: F
rules:
  - F: F+F
