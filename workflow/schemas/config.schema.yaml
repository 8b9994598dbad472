$schema: "https://json-schema.org/draft/2020-12/schema"
title: modified-ite workflow configuration
description: >-
  Checked before any job runs: unknown keys and wrong types are rejected with
  the key named. Defaults equal those of the package's settings module
  (tests/test_config.py keeps the two in step).
type: object
additionalProperties: false

definitions:
  damage:
    type: string
    pattern: "^(none|(leg|short)-[1-6]|(blocked|unpowered)-[1-6]-(hip|knee|ankle)(=[-+]?[0-9]+([.][0-9]+)?)?)(,(none|(leg|short)-[1-6]|(blocked|unpowered)-[1-6]-(hip|knee|ankle)(=[-+]?[0-9]+([.][0-9]+)?)?))*$"

properties:
  variants:
    description: fitness variants compared, each gets its own map
    type: array
    items: {type: string, enum: [original, modified]}
    minItems: 1
    uniqueItems: true
    default: [original, modified]
  damages:
    description: damages the adaptation runs on
    type: array
    items: {$ref: "#/definitions/damage"}
    minItems: 1
    uniqueItems: true
    default: [leg-1, leg-2, leg-3, leg-4, leg-5, leg-6]
  seeds:
    description: number N of seeded experiments per damage (seeds 0..N-1)
    type: integer
    minimum: 1
    default: 10
  baselines:
    description: baseline methods run beside M-BOA
    type: array
    items: {type: string, enum: [none, map-best, random-map]}
    uniqueItems: true
    default: [none, map-best, random-map]
  map_seed:
    description: seed of MAP-Elites (the same for every variant); the first replicate's
    type: integer
    minimum: 0
    default: 0
  map_seeds:
    description: number R of independent maps per variant, with map seeds map_seed .. map_seed + R - 1
    type: integer
    minimum: 1
    default: 1
  maps:
    description: >-
      where the maps come from: dedicated (MAP-Elites builds one map per fitness and map
      seed) or pareto (one Pareto map per map seed, src/ite/qd/pareto.py, from which the
      map of each fitness is extracted)
    type: object
    additionalProperties: false
    default: {}
    properties:
      source: {type: string, enum: [dedicated, pareto], default: dedicated}
  scenarios:
    description: >-
      name -> partial config layered on this one; when set, the study is the scenarios,
      each checked on its own against workflow/schemas/scenario.schema.yaml (without
      defaults, which would override the layered values)
    type: object
    default: {}
    propertyNames: {pattern: "^[a-z0-9][a-z0-9.-]*$"}
    additionalProperties: {type: [object, "null"]}

  scenarios_only:
    description: >-
      run these scenarios alone (a list, or names separated by commas, as
      --config scenarios_only=unit-cm,unit-24 gives them); empty runs them all
    type: [string, array, "null"]
    items: {type: string}
    default: null

  simulation:
    type: object
    additionalProperties: false
    default: {}
    properties:
      timestep: {type: number, exclusiveMinimum: 0, maximum: 0.01, default: 0.01}
      duration: {type: number, exclusiveMinimum: 0, default: 5.0}
      layout: {type: string, enum: ["36", "54"], default: "36"}
      backend: {type: string, enum: [mujoco, warp], default: mujoco}

  reality_gap:
    type: object
    additionalProperties: false
    default: {}
    properties:
      friction: {type: number, minimum: 0, exclusiveMaximum: 1, default: 0.2}
      mass: {type: number, minimum: 0, exclusiveMaximum: 1, default: 0.1}
      gain: {type: number, minimum: 0, exclusiveMaximum: 1, default: 0.1}
      heading_deg: {type: number, minimum: 0, default: 5.0}

  fitness:
    type: object
    additionalProperties: false
    default: {}
    properties:
      w_distance: {type: number, minimum: 0, default: 0.6}
      w_variance: {type: number, minimum: 0, default: 0.4}
      # A name (m, dm, cm, mm) or a number of units per metre > 0; the
      # package's settings check the value and name what is accepted.
      length_unit: {type: [string, number], default: m}
      # The modified arm's own fitness in place of eq 7 (docs/extending.md):
      # "module:attribute" on sys.path or "path/to/file.py:attribute"
      # relative to the working directory. No defaults: absent, eq 7 is used
      # and every eq 7 map keeps its identity. params (a mapping of keyword
      # arguments) and version (a string, required with function) are
      # checked by the package, whose messages name the function.
      function: {type: string, minLength: 1}
      params: {}
      version: {}

  map_elites:
    type: object
    additionalProperties: false
    default: {}
    properties:
      evaluations: {type: integer, minimum: 1, default: 300000}
      random_init: {type: integer, minimum: 0, default: 1000}
      batch_size: {type: integer, minimum: 1, default: 256}
      checkpoint_every: {type: integer, minimum: 1, default: 10000}
      null_performance: {type: string, enum: [empty, zero], default: empty}
      qd_offset: {type: number, default: -1.0}

  adaptation:
    type: object
    additionalProperties: false
    default: {}
    properties:
      max_trials: {type: integer, minimum: 1, default: 30}
      stop_ratio: {type: number, exclusiveMinimum: 0, default: 0.9}
      length_scale: {type: number, exclusiveMinimum: 0, default: 0.1}
      kappa: {type: number, minimum: 0, default: 0.05}
      noise: {type: number, exclusiveMinimum: 0, default: 0.01}
      fall_performance: {type: number, default: 0.0}
      gp_units: {type: string, enum: [metres, fitness], default: metres}

  statistics:
    type: object
    additionalProperties: false
    default: {}
    properties:
      alpha: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.05}
      bootstrap: {type: integer, minimum: 100, default: 10000}
      seed: {type: integer, minimum: 0, default: 0}
      map_interval:
        description: >-
          the primary map-level 95 % interval of the ratio original / modified, from the
          per-map log means: t-welch (two samples with their own variances, Welch-Satterthwaite
          degrees of freedom; the variants of a map seed share only MAP-Elites' first random
          gaits), t-paired (a one-sample t on the differences by map seed, R-1) or t-unpaired
          (a pooled two-sample t, 2R-2); each needs map_seeds >= 2 where the study is the
          scenarios. claims.csv reports the paired and the Welch interval whichever is primary
        type: string
        enum: [t-welch, t-paired, t-unpaired]
        default: t-welch

  shipped_maps:
    description: >-
      maps kept in the repository, compressed, with a manifest; restored instead of built
      where a map's whole identity matches, refused if damaged
    type: object
    additionalProperties: false
    default: {}
    properties:
      restore: {type: boolean, default: false}
      build:
        description: >-
          build the maps no shipped map restores; false stops the run before any job when a
          map seed asks for a map that is neither shipped nor built already
        type: boolean
        default: true
      folder:
        description: the shipped-map folder, relative to the workflow's own folder (the repository)
        type: string
        minLength: 1
        default: maps

  figures:
    type: object
    additionalProperties: false
    default: {}
    properties:
      paths:
        description: the two damages Figures 3 and 4 show (each must be in damages)
        type: array
        items: {$ref: "#/definitions/damage"}
        minItems: 2
        maxItems: 2
        uniqueItems: true
        default: [leg-1, leg-3]
      render:
        description: >-
          render the robot offscreen: Figure 1's MuJoCo panel and the videos; the workflow
          stops at the start if no offscreen backend works
        type: boolean
        default: true
      video_seed:
        description: the seed whose answers the videos of the figures.paths damages show (below seeds)
        type: integer
        minimum: 0
        default: 0
