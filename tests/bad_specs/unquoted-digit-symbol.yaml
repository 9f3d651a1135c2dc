name: unquoted-digit-symbol
axiom: "0"
rules:
  0: 1[0]0
  "1": "11"
