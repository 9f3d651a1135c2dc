# An unbalanced successor: every command would refuse the word it makes.
name: unbalanced-branch
axiom: F
rules:
  F: F+[F--F+F
  X:
    - successor: "F]X"
      weight: 1
    - successor: FX
      weight: 1
actions:
  X: none
