# A small demo sweep: 2 parts x 3 grippers (one file, three generated jaw openings, one
# ring of disc fingers) x 3 direction sets x 2 sample counts x 2 seeds.
#   build/release/bin/ebcs-sweep configs/sweeps/demo.yaml --out results/demo
name: demo
parts: [../../data/parts/obj1.wkt, ../../data/parts/obj2.wkt]   # files or globs
grippers:
  - ../../data/grippers/barrett_fig5.wkt
  - {generator: parallel-jaw, jaw_width: 3.8, jaw_height: 6.1, opening: [14, 16, 18]}
  - {generator: discs, radius: 0.5, ring: 4, ring_radius: 2.0}
direction_sets:                      # each a named set; a cell = part x gripper x set x samples x seed
  - {name: down, mode: gravity, direction: 90}
  - {name: push5, mode: push, directions: 5, angle_limit: 45, center: 90}
  - {name: three, mode: push, angles: [60, 90, 120]}
samples: [50000, 200000]
seeds: [1, 2]
options: {min-energy: 0.5}           # any ebcs-synthesize option, by its long name
keep_intermediates: false
render: true                         # best.svg and report.html per cell, report.html of the sweep
# Grids that are not one product: put `grids:` in place of parts, grippers and
# direction_sets; the cells are the union of each grid's product (see paper-fig5.yaml):
#   grids:
#     - {parts: [...], grippers: [...], direction_sets: [...]}
#     - {parts: [...], grippers: [...], direction_sets: [...]}
