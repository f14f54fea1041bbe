# The sweep config (configs/sweeps/*.yaml), checked by Snakemake's `validate` and by
# ebcs-sweep before any job runs. Keys as documented in README.md ("Sweeps"); add keys,
# never rename them. Semantic checks that a schema cannot say (files exist, unique names,
# a non-empty grid, options that ebcs-synthesize knows) live in ebcs_sweep/plan.py.
$schema: "http://json-schema.org/draft-07/schema#"
type: object
additionalProperties: false
required: [name, parts, grippers, direction_sets, samples]
properties:
  name:
    type: string
    pattern: "^[A-Za-z0-9][A-Za-z0-9._-]*$"
  parts:
    type: array
    minItems: 1
    items: {type: string, minLength: 1}
  grippers:
    type: array
    minItems: 1
    items:
      oneOf:
        - {type: string, minLength: 1}
        - type: object
          required: [generator]
          properties:
            generator: {enum: [parallel-jaw, discs]}
            name: {type: string, pattern: "^[A-Za-z0-9][A-Za-z0-9._-]*$"}
  direction_sets:
    type: array
    minItems: 1
    items:
      type: object
      additionalProperties: false
      required: [name, mode]
      properties:
        name: {type: string, pattern: "^[A-Za-z0-9][A-Za-z0-9._-]*$"}
        mode: {enum: [gravity, push]}
        direction: {type: number}
        directions: {type: integer, minimum: 1}
        angle_limit: {type: number, minimum: 0, exclusiveMaximum: 180}
        center: {type: number}
        angles:
          type: array
          minItems: 1
          items: {type: number}
  samples:
    oneOf:
      - {type: integer, minimum: 1}
      - {type: array, minItems: 1, items: {type: integer, minimum: 1}}
  seeds:
    oneOf:
      - {type: integer, minimum: 0}
      - {type: array, minItems: 1, items: {type: integer, minimum: 0}}
  threads:
    oneOf:
      - {type: integer, minimum: 1}
      - {type: array, minItems: 1, items: {type: integer, minimum: 1}}
  options:
    type: object
    additionalProperties:
      type: [number, string, boolean, array]
  keep_intermediates: {type: boolean}
  render: {type: boolean}
  verify:
    oneOf:
      - {type: boolean}
      - type: object
        additionalProperties: false
        properties:
          planner: {enum: [lattice, rrtstar, prmstar, rrtconnect, rrt]}
          time_limit: {type: number, exclusiveMinimum: 0}
          cages: {type: integer, minimum: 0}
  cells_per_job: {type: integer, minimum: 1}
  mem_mb_per_sample: {type: number, exclusiveMinimum: 0}
  ebcs_bin: {type: string}
  config_dir: {type: string}
