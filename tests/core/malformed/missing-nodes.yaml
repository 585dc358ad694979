# expect: nodes: required field is missing
format: feint-scenario/1
name: tiny
agents: {count: 1, speed: 1, endurance: 1}
reference: [r0, r1]
