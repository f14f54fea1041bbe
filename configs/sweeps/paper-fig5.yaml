# The paper's Fig. 5 grid: obj1..obj7 in the parallel jaw, Barrett and Zymark grippers
# under pushing (M = 5 directions over 90 +- 45 degrees), at 200k samples.
# scripts/bench-sweep.sh runs it (with the four-finger gripper cells of
# paper-fig5-four-finger.yaml) against the same cells through ebcs-synthesize.
name: paper-fig5
parts: ["../../data/parts/obj*.wkt"]
grippers:
  - ../../data/grippers/parallel_jaw_fig5.wkt
  - ../../data/grippers/barrett_fig5.wkt
  - ../../data/grippers/zymark_fig5.wkt
direction_sets:
  - {name: push5, mode: push, directions: 5, angle_limit: 45, center: 90}
samples: [200000]
seeds: [1]
options: {min-energy: 0.5}
