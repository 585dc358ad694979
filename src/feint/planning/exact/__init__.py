"""The exact methods: the pipeline of thesis Fig 2-18 (§2.4).

Solve Model 2.2 (:mod:`feint.planning.exact.models.routing`, Pyomo + HiGHS: :mod:`.milp`) or its
CP-SAT counterpart (:mod:`feint.planning.exact.models.sat`: :mod:`.cpsat`), rebuild each agent's
walk (:mod:`.walks`), space the walks (Model 2.3) and check and score them
(:func:`feint.planning.finish.finish`).

* :mod:`.walks` — routing solutions to walks: Euler trails, subtour patching, timing;
* :mod:`.separation` — the cutset inequalities that eliminate subtours;
* :mod:`.milp` — the HiGHS cut loops, ``--sum-bound``'s aggregate phase, ``--write-model``;
* :mod:`.cpsat` — the CP-SAT driver and its hints;
* :mod:`.warm_start` — ``--warm-start``: a randomized plan as MIP start or hints;
* :mod:`.budget` — how ``--time-limit`` is shared between routing and spacing;
* :mod:`.prepare` — the set-up both drivers share (deadlines, warm start, routing data).

Importing this package imports neither Pyomo nor OR-Tools; its modules do.
"""
