# charles-river: thesis §2.3, Fig 2-11 (and Figs 2-12, 2-17): the Charles River environs.
# A stylised layout, not surveyed streets: the reference p_r runs east to west along the river
# (18 edges of 300 m), three deception routes lie north of it (Cambridge) and three south
# (Boston), four short side streets and bridges join them, and five areas of interest stand in
# squares between. 58 nodes; the 19 stages of the recursive method are derived (each node in the
# stage of its nearest reference node). Origin near 42.357 N, 71.09 W. Speed 13.5 m/s as in §3.4;
# endurance, spacing and cost factors are this file's choice (the thesis gives none for Fig 2-11).
# adjacency_radius 610 m keeps the exact models to nearby arcs (street neighbours, diagonals and
# the direct hops to the streets 600 m north and south), street edges always included.
format: feint-scenario/1
name: charles-river
description: 'Charles River environs like thesis Fig 2-11: 58 nodes in 19 stages'
origin:
  lat: 42.357
  lon: -71.09
nodes:
  r0: [5400, 0]
  r1: [5100, 0]
  r2: [4800, 0]
  r3: [4500, 0]
  r4: [4200, 0]
  r5: [3900, 0]
  r6: [3600, 0]
  r7: [3300, 0]
  r8: [3000, 0]
  r9: [2700, 0]
  r10: [2400, 0]
  r11: [2100, 0]
  r12: [1800, 0]
  r13: [1500, 0]
  r14: [1200, 0]
  r15: [900, 0]
  r16: [600, 0]
  r17: [300, 0]
  r18: [0, 0]
  d1n0: [1500, 600]
  d1n1: [1200, 600]
  d1n2: [900, 600]
  d1n3: [600, 600]
  d1n4: [300, 600]
  d2n0: [3300, 600]
  d2n1: [3000, 600]
  d2n2: [2700, 600]
  d2n3: [2400, 600]
  d2n4: [2100, 600]
  d3n0: [5100, 600]
  d3n1: [4800, 600]
  d3n2: [4500, 600]
  d3n3: [4200, 600]
  d3n4: [3900, 600]
  d4s0: [1800, -600]
  d4s1: [1500, -600]
  d4s2: [1200, -600]
  d4s3: [900, -600]
  d4s4: [600, -600]
  d5s0: [3600, -600]
  d5s1: [3300, -600]
  d5s2: [3000, -600]
  d5s3: [2700, -600]
  d5s4: [2400, -600]
  d6s0: [5400, -600]
  d6s1: [5100, -600]
  d6s2: [4800, -600]
  d6s3: [4500, -600]
  d6s4: [4200, -600]
  c0: [900, 300]
  c1: [4500, 300]
  c2: [1200, -300]
  c3: [3000, -300]
  a1: [4950, 360]
  a2: [3450, -300]
  a3: [2550, 300]
  a4: [1650, -360]
  a5: [450, 300]
streets:
- nodes: [r0, r1, r2, r3, r4, r5, r6, r7, r8, r9, r10, r11, r12, r13, r14, r15, r16, r17, r18]
  military: true
  name: Memorial Drive
- nodes: [d1n0, d1n1, d1n2, d1n3, d1n4]
  military: true
  name: North 1
- nodes: [d2n0, d2n1, d2n2, d2n3, d2n4]
  military: true
  name: North 2
- nodes: [d3n0, d3n1, d3n2, d3n3, d3n4]
  military: true
  name: North 3
- nodes: [d4s0, d4s1, d4s2, d4s3, d4s4]
  military: true
  name: South 1
- nodes: [d5s0, d5s1, d5s2, d5s3, d5s4]
  military: true
  name: South 2
- nodes: [d6s0, d6s1, d6s2, d6s3, d6s4]
  military: true
  name: South 3
- nodes: [r15, c0, d1n2]
  name: Side 1
- nodes: [r3, c1, d3n2]
  name: Side 2
- nodes: [r14, c2, d4s2]
  name: Bridge 1
- nodes: [r8, c3, d5s2]
  name: Bridge 2
reference: [r0, r1, r2, r3, r4, r5, r6, r7, r8, r9, r10, r11, r12, r13, r14, r15, r16, r17, r18]
deception_routes:
- [d1n0, d1n1, d1n2, d1n3, d1n4]
- [d2n0, d2n1, d2n2, d2n3, d2n4]
- [d3n0, d3n1, d3n2, d3n3, d3n4]
- [d4s0, d4s1, d4s2, d4s3, d4s4]
- [d5s0, d5s1, d5s2, d5s3, d5s4]
- [d6s0, d6s1, d6s2, d6s3, d6s4]
areas_of_interest:
- node: a1
  loiter: 120
- node: a2
  loiter: 120
- node: a3
  loiter: 120
- node: a4
  loiter: 120
- node: a5
  loiter: 120
source: r0
target: r18
agents:
  count: 2
  speed: 13.5
  endurance: 3600
spacing: 60
costs:
  reference: 2
  deception: -0.5
adjacency_radius: 610
randomized:
  reference_fragment_edges: [4, 6]
  deception_fragment_edges: [4, 6]
  deception_probability: 0.6
  budget:
    seconds: 10
