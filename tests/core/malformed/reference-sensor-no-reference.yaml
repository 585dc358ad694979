# expect: reference_sensor: there is no reference to require it on
format: feint-scenario/1
name: tiny
nodes:
  r0: [0, 0]
  r1: [500, 0]
  a: [500, 250]
streets:
  - {nodes: [r0, r1], military: true}
areas_of_interest:
  - {node: a, loiter: 60}
source: r0
target: r1
agents: {count: 1, speed: 10, endurance: 4800, sensors: [camera]}
reference_sensor: camera
