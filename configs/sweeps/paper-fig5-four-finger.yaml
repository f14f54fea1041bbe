# The three parts of the paper's Fig. 5 shown in the four-finger disc gripper, under gravity.
name: paper-fig5-four-finger
parts: [../../data/parts/obj1.wkt, ../../data/parts/obj2.wkt, ../../data/parts/obj3.wkt]
grippers:
  - ../../data/grippers/four_finger_disc_fig5_row1.wkt
direction_sets:
  - {name: down, mode: gravity, direction: 90}
samples: [200000]
seeds: [1]
options: {min-energy: 0.5}
