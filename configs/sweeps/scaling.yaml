# The scaling study behind the paper's Fig. 7: per-stage time and peak memory against the
# sample count s, and the escape energy against s (and as a ratio to the largest s), for
# obj1..obj7 in the parallel jaw, under gravity, 3 seeds, on 1 and 2 threads.
#   build/release/bin/ebcs-sweep configs/sweeps/scaling.yaml --out results/scaling --jobs 2
#   /usr/bin/python3 scripts/sweep-scaling-table.py results/scaling      # the table
#   /usr/bin/python3 scripts/plot-scaling.py results/scaling             # the figure
# Timings are only comparable when jobs do not compete for cores: run it with --jobs equal
# to the largest thread count (or on Slurm, where each job has its own cores).
name: scaling
parts: ["../../data/parts/obj*.wkt"]
grippers: [../../data/grippers/parallel_jaw_fig5.wkt]
direction_sets:
  - {name: down, mode: gravity, direction: 90}
samples: [12500, 25000, 50000, 100000, 200000, 400000]
threads: [1, 2]
seeds: [1, 2, 3]
keep_intermediates: false
job_size: stage      # per-stage times (a small run's one job would time only the whole run)
