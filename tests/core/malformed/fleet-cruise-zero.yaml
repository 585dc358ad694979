# expect: agents[1].cruise: must be > 0, got 0.0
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
reference: [r0, r1, r2]
deception_routes:
  - [d0, d1]
areas_of_interest:
  - {node: a, loiter: 60}
agents:
  - {type: fast, count: 1, speed: 20, endurance: 4800, cruise: 120}
  - {type: slow, count: 1, speed: 8, endurance: 1200, cruise: 0}
spacing: 60
