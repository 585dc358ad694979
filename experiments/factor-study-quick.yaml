# A 16-execution cut of the factor study (experiments/factor-study.yaml) for tests and CI.
format: feint-sweep/1
name: factor-study-quick
scenario: urban-sample
factors:
  deception_probability: [0.2, 0.6]
  endurance: [3000, 4800]
  spacing: [60]
  loiter: [120]
  budget_seconds: [0.05, 0.1]
repetitions: 2
seed: 2005
rate: 66581
budget: iterations
batch: 2
