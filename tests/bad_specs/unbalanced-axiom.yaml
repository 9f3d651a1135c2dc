# The axiom opens a branch with a symbol whose action pushes.
name: unbalanced-axiom
axiom: F(1)B
rules:
  F(x): F(x*2)
actions:
  B: push
