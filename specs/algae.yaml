# yaml-language-server: $schema=../schemas/lsystem.schema.json
name: algae
title: Lindenmayer's algae
description: >-
  The system Aristid Lindenmayer wrote in 1968 to model the growth of algae: a mature cell A
  divides into A and a young cell B, and B matures into A. The word lengths are the Fibonacci
  numbers. It is a word only: neither symbol draws, so its picture is empty.
axiom: A
rules:
  A: AB
  B: A
iterations: 7
expect:
  segments: 0
