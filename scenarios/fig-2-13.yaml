# fig-2-13: thesis §2.3, Fig 2-13 — min Σ_stages max(c_A, c_B) is not min max(Σ c_A, Σ c_B).
# Stages 1, 2 | 3, 4 | 5, 6 between a common launch node s and recovery node t (an addition:
# docs/formats.md §2 starts every agent at the source). The costs are explicit `edge_costs` (not
# coordinates and factors): c13 = c35 = 50, c23 = c45 = 60, every other stage-to-stage edge 1,
# s-1, s-2, 5-t, 6-t cost 0. The thesis's constraint that the two agents never share a node in
# a stage is expressed by making all six nodes areas of interest with zero loiter: two agents
# cover two nodes per stage only by splitting. Recursive (Algorithm 2.2) gives 100 with
# {e13, e35} / {e24, e46}; the min-max of totals is 61, attained by {e14, e45} / {e23, e36}
# (and by {e13, e36} / {e24, e45}, whose totals 51 / 61 are less balanced).
format: feint-scenario/1
name: fig-2-13
description: Three-stage counter-example of thesis Fig 2-13 (explicit edge costs)
nodes:
  s: [0, 50]
  '1': [100, 100]
  '2': [100, 0]
  '3': [200, 100]
  '4': [200, 0]
  '5': [300, 100]
  '6': [300, 0]
  t: [400, 50]
areas_of_interest:
- node: '1'
  loiter: 0
- node: '2'
  loiter: 0
- node: '3'
  loiter: 0
- node: '4'
  loiter: 0
- node: '5'
  loiter: 0
- node: '6'
  loiter: 0
source: s
target: t
agents:
  count: 2
  speed: 10
  endurance: 1000
spacing: 0
costs:
  reference: 1
  deception: 0
adjacency_radius: null
stages:
- [s]
- ['1', '2']
- ['3', '4']
- ['5', '6']
- [t]
randomized:
  reference_fragment_edges: [4, 6]
  deception_fragment_edges: [4, 6]
  deception_probability: 0.6
  budget:
    seconds: 10
edge_costs:
- edge: ['1', s]
  cost: 0
- edge: ['2', s]
  cost: 0
- edge: ['5', t]
  cost: 0
- edge: ['6', t]
  cost: 0
- edge: ['1', '3']
  cost: 50
- edge: ['1', '4']
  cost: 1
- edge: ['2', '3']
  cost: 60
- edge: ['2', '4']
  cost: 1
- edge: ['3', '5']
  cost: 50
- edge: ['3', '6']
  cost: 1
- edge: ['4', '5']
  cost: 60
- edge: ['4', '6']
  cost: 1
