# urban-sample: thesis §3.4, Fig 3-11, at the scale of §4.1 — the default scenario.
# A general street grid (not a real city, as in the thesis): five avenues and seven streets,
# 1520 m blocks split into edges of 506.7 m. The reference p_r winds 42 edges = 21.3 km from the
# south-west corner to the north-east one; six deception routes run along other military
# streets; six areas of interest (squares) need 120 s of loiter. 13.5 m/s, endurance
# T_max = 4800 s (80 min), spacing 60 s, two agents: the values of §3.4. Algorithm 3.1
# parameters as in §3.4: P_r = P_d = uniform over 4..6 edges, p_n = 0.6, T_c = 10 s. The
# vehicle is this file's choice: a multirotor turning 45 deg/s (a 17-m turn radius at 13.5 m/s)
# that reaches a waypoint within 5 m, for feint fly and for the planners' leg times.
format: feint-scenario/1
name: urban-sample
description: General urban sample of thesis Fig 3-11 at the scale of §4.1 (21.3 km)
origin:
  lat: 42.36
  lon: -71.06
nodes:
  av1-0: [0, 0]
  av1-1: [506.667, 0]
  av1-2: [1013.333, 0]
  av1-3: [1520, 0]
  av1-4: [2026.667, 0]
  av1-5: [2533.333, 0]
  av1-6: [3040, 0]
  av1-7: [3546.667, 0]
  av1-8: [4053.333, 0]
  av1-9: [4560, 0]
  av1-10: [5066.667, 0]
  av1-11: [5573.333, 0]
  av1-12: [6080, 0]
  av1-13: [6586.667, 0]
  av1-14: [7093.333, 0]
  av1-15: [7600, 0]
  av1-16: [8106.667, 0]
  av1-17: [8613.333, 0]
  av1-18: [9120, 0]
  av2-0: [0, 1520]
  av2-1: [506.667, 1520]
  av2-2: [1013.333, 1520]
  av2-3: [1520, 1520]
  av2-4: [2026.667, 1520]
  av2-5: [2533.333, 1520]
  av2-6: [3040, 1520]
  av2-7: [3546.667, 1520]
  av2-8: [4053.333, 1520]
  av2-9: [4560, 1520]
  av2-10: [5066.667, 1520]
  av2-11: [5573.333, 1520]
  av2-12: [6080, 1520]
  av2-13: [6586.667, 1520]
  av2-14: [7093.333, 1520]
  av2-15: [7600, 1520]
  av2-16: [8106.667, 1520]
  av2-17: [8613.333, 1520]
  av2-18: [9120, 1520]
  av3-0: [0, 3040]
  av3-1: [506.667, 3040]
  av3-2: [1013.333, 3040]
  av3-3: [1520, 3040]
  av3-4: [2026.667, 3040]
  av3-5: [2533.333, 3040]
  av3-6: [3040, 3040]
  av3-7: [3546.667, 3040]
  av3-8: [4053.333, 3040]
  av3-9: [4560, 3040]
  av3-10: [5066.667, 3040]
  av3-11: [5573.333, 3040]
  av3-12: [6080, 3040]
  av3-13: [6586.667, 3040]
  av3-14: [7093.333, 3040]
  av3-15: [7600, 3040]
  av3-16: [8106.667, 3040]
  av3-17: [8613.333, 3040]
  av3-18: [9120, 3040]
  av4-0: [0, 4560]
  av4-1: [506.667, 4560]
  av4-2: [1013.333, 4560]
  av4-3: [1520, 4560]
  av4-4: [2026.667, 4560]
  av4-5: [2533.333, 4560]
  av4-6: [3040, 4560]
  av4-7: [3546.667, 4560]
  av4-8: [4053.333, 4560]
  av4-9: [4560, 4560]
  av4-10: [5066.667, 4560]
  av4-11: [5573.333, 4560]
  av4-12: [6080, 4560]
  av4-13: [6586.667, 4560]
  av4-14: [7093.333, 4560]
  av4-15: [7600, 4560]
  av4-16: [8106.667, 4560]
  av4-17: [8613.333, 4560]
  av4-18: [9120, 4560]
  av5-0: [0, 6080]
  av5-1: [506.667, 6080]
  av5-2: [1013.333, 6080]
  av5-3: [1520, 6080]
  av5-4: [2026.667, 6080]
  av5-5: [2533.333, 6080]
  av5-6: [3040, 6080]
  av5-7: [3546.667, 6080]
  av5-8: [4053.333, 6080]
  av5-9: [4560, 6080]
  av5-10: [5066.667, 6080]
  av5-11: [5573.333, 6080]
  av5-12: [6080, 6080]
  av5-13: [6586.667, 6080]
  av5-14: [7093.333, 6080]
  av5-15: [7600, 6080]
  av5-16: [8106.667, 6080]
  av5-17: [8613.333, 6080]
  av5-18: [9120, 6080]
  st1-0: [0, 506.667]
  st1-1: [0, 1013.333]
  st1-2: [0, 2026.667]
  st1-3: [0, 2533.333]
  st1-4: [0, 3546.667]
  st1-5: [0, 4053.333]
  st1-6: [0, 5066.667]
  st1-7: [0, 5573.333]
  st2-0: [1520, 506.667]
  st2-1: [1520, 1013.333]
  st2-2: [1520, 2026.667]
  st2-3: [1520, 2533.333]
  st2-4: [1520, 3546.667]
  st2-5: [1520, 4053.333]
  st2-6: [1520, 5066.667]
  st2-7: [1520, 5573.333]
  st3-0: [3040, 506.667]
  st3-1: [3040, 1013.333]
  st3-2: [3040, 2026.667]
  st3-3: [3040, 2533.333]
  st3-4: [3040, 3546.667]
  st3-5: [3040, 4053.333]
  st3-6: [3040, 5066.667]
  st3-7: [3040, 5573.333]
  st4-0: [4560, 506.667]
  st4-1: [4560, 1013.333]
  st4-2: [4560, 2026.667]
  st4-3: [4560, 2533.333]
  st4-4: [4560, 3546.667]
  st4-5: [4560, 4053.333]
  st4-6: [4560, 5066.667]
  st4-7: [4560, 5573.333]
  st5-0: [6080, 506.667]
  st5-1: [6080, 1013.333]
  st5-2: [6080, 2026.667]
  st5-3: [6080, 2533.333]
  st5-4: [6080, 3546.667]
  st5-5: [6080, 4053.333]
  st5-6: [6080, 5066.667]
  st5-7: [6080, 5573.333]
  st6-0: [7600, 506.667]
  st6-1: [7600, 1013.333]
  st6-2: [7600, 2026.667]
  st6-3: [7600, 2533.333]
  st6-4: [7600, 3546.667]
  st6-5: [7600, 4053.333]
  st6-6: [7600, 5066.667]
  st6-7: [7600, 5573.333]
  st7-0: [9120, 506.667]
  st7-1: [9120, 1013.333]
  st7-2: [9120, 2026.667]
  st7-3: [9120, 2533.333]
  st7-4: [9120, 3546.667]
  st7-5: [9120, 4053.333]
  st7-6: [9120, 5066.667]
  st7-7: [9120, 5573.333]
  a1: [2280, 3800]
  a2: [5168, 760]
  a3: [6992, 5320]
  a4: [8360, 3648]
  a5: [912, 2128]
  a6: [5320, 3952]
streets:
- nodes: [av1-0, av1-1, av1-2, av1-3, av1-4, av1-5, av1-6, av1-7, av1-8, av1-9, av1-10, av1-11, av1-12,
    av1-13, av1-14, av1-15, av1-16, av1-17, av1-18]
  military: true
  name: Avenue 1
- nodes: [av2-0, av2-1, av2-2, av2-3, av2-4, av2-5, av2-6, av2-7, av2-8, av2-9, av2-10, av2-11, av2-12,
    av2-13, av2-14, av2-15, av2-16, av2-17, av2-18]
  military: true
  name: Avenue 2
- nodes: [av3-0, av3-1, av3-2, av3-3, av3-4, av3-5, av3-6, av3-7, av3-8, av3-9, av3-10, av3-11, av3-12,
    av3-13, av3-14, av3-15, av3-16, av3-17, av3-18]
  military: true
  name: Avenue 3
- nodes: [av4-0, av4-1, av4-2, av4-3, av4-4, av4-5, av4-6, av4-7, av4-8, av4-9, av4-10, av4-11, av4-12,
    av4-13, av4-14, av4-15, av4-16, av4-17, av4-18]
  military: true
  name: Avenue 4
- nodes: [av5-0, av5-1, av5-2, av5-3, av5-4, av5-5, av5-6, av5-7, av5-8, av5-9, av5-10, av5-11, av5-12,
    av5-13, av5-14, av5-15, av5-16, av5-17, av5-18]
  military: true
  name: Avenue 5
- nodes: [av1-0, st1-0, st1-1, av2-0, st1-2, st1-3, av3-0, st1-4, st1-5, av4-0, st1-6, st1-7, av5-0]
  military: true
  name: Street 1
- nodes: [av1-3, st2-0, st2-1, av2-3, st2-2, st2-3, av3-3, st2-4, st2-5, av4-3, st2-6, st2-7, av5-3]
  name: Street 2
- nodes: [av1-6, st3-0, st3-1, av2-6, st3-2, st3-3, av3-6, st3-4, st3-5, av4-6, st3-6, st3-7, av5-6]
  military: true
  name: Street 3
- nodes: [av1-9, st4-0, st4-1, av2-9, st4-2, st4-3, av3-9, st4-4, st4-5, av4-9, st4-6, st4-7, av5-9]
  name: Street 4
- nodes: [av1-12, st5-0, st5-1, av2-12, st5-2, st5-3, av3-12, st5-4, st5-5, av4-12, st5-6, st5-7, av5-12]
  military: true
  name: Street 5
- nodes: [av1-15, st6-0, st6-1, av2-15, st6-2, st6-3, av3-15, st6-4, st6-5, av4-15, st6-6, st6-7, av5-15]
  name: Street 6
- nodes: [av1-18, st7-0, st7-1, av2-18, st7-2, st7-3, av3-18, st7-4, st7-5, av4-18, st7-6, st7-7, av5-18]
  military: true
  name: Street 7
reference: [av1-0, av1-1, av1-2, av1-3, av1-4, av1-5, av1-6, st3-0, st3-1, av2-6, st3-2, st3-3, av3-6,
  st3-4, st3-5, av4-6, av4-7, av4-8, av4-9, av4-10, av4-11, av4-12, st5-5, st5-4, av3-12, st5-3, st5-2,
  av2-12, av2-13, av2-14, av2-15, av2-16, av2-17, av2-18, st7-2, st7-3, av3-18, st7-4, st7-5, av4-18,
  st7-6, st7-7, av5-18]
deception_routes:
- [av1-0, st1-0, st1-1, av2-0, st1-2, st1-3, av3-0, st1-4, st1-5, av4-0]
- [av5-0, av5-1, av5-2, av5-3, av5-4, av5-5, av5-6, av5-7, av5-8, av5-9]
- [av5-9, av5-10, av5-11, av5-12, av5-13, av5-14, av5-15, av5-16, av5-17, av5-18]
- [av1-12, av1-13, av1-14, av1-15, av1-16, av1-17, av1-18]
- [av3-6, av3-7, av3-8, av3-9, av3-10, av3-11, av3-12]
- [av2-18, st7-1, st7-0, av1-18]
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
- node: a6
  loiter: 120
source: av1-0
target: av5-18
agents:
  count: 2
  speed: 13.5
  endurance: 4800
  vehicle:
    model: point-mass
    turn_rate: 45
    accept: 5
spacing: 60
costs:
  reference: 2
  deception: -0.5
adjacency_radius: 1100
randomized:
  reference_fragment_edges: [4, 6]
  deception_fragment_edges: [4, 6]
  deception_probability: 0.6
  budget:
    seconds: 10
