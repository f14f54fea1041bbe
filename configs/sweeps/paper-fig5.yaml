# The paper's Fig. 5 grid, at 200k samples, as two grids of one sweep:
# obj1..obj7 in the parallel jaw, Barrett and Zymark grippers under pushing (M = 5
# directions over 90 +- 45 degrees), and obj1..obj3 in the four-finger disc gripper under
# gravity. scripts/bench-sweep.sh runs this grid against the same cells through
# ebcs-synthesize.
name: paper-fig5
grids:
  - parts: ["../../data/parts/obj*.wkt"]
    grippers:
      - ../../data/grippers/parallel_jaw_fig5.wkt
      - ../../data/grippers/barrett_fig5.wkt
      - ../../data/grippers/zymark_fig5.wkt
    direction_sets:
      - {name: push5, mode: push, directions: 5, angle_limit: 45, center: 90}
  - parts: [../../data/parts/obj1.wkt, ../../data/parts/obj2.wkt, ../../data/parts/obj3.wkt]
    grippers:
      - ../../data/grippers/four_finger_disc_fig5_row1.wkt
    direction_sets:
      - {name: down, mode: gravity, direction: 90}
samples: [200000]
seeds: [1]
options: {min-energy: 0.5}
