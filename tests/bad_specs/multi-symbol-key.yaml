name: multi-symbol-key
axiom: F
rules:
  FF: F+F
