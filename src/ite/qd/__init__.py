"""Quality diversity: MAP-Elites and the behaviour-performance map it fills.

Modules: ``map_elites`` (the algorithm, on pyribs), ``maps`` (cells, the map
file and its compatibility checks), ``identity`` (what a map depends on and
the name that says so), ``checkpoint`` (resumable builds), ``map_build``
(the build loop and its log), ``shipped`` (maps kept in the repository),
``pareto`` (one archive of fronts per map seed that serves every fitness)
and ``extraction`` (the map of one fitness taken out of it).
"""
