# toy-hexagon: the game of thesis §3.2 (Fig 3-1) with routes of three edges.
# Source s and objective t are opposite corners of a regular hexagon of 1 m sides; the routes
# Y = s-y1-y2-t (the reference) and Z = s-z1-z2-t are its two halves, mirror images of each
# other, so that a game solved on it is symmetric in the routes as the toy game is. The agent
# flies 1 m/s, so endurance counts edge lengths; the straight lines of E2 (s-t 2 m, y1-z1 1.73 m,
# ...) connect any two corners. Endurance 6 flies the reference and three more edges' worth.
format: feint-scenario/1
name: toy-hexagon
description: The two-route game with three-edge routes on a regular hexagon
nodes:
  s: [0, 0]
  y1: [0.5, 0.8660254037844386]
  y2: [1.5, 0.8660254037844386]
  z1: [0.5, -0.8660254037844386]
  z2: [1.5, -0.8660254037844386]
  t: [2, 0]
streets:
- nodes: [s, y1, y2, t]
  military: true
  name: Y
- nodes: [s, z1, z2, t]
  military: true
  name: Z
reference: [s, y1, y2, t]
deception_routes:
- [s, z1, z2, t]
source: s
target: t
agents:
  count: 1
  speed: 1
  endurance: 6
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
