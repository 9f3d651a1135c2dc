name: context-conflict
axiom: ABC
rules:
  A<B: BB
  B>C: C
