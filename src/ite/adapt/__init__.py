"""Adaptation after damage: M-BOA, Bayesian optimisation with the map as prior.

Modules: ``gp`` (the Matern 5/2 kernel, the map as the prior mean, the
posterior), ``mboa`` (UCB acquisition, the stopping criteria and the loop
that composes them), ``experiments`` (the damaged robot and one experiment),
``result`` (the experiment's result document).
"""
