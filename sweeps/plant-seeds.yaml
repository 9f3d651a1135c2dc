# yaml-language-server: $schema=../schemas/sweep.schema.json
name: plant-seeds
title: The stochastic plant over fifty seeds
description: >-
  The stochastic plant grown from fifty seeds: which shapes its choices give, and the
  spread of its height and of its segment count.
spec: ../specs/stochastic-plant.yaml
vary:
  seed: {from: 0, to: 49, step: 1}
measure: [height, width, segments]
