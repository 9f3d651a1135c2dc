# yaml-language-server: $schema=../schemas/lsystem.schema.json
name: hogeweg-hesper-d
title: Hogeweg–Hesper plant (d)
description: >-
  ABOP Fig. 1.31d, after Hogeweg and Hesper (1974): a 2L-system in which signals
  travel along the branches. A module 0 or 1 is rewritten by its neighbours on both sides
  (F, + and - are ignored when matching, and a branch is skipped or left as ABOP defines);
  + and - swap every step, so branches flip sides as they grow.
axiom: F0F1F1
ignore: "+-F"
rules:
  "0<0>0": "1"
  "0<0>1": "0"
  "0<1>0": "0"
  "0<1>1": "1F1"
  "1<0>0": "1"
  "1<0>1": "1[+F1F1]"
  "1<1>0": "1"
  "1<1>1": "0"
  "*<+>*": "-"
  "*<->*": "+"
angle: 25.75
heading: 90
iterations: 24
render:
  stroke: "#2d6a4f"
  stroke_width: 1.5
expect:
  segments: {"24": 1924}
  closed: false
