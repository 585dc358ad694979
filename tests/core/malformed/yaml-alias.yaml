# expect: scenario: YAML aliases and anchors are not allowed (line 15, column 12)
format: feint-scenario/1
name: tiny
nodes:
  r0: [0, 0]
  r1: [500, 0]
  r2: [1000, 0]
  d0: [0, 500]
  d1: [500, 500]
  a: [500, 250]
streets:
  - {nodes: [r0, r1, r2], military: true}
  - {nodes: [d0, d1], military: true}
  - {nodes: [r1, d1], military: false}
reference: &p [r0, r1, r2]
deception_routes:
  - [d0, d1]
stages: [*p]
areas_of_interest:
  - {node: a, loiter: 60}
agents: {count: 2, speed: 13.5, endurance: 4800}
spacing: 60
