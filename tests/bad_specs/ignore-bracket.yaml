name: ignore-bracket
axiom: F1F1
ignore: "+-F["
rules:
  1<1: "0"
