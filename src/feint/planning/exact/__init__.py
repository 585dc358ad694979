"""The exact methods: the pipeline of thesis Fig 2-18 (§2.4).

Solve Model 2.2 (:mod:`feint.planning.exact.models.routing`, Pyomo + HiGHS: :mod:`.milp`) or its
CP-SAT counterpart (:mod:`feint.planning.exact.models.sat`: :mod:`.cpsat`), rebuild each agent's
walk (:mod:`.walks`), space the walks (Model 2.3) and check and score them
(:func:`feint.planning.finish.finish`).

* :mod:`.prepare` — the set-up both drivers share (deadlines, routing data, warm start, bound);
* :mod:`.incumbent` — the routing warm start (OR-Tools routing) and the farthest-element bound;
* :mod:`.warm_start` — ``warm_start``: the start's plan, a randomized start, and the start
  preferred when the solver ends with none or a worse one;
* :mod:`.milp` — the HiGHS driver, ``sum_bound``'s aggregate phase, ``write_model``;
* :mod:`.cut_loops` — the persistent HiGHS solver and the cut loops of ``subtours="cuts"``;
* :mod:`.separation` — the cutset inequalities that eliminate subtours;
* :mod:`.formulations` — the directed and undirected Model 2.2 behind one interface;
* :mod:`.cpsat` — the CP-SAT driver and its hints;
* :mod:`.drive` — what both drivers do once their solver stops: the proof, the finishing step,
  the start standing in;
* :mod:`.walks` — routing solutions to walks: Euler trails, subtour patching, timing;
* :mod:`.budget` — how ``time_limit`` is shared between routing and spacing.

Every budget reads the one clock (:mod:`feint.core.clock`); ``node_limit`` (HiGHS) and
``work_limit`` (CP-SAT) are budgets that end at the same point on any machine. Importing this
package imports neither Pyomo nor OR-Tools; its modules do.
"""
