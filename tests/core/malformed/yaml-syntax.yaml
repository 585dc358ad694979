# expect: YAML syntax error at line
format: feint-scenario/1
nodes: {r0: [0, 0]
name: x
