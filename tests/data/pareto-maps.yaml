# Layered on config/smoke.yaml: two map seeds whose maps are extracted from
# one Pareto map per seed (tests/system/test_pareto_workflow.py), on 2 s
# walks and 600 evaluations, since only the plumbing is under test.
map_seeds: 2
maps: {source: pareto}
simulation: {duration: 2.0}
map_elites: {evaluations: 600, random_init: 100}
