name: zero-weight
axiom: F
rules:
  F:
    - {successor: "F[+F]F", weight: 0}
    - {successor: "F[-F]F"}
