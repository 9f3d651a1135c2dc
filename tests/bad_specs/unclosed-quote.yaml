# A quote opened on the rule and never closed: PyYAML finds out at the end of the file.
name: unclosed-quote
axiom: F
rules:
  F: "F+F--F+F
angle: 60
scale: 1/3
iterations: 4
