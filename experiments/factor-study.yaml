# Thesis §4.1, Table 4.1: the full factorial study of Algorithm 3.1 on urban-sample.
# 6 x 9 x 5 x 5 x 5 grid points x 10 repetitions = 67,500 executions. (The thesis prints
# 249,750 executions and "just over 69 hours": 249,750 is the total T_c in seconds,
# 10 x 1,350 x (0.5 + 1 + 2 + 5 + 10) = 249,750 s = 69.4 h, over 67,500 executions.)
# T_c runs as T_c x rate iterations at the thesis's rate (665,811 candidates in 10 s).
format: feint-sweep/1
name: factor-study
scenario: urban-sample
factors:
  deception_probability: [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]
  endurance: [2000, 2500, 3000, 3500, 4000, 4500, 5000, 5500, 6000]
  spacing: [60, 120, 180, 240, 300]
  loiter: [60, 120, 180, 240, 300]
  budget_seconds: [0.5, 1, 2, 5, 10]
repetitions: 10
seed: 2005
rate: 66581
budget: iterations
batch: 10
