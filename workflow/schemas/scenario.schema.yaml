$schema: "https://json-schema.org/draft/2020-12/schema"
title: one scenario of a modified-ite study
description: >-
  A partial config layered on the base config. Checked without filling
  defaults: a key the scenario does not set keeps the base's value. The keys
  refer to the main schema, so both check the same types and ranges.
type: object
additionalProperties: false
properties:
  simulation: {$ref: "config.schema.yaml#/properties/simulation"}
  reality_gap: {$ref: "config.schema.yaml#/properties/reality_gap"}
  fitness: {$ref: "config.schema.yaml#/properties/fitness"}
  map_elites: {$ref: "config.schema.yaml#/properties/map_elites"}
  adaptation: {$ref: "config.schema.yaml#/properties/adaptation"}
  damages: {$ref: "config.schema.yaml#/properties/damages"}
  seeds: {$ref: "config.schema.yaml#/properties/seeds"}
  map_seed: {$ref: "config.schema.yaml#/properties/map_seed"}
  map_seeds: {$ref: "config.schema.yaml#/properties/map_seeds"}
  maps: {$ref: "config.schema.yaml#/properties/maps"}
  placebo:
    description: >-
      compare the original fitness with itself: the second arm (modified, in every path and
      table) adapts with the original maps of map seeds map_seed .. map_seed + map_seeds - 1,
      which must not overlap the first arm's
    type: object
    additionalProperties: false
    required: [map_seed]
    properties:
      map_seed: {type: integer, minimum: 0}
