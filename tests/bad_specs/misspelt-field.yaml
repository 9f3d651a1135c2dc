# A misspelt field: the loader guesses what was meant.
name: misspelt-field
axoim: F
rules:
  F: F+F
