name: context-sensitive-key
axiom: ABC
rules:
  A<B>C: BB
