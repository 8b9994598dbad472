"""The robot and one evaluation: the hexapod (MJCF, damage, reality gap), the
open-loop controller of eq 9, batched MuJoCo rollouts, the descriptor of
eq 10 and the fitness functions of eq 7-8.

Modules: ``robot``, ``controller``, ``evaluation``, ``simulation`` (the C
backend and the one entry point, :func:`ite.sim.simulation.make_evaluator`),
``warp_backend``, ``behaviour``, ``fitness``; the MJCF in ``assets/``.
"""
