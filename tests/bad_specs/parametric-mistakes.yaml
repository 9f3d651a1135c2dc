name: parametric-mistakes
axiom: A(1, 10)
rules:
  "A(l, w) : l < m": F(l) A(l * 2, w)
  "B(x, x)": B(x)
  "C(l)": F(l) [ +(q) C(l / 2) ]
  "D(2 * l)": D(l)
