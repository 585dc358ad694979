# expect: agents[0].colour: unknown field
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
  - {type: fast, count: 1, speed: 20, endurance: 4800, colour: red}
spacing: 60
