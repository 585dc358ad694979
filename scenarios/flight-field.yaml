# flight-field: thesis §4.2, Figs 4-2 to 4-6 — the flight-test field.
# A 108 m x 72 m field with three rows and four lanes, node spacing 9 m (the spacing the thesis
# found dynamically realisable), cruise 3.5 m/s, two vehicles. The middle row is the reference,
# the outer rows deception routes, two areas of interest with 10 s loiter. Endurance 240 s and
# spacing 5 s are this file's choice for the small field, and so is the vehicle: a helicopter
# (§4.2's Xcell 60) turning 90 deg/s, a 2.2-m turn radius at 3.5 m/s, that reaches a waypoint
# within 1 m, for feint fly and for the planners' leg times.
format: feint-scenario/1
name: flight-field
description: 'Flight-test field of thesis §4.2 (Fig 4-2): 9 m node spacing, 3.5 m/s'
origin:
  lat: 42.3601
  lon: -71.0942
nodes:
  row1-0: [0, 0]
  row1-1: [9, 0]
  row1-2: [18, 0]
  row1-3: [27, 0]
  row1-4: [36, 0]
  row1-5: [45, 0]
  row1-6: [54, 0]
  row1-7: [63, 0]
  row1-8: [72, 0]
  row1-9: [81, 0]
  row1-10: [90, 0]
  row1-11: [99, 0]
  row1-12: [108, 0]
  row2-0: [0, 36]
  row2-1: [9, 36]
  row2-2: [18, 36]
  row2-3: [27, 36]
  row2-4: [36, 36]
  row2-5: [45, 36]
  row2-6: [54, 36]
  row2-7: [63, 36]
  row2-8: [72, 36]
  row2-9: [81, 36]
  row2-10: [90, 36]
  row2-11: [99, 36]
  row2-12: [108, 36]
  row3-0: [0, 72]
  row3-1: [9, 72]
  row3-2: [18, 72]
  row3-3: [27, 72]
  row3-4: [36, 72]
  row3-5: [45, 72]
  row3-6: [54, 72]
  row3-7: [63, 72]
  row3-8: [72, 72]
  row3-9: [81, 72]
  row3-10: [90, 72]
  row3-11: [99, 72]
  row3-12: [108, 72]
  lane1-0: [0, 9]
  lane1-1: [0, 18]
  lane1-2: [0, 27]
  lane1-3: [0, 45]
  lane1-4: [0, 54]
  lane1-5: [0, 63]
  lane2-0: [36, 9]
  lane2-1: [36, 18]
  lane2-2: [36, 27]
  lane2-3: [36, 45]
  lane2-4: [36, 54]
  lane2-5: [36, 63]
  lane3-0: [72, 9]
  lane3-1: [72, 18]
  lane3-2: [72, 27]
  lane3-3: [72, 45]
  lane3-4: [72, 54]
  lane3-5: [72, 63]
  lane4-0: [108, 9]
  lane4-1: [108, 18]
  lane4-2: [108, 27]
  lane4-3: [108, 45]
  lane4-4: [108, 54]
  lane4-5: [108, 63]
  a1: [54, 54]
  a2: [90, 18]
streets:
- nodes: [row1-0, row1-1, row1-2, row1-3, row1-4, row1-5, row1-6, row1-7, row1-8, row1-9, row1-10, row1-11,
    row1-12]
  military: true
  name: Row 1
- nodes: [row2-0, row2-1, row2-2, row2-3, row2-4, row2-5, row2-6, row2-7, row2-8, row2-9, row2-10, row2-11,
    row2-12]
  military: true
  name: Row 2
- nodes: [row3-0, row3-1, row3-2, row3-3, row3-4, row3-5, row3-6, row3-7, row3-8, row3-9, row3-10, row3-11,
    row3-12]
  military: true
  name: Row 3
- nodes: [row1-0, lane1-0, lane1-1, lane1-2, row2-0, lane1-3, lane1-4, lane1-5, row3-0]
  military: true
  name: Lane 1
- nodes: [row1-4, lane2-0, lane2-1, lane2-2, row2-4, lane2-3, lane2-4, lane2-5, row3-4]
  name: Lane 2
- nodes: [row1-8, lane3-0, lane3-1, lane3-2, row2-8, lane3-3, lane3-4, lane3-5, row3-8]
  name: Lane 3
- nodes: [row1-12, lane4-0, lane4-1, lane4-2, row2-12, lane4-3, lane4-4, lane4-5, row3-12]
  military: true
  name: Lane 4
reference: [row2-0, row2-1, row2-2, row2-3, row2-4, row2-5, row2-6, row2-7, row2-8, row2-9, row2-10, row2-11,
  row2-12]
deception_routes:
- [row1-0, row1-1, row1-2, row1-3, row1-4, row1-5, row1-6, row1-7, row1-8, row1-9, row1-10, row1-11, row1-12]
- [row3-0, row3-1, row3-2, row3-3, row3-4, row3-5, row3-6, row3-7, row3-8, row3-9, row3-10, row3-11, row3-12]
areas_of_interest:
- node: a1
  loiter: 10
- node: a2
  loiter: 10
source: row2-0
target: row2-12
agents:
  count: 2
  speed: 3.5
  endurance: 240
  vehicle:
    model: point-mass
    turn_rate: 90
    accept: 1
spacing: 5
costs:
  reference: 2
  deception: -0.5
adjacency_radius: 40
randomized:
  reference_fragment_edges: [4, 6]
  deception_fragment_edges: [4, 6]
  deception_probability: 0.6
  budget:
    seconds: 10
