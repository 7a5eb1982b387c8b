# courtyard3: three floors 3.3 m apart (0, 1, 2) around a closed courtyard,
# a loop corridor on every floor, offices on its outer side, one stairwell
# and one elevator. A spec for issue 33's measures of the loop detector on a
# building no figure was tuned on: no parameter of munes was chosen, and
# none may be chosen, by looking at runs of this building.
#   munes simulate --scenario tour --building bench/buildings/courtyard3.yaml --seed 1 --out runs/c3
#   munes eval map --buildings bench/buildings/courtyard3.yaml --scenarios tour --seeds 1
name: courtyard3
floors: {count: 3, lowest: 0, height: 3.3, slab_thickness: 0.2}
footprint: [0, 0, 46, 32]
wall_thickness: 0.2
spaces:
  # The loop: four corridors around the courtyard.
  - {name: corridor-south, kind: corridor, rect: [0.2, 7.0, 45.8, 10.0]}
  - {name: corridor-north, kind: corridor, rect: [0.2, 22.0, 45.8, 25.0]}
  - {name: corridor-west, kind: corridor, rect: [0.2, 10.0, 4.0, 22.0]}
  - {name: corridor-east, kind: corridor, rect: [42.0, 10.0, 45.8, 22.0]}
  - {name: A1, kind: room, rect: [4.0, 0.2, 14.0, 7.0], doors: [{side: north, at: 4.0}]}
  - {name: A2, kind: room, rect: [14.0, 0.2, 26.0, 7.0], doors: [{side: north, at: 1.5}, {side: north, at: 9.0}]}
  - {name: A3, kind: room, rect: [26.0, 0.2, 36.0, 7.0], doors: [{side: north, at: 5.0}]}
  - {name: A4, kind: room, rect: [36.0, 0.2, 45.8, 7.0], doors: [{side: north, at: 2.0}]}
  - {name: B1, kind: room, rect: [0.2, 25.0, 10.0, 31.8], doors: [{side: south, at: 6.0}]}
  - {name: B2, kind: room, rect: [10.0, 25.0, 17.5, 31.8], doors: [{side: south, at: 3.0}]}
  - {name: B3, kind: room, rect: [20.8, 25.0, 32.0, 31.8], doors: [{side: south, at: 2.0}, {side: south, at: 8.0}]}
  - {name: B4, kind: room, rect: [32.0, 25.0, 45.8, 31.8], doors: [{side: south, at: 10.0}]}
walls:  # the courtyard, glazed and closed
  - {from: [4.0, 10.0], to: [42.0, 10.0], thickness: 0.2}
  - {from: [4.0, 22.0], to: [42.0, 22.0], thickness: 0.2}
  - {from: [4.0, 10.0], to: [4.0, 22.0], thickness: 0.2}
  - {from: [42.0, 10.0], to: [42.0, 22.0], thickness: 0.2}
clutter:
  - {name: pillar-sw, rect: [4.0, 9.6, 4.4, 10.0], height: 0}
  - {name: pillar-s, rect: [23.0, 9.6, 23.4, 10.0], height: 0}
  - {name: pillar-ne, rect: [41.6, 22.0, 42.0, 22.4], height: 0}
  - {name: bench-s, rect: [30.0, 9.5, 31.5, 9.95], height: 0.45, floors: [0]}
  - {name: bench-e, rect: [45.3, 14.0, 45.75, 15.5], height: 0.45}
  - {name: lockers-w, rect: [0.25, 13.0, 0.7, 17.0], height: 1.8, floors: [1]}
  - {name: printer-n, rect: [26.0, 24.4, 27.2, 25.0], height: 1.1, floors: [2]}
  - {name: table-a1, rect: [6.0, 2.0, 9.0, 3.5], height: 0.75}
  - {name: desks-a2, rect: [16.0, 2.0, 24.0, 3.0], height: 0.75, floors: [0, 1]}
  - {name: shelf-a3, rect: [26.3, 0.4, 35.7, 0.9], height: 2.0}
  - {name: sofa-a4, rect: [40.0, 1.0, 44.0, 2.0], height: 0.8, floors: [2]}
  - {name: table-b1, rect: [3.0, 27.5, 6.0, 29.5], height: 0.75}
  - {name: cabinet-b3, rect: [27.0, 30.8, 31.5, 31.6], height: 1.5}
  - {name: desks-b4, rect: [35.0, 28.0, 43.0, 29.0], height: 0.75, floors: [1, 2]}
stairwells:
  - {name: S1, rect: [0.6, 0.6, 3.4, 6.6], up: -y, rise: 0.17, tread: 0.28, floor_landing: 1.4}
elevators:
  - {name: E0, center: [19.15, 26.05], car: [1.6, 1.4], door: south, speed: 1.0, acceleration: 1.0, door_time: 2.5, initial_floor: 2}
