# The sweep config (configs/sweeps/*.yaml): its structure (keys, types, ranges, choices), the
# one owner of it. Checked by Snakemake's `validate` and by ebcs_sweep/schema.py (messages that
# name the key) before ebcs_sweep/plan.py reads what it means. Keys as documented in README.md
# ("Sweeps"); add keys, never rename them. What a schema cannot say (files exist, names are
# unique, a direction set's keys fit its mode, options ebcs-synthesize knows) is plan.py's.
$schema: "http://json-schema.org/draft-07/schema#"
type: object
additionalProperties: false
required: [name, samples]
oneOf:
  - required: [parts, grippers, direction_sets]
  - required: [grids]
properties:
  name:
    type: string
    pattern: "^[A-Za-z0-9][A-Za-z0-9._-]*$"
  parts: {$ref: "#/definitions/parts"}
  grippers: {$ref: "#/definitions/grippers"}
  direction_sets: {$ref: "#/definitions/direction_sets"}
  # Several grids in one sweep: the cells are the union of each grid's parts x grippers x
  # direction sets (with the top-level samples, seeds, threads and options), in place of
  # the top-level parts, grippers and direction_sets.
  grids:
    type: array
    minItems: 1
    items:
      type: object
      additionalProperties: false
      required: [parts, grippers, direction_sets]
      properties:
        parts: {$ref: "#/definitions/parts"}
        grippers: {$ref: "#/definitions/grippers"}
        direction_sets: {$ref: "#/definitions/direction_sets"}
  samples:
    oneOf:
      - {type: integer, minimum: 1}
      - {type: array, minItems: 1, uniqueItems: true, items: {type: integer, minimum: 1}}
  seeds:
    oneOf:
      - {type: integer, minimum: 0}
      - {type: array, minItems: 1, uniqueItems: true, items: {type: integer, minimum: 0}}
  threads:
    oneOf:
      - {type: integer, minimum: 1}
      - {type: array, minItems: 1, uniqueItems: true, items: {type: integer, minimum: 1}}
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
  job_size: {enum: [auto, stage, run]}
  time_limit_min: {type: integer, minimum: 1}
  mem_mb_per_sample: {type: number, exclusiveMinimum: 0}
  ebcs_bin: {type: string}
  config_dir: {type: string}
  cluster: {type: [boolean, string, integer]}   # set by ebcs-sweep --profile (job sizing)
definitions:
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
