name: unknown-action
axiom: A
rules:
  A: A+A
actions:
  A: drw
