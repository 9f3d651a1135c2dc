name: code-injection
axiom: F
rules:
  F: F+F--F+F
angle: __import__('os').system('true')
