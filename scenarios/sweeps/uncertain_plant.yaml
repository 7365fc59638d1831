# The A4D plant with the paper's uncertainty as a seeded realisation: F01 f01 = 50 F(t) x2 in ẋ3 with |F(t)| ≤ 1,
# F piecewise constant, a new uniform level on [−1, 1] every 0.5 s (docs/scenarios.md, random_time_state).
# A sweep varies plant.f01[1].seed to cover many realisations.
plant:
  f01:
    - {kind: random_time_state, component: 2, state: 2, amplitude: 1.0, period: 0.5, seed: 1}
