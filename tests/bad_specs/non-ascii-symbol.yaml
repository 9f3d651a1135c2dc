name: non-ascii-symbol
axiom: F
rules:
  F: F→F
