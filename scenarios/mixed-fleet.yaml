# mixed-fleet: a mixed fleet on two sites, the "heterogeneous vehicle types" of thesis §5.2.
# A 3 km x 2 km district: the reference p_r is Main Road (12 edges of 250 m) from the airstrip
# m0 in the west to m12 in the east, North and South Road are the deception routes, three lanes
# join them. Three agent types: a fixed wing (20 m/s, endurance 60 min, a camera, cruise 120 m)
# launching at m0 and recovering at m12, and two multirotors (8 m/s, endurance 20 min, cruise
# 40 m) launching and recovering at the depot, on no street between Main and South Road, one
# with a thermal sensor and one with a camera. The reference requires the camera, the areas a1
# and a2 the thermal sensor (only the one multirotor carries it: about 600 s of flight and
# loiter from the depot); a3 any agent. Spacing 30 s; the spacing rule exempts m0, m12 and the
# depot.
format: feint-scenario/1
name: mixed-fleet
description: 'A mixed fleet (thesis §5.2): a fixed wing and two multirotors, two sites'
origin:
  lat: 46.95
  lon: 7.45
nodes:
  m0: [0, 0]
  m1: [250, 0]
  m2: [500, 0]
  m3: [750, 0]
  m4: [1000, 0]
  m5: [1250, 0]
  m6: [1500, 0]
  m7: [1750, 0]
  m8: [2000, 0]
  m9: [2250, 0]
  m10: [2500, 0]
  m11: [2750, 0]
  m12: [3000, 0]
  n0: [0, 1000]
  n1: [250, 1000]
  n2: [500, 1000]
  n3: [750, 1000]
  n4: [1000, 1000]
  n5: [1250, 1000]
  n6: [1500, 1000]
  n7: [1750, 1000]
  n8: [2000, 1000]
  n9: [2250, 1000]
  n10: [2500, 1000]
  n11: [2750, 1000]
  n12: [3000, 1000]
  s0: [0, -1000]
  s1: [250, -1000]
  s2: [500, -1000]
  s3: [750, -1000]
  s4: [1000, -1000]
  s5: [1250, -1000]
  s6: [1500, -1000]
  s7: [1750, -1000]
  s8: [2000, -1000]
  s9: [2250, -1000]
  s10: [2500, -1000]
  s11: [2750, -1000]
  s12: [3000, -1000]
  w0: [0, -750]
  w1: [0, -500]
  w2: [0, -250]
  w3: [0, 250]
  w4: [0, 500]
  w5: [0, 750]
  c0: [1500, -750]
  c1: [1500, -500]
  c2: [1500, -250]
  c3: [1500, 250]
  c4: [1500, 500]
  c5: [1500, 750]
  e0: [3000, -750]
  e1: [3000, -500]
  e2: [3000, -250]
  e3: [3000, 250]
  e4: [3000, 500]
  e5: [3000, 750]
  depot: [1250, -500]
  a1: [750, 500]
  a2: [2250, -500]
  a3: [2250, 500]
streets:
- nodes: [m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10, m11, m12]
  military: true
  name: Main Road
- nodes: [n0, n1, n2, n3, n4, n5, n6, n7, n8, n9, n10, n11, n12]
  military: true
  name: North Road
- nodes: [s0, s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, s12]
  military: true
  name: South Road
- nodes: [s0, w0, w1, w2, m0, w3, w4, w5, n0]
  name: West Lane
- nodes: [s6, c0, c1, c2, m6, c3, c4, c5, n6]
  name: Mill Lane
- nodes: [s12, e0, e1, e2, m12, e3, e4, e5, n12]
  name: East Lane
reference: [m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10, m11, m12]
reference_sensor: camera
deception_routes:
- [n0, n1, n2, n3, n4, n5, n6, n7, n8, n9, n10, n11, n12]
- [s0, s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, s12]
areas_of_interest:
- node: a1
  loiter: 60
  sensor: thermal
- node: a2
  loiter: 60
  sensor: thermal
- node: a3
  loiter: 30
source: m0
target: m12
agents:
- type: wing
  count: 1
  speed: 20
  endurance: 3600
  cruise: 120
  sensors: [camera]
  vehicle:
    model: dubins
    turn_rate: 30
    accept: 10
- type: quad-thermal
  count: 1
  speed: 8
  endurance: 1200
  cruise: 40
  sensors: [thermal]
  launch: depot
  recovery: depot
  vehicle:
    model: point-mass
    turn_rate: 180
    accept: 2
- type: quad
  count: 1
  speed: 8
  endurance: 1200
  cruise: 40
  sensors: [camera]
  launch: depot
  recovery: depot
  vehicle:
    model: point-mass
    turn_rate: 180
    accept: 2
spacing: 30
costs:
  reference: 2
  deception: -0.5
adjacency_radius: 760
randomized:
  reference_fragment_edges: [4, 6]
  deception_fragment_edges: [4, 6]
  deception_probability: 0.6
  budget:
    seconds: 10
