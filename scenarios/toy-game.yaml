# toy-game: thesis §2.2, Figs 2-5 to 2-8 (and Fig 3-1).
# Source s on the left, objective t on the right; the military streets are the two routes
# Y = {y1 = s-y, y2 = y-t} and Z = {z1 = s-z, z2 = z-t}. Every edge is 1 m long and the agent
# flies 1 m/s, so endurance counts edges as the thesis's T_max does. Y is the reference p_r and
# Z the deception route. Endurance 4 is the case of Fig 2-7 (all of R covered); set it to 2 for
# Fig 2-6 and 3 for Fig 2-8. The straight line s-t (E2) is 1.414 m.
format: feint-scenario/1
name: toy-game
description: 'The two-route game of thesis Figs 2-5 and 3-1: Y = {y1, y2}, Z = {z1, z2}'
nodes:
  s: [0, 0]
  y: [0.7071067811865476, 0.7071067811865476]
  z: [0.7071067811865476, -0.7071067811865476]
  t: [1.4142135623730951, 0]
streets:
- nodes: [s, y, t]
  military: true
  name: Y
- nodes: [s, z, t]
  military: true
  name: Z
reference: [s, y, t]
deception_routes:
- [s, z, t]
source: s
target: t
agents:
  count: 1
  speed: 1
  endurance: 4
spacing: 0
costs:
  reference: 2
  deception: -0.5
adjacency_radius: null
randomized:
  reference_fragment_edges: [4, 6]
  deception_fragment_edges: [4, 6]
  deception_probability: 0.6
  budget:
    seconds: 10
