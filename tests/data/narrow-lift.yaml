# building1 with the tightest stairwell and car a robot is likely to meet:
# switchback flights 1.0 m wide (a stairwell 2.1 m across, 0.1 m between the
# flights) and a lift car of 1.1 x 1.4 m. Used by the stairs-or-elevator tests
# (tests/test_transit_kinds.cpp) and `munes eval kinds` in BENCHMARKS.md.
name: narrow-lift
floors: {count: 2, lowest: 1, height: 3.64, slab_thickness: 0.2}
footprint: [0, 0, 40, 16]
wall_thickness: 0.2
spaces:
  - {name: corridor, kind: corridor, rect: [0.2, 6.0, 39.8, 10.0]}
  - {name: R01, kind: room, rect: [4.2, 0.2, 10.6, 6.0], doors: [{side: north, at: 2.5}]}
  - {name: R02, kind: room, rect: [14.0, 0.2, 24.0, 6.0], doors: [{side: north, at: 1.5}, {side: north, at: 8.0}]}
  - {name: R03, kind: room, rect: [24.0, 0.2, 32.0, 6.0], doors: [{side: north, at: 4.0}]}
  - {name: R04, kind: room, rect: [32.0, 0.2, 39.8, 6.0], doors: [{side: north, at: 1.0}]}
  - {name: R11, kind: room, rect: [0.2, 10.0, 10.0, 15.8], doors: [{side: south, at: 6.0}]}
  - {name: R12, kind: room, rect: [10.0, 10.0, 22.0, 15.8], doors: [{side: south, at: 2.0}, {side: south, at: 9.0}]}
  - {name: R13, kind: room, rect: [22.0, 10.0, 30.0, 15.8], doors: [{side: south, at: 3.0}]}
  - {name: R14, kind: room, rect: [30.0, 10.0, 39.8, 15.8], doors: [{side: south, at: 5.0}]}
clutter:
  - {name: pillar1, rect: [8.0, 9.6, 8.4, 10.0], height: 0}
  - {name: pillar2, rect: [16.0, 9.6, 16.4, 10.0], height: 0}
  - {name: pillar3, rect: [24.0, 9.6, 24.4, 10.0], height: 0}
  - {name: pillar4, rect: [32.0, 9.6, 32.4, 10.0], height: 0}
  - {name: bench, rect: [19.0, 6.0, 20.5, 6.45], height: 0.45}
  - {name: cabinet, rect: [27.0, 9.55, 28.2, 10.0], height: 1.2}
  - {name: table01, rect: [6.0, 2.0, 8.5, 3.5], height: 0.75}
  - {name: desk02a, rect: [15.0, 1.5, 17.0, 2.3], height: 0.75}
  - {name: desk02b, rect: [18.0, 1.5, 20.0, 2.3], height: 0.75}
  - {name: desk02c, rect: [15.0, 3.5, 17.0, 4.3], height: 0.75}
  - {name: desk02d, rect: [18.0, 3.5, 20.0, 4.3], height: 0.75, floors: [1]}
  - {name: shelf03, rect: [24.3, 0.4, 31.7, 0.9], height: 2.0}
  - {name: sofa04, rect: [35.0, 1.0, 38.5, 2.0], height: 0.8}
  - {name: boxes11, rect: [1.0, 13.0, 3.0, 15.0], height: 1.0}
  - {name: shelf12, rect: [10.4, 14.8, 14.0, 15.6], height: 1.8}
  - {name: table12, rect: [15.0, 12.0, 19.0, 13.5], height: 0.75}
  - {name: table13, rect: [24.0, 12.0, 27.0, 13.5], height: 0.75, floors: [2]}
  - {name: cabinet14, rect: [36.0, 14.5, 39.5, 15.6], height: 1.5}
stairwells:
  - {name: S1, rect: [1.0, 0.5, 3.1, 5.8], up: -y, rise: 0.17, tread: 0.28, floor_landing: 1.4, door_width: 0.9}
elevators:
  - {name: E0, center: [12.3, 4.95], car: [1.1, 1.4], door: north, door_width: 0.8, speed: 1.0, acceleration: 1.0, door_time: 2.5, initial_floor: 1}
