# stack4: four floors 4.1 m apart (1-4) on one spine corridor, each floor
# laid out differently (a lobby, offices, labs off a side corridor, meeting
# rooms around a hall), two stairwells (S2 from floor 2 up) and two
# elevators (E1 serves floors 1-3). A spec for issue 33's measures of the
# loop detector on a building no figure was tuned on: no parameter of munes
# was chosen, and none may be chosen, by looking at runs of this building.
#   munes simulate --scenario tour --building bench/buildings/stack4.yaml --seed 1 --out runs/s4
#   munes eval map --buildings bench/buildings/stack4.yaml --scenarios tour --seeds 1
name: stack4
floors: {count: 4, lowest: 1, height: 4.1, slab_thickness: 0.25}
footprint: [0, 0, 36, 24]
wall_thickness: 0.2
spaces:
  - {name: spine, kind: corridor, rect: [0.2, 10.0, 35.8, 13.5]}
  # Floor 1: an open lobby to the south, a shop and two halls to the north.
  - {name: lobby, kind: corridor, rect: [0.2, 0.2, 22.8, 10.0], floors: [1]}
  - {name: cafe, kind: room, rect: [25.2, 0.2, 32.2, 10.0], doors: [{side: north, at: 3.0}], floors: [1]}
  - {name: store, kind: room, rect: [32.2, 0.2, 35.8, 10.0], doors: [{side: north, at: 1.3}], floors: [1]}
  - {name: hall1, kind: room, rect: [3.8, 13.5, 10.6, 23.8], doors: [{side: south, at: 3.0}], floors: [1]}
  - {name: shop, kind: room, rect: [13.4, 13.5, 22.0, 23.8], doors: [{side: south, at: 4.0}], floors: [1]}
  - {name: hall2, kind: room, rect: [22.0, 13.5, 35.8, 23.8], doors: [{side: south, at: 2.0}, {side: south, at: 10.0}], floors: [1]}
  # Floor 2: offices on both sides of the spine.
  - {name: O1, kind: room, rect: [0.2, 0.2, 8.0, 10.0], doors: [{side: north, at: 4.0}], floors: [2]}
  - {name: O2, kind: room, rect: [8.0, 0.2, 15.0, 10.0], doors: [{side: north, at: 2.0}], floors: [2]}
  - {name: O3, kind: room, rect: [15.0, 0.2, 22.8, 10.0], doors: [{side: north, at: 5.0}], floors: [2]}
  - {name: O4, kind: room, rect: [25.2, 0.2, 32.2, 10.0], doors: [{side: north, at: 1.5}], floors: [2]}
  - {name: O5, kind: room, rect: [3.8, 13.5, 10.6, 23.8], doors: [{side: south, at: 5.0}], floors: [2]}
  - {name: O6, kind: room, rect: [13.4, 13.5, 24.0, 23.8], doors: [{side: south, at: 6.0}], floors: [2]}
  - {name: O7, kind: room, rect: [24.0, 13.5, 35.8, 23.8], doors: [{side: south, at: 4.0}], floors: [2]}
  # Floor 3: a long lab to the south, a side corridor north between rooms.
  - {name: lab1, kind: room, rect: [0.2, 0.2, 22.8, 10.0], doors: [{side: north, at: 5.0}, {side: north, at: 17.0}], floors: [3]}
  - {name: lab2, kind: room, rect: [25.2, 0.2, 32.2, 10.0], doors: [{side: north, at: 4.0}], floors: [3]}
  - {name: side, kind: corridor, rect: [16.0, 13.5, 19.5, 23.8], floors: [3]}
  - {name: lab3, kind: room, rect: [3.8, 13.5, 10.6, 23.8], doors: [{side: south, at: 2.0}], floors: [3]}
  - {name: lab4, kind: room, rect: [13.4, 13.5, 16.0, 23.8], doors: [{side: east, at: 6.0}], floors: [3]}
  - {name: lab5, kind: room, rect: [19.5, 13.5, 35.8, 23.8], doors: [{side: west, at: 7.0}, {side: south, at: 12.0}], floors: [3]}
  # Floor 4: meeting rooms to the south, one to the north, an open hall.
  - {name: M1, kind: room, rect: [0.2, 0.2, 11.0, 10.0], doors: [{side: north, at: 6.0}], floors: [4]}
  - {name: M2, kind: room, rect: [11.0, 0.2, 22.8, 10.0], doors: [{side: north, at: 3.0}, {side: north, at: 9.0}], floors: [4]}
  - {name: M3, kind: room, rect: [25.2, 0.2, 32.2, 10.0], doors: [{side: north, at: 5.0}], floors: [4]}
  - {name: M4, kind: room, rect: [3.8, 13.5, 10.6, 23.8], doors: [{side: south, at: 4.0}], floors: [4]}
  - {name: hall4, kind: corridor, rect: [13.4, 13.5, 35.8, 23.8], floors: [4]}
clutter:
  - {name: pillar1, rect: [8.0, 13.1, 8.4, 13.5], height: 0, floors: [2, 3, 4]}
  - {name: pillar2, rect: [20.0, 9.6, 20.4, 10.0], height: 0}
  - {name: pillar3, rect: [29.0, 13.1, 29.4, 13.5], height: 0, floors: [2, 3]}
  - {name: desk-lobby, rect: [8.0, 4.0, 12.0, 5.0], height: 1.1, floors: [1]}
  - {name: seats-lobby, rect: [15.0, 2.0, 20.0, 3.0], height: 0.5, floors: [1]}
  - {name: counter-cafe, rect: [26.0, 1.0, 31.0, 1.8], height: 1.0, floors: [1]}
  - {name: racks-shop, rect: [15.0, 17.0, 20.0, 18.0], height: 1.6, floors: [1]}
  - {name: desk-o1, rect: [2.0, 3.0, 5.0, 4.0], height: 0.75, floors: [2]}
  - {name: desks-o6, rect: [15.0, 18.0, 22.0, 19.0], height: 0.75, floors: [2]}
  - {name: shelf-o7, rect: [25.0, 23.0, 35.0, 23.6], height: 2.0, floors: [2]}
  - {name: bench-lab1a, rect: [3.0, 3.0, 20.0, 4.0], height: 0.9, floors: [3]}
  - {name: bench-lab1b, rect: [3.0, 6.0, 20.0, 7.0], height: 0.9, floors: [3]}
  - {name: fumehood, rect: [26.0, 0.4, 31.0, 1.2], height: 2.2, floors: [3]}
  - {name: tables-lab5, rect: [23.0, 17.0, 33.0, 19.0], height: 0.9, floors: [3]}
  - {name: table-m2, rect: [13.0, 4.0, 21.0, 6.0], height: 0.75, floors: [4]}
  - {name: sofas-hall4, rect: [24.0, 20.0, 30.0, 21.0], height: 0.8, floors: [4]}
  - {name: planter-hall4, rect: [32.0, 16.0, 33.0, 17.0], height: 1.2, floors: [4]}
stairwells:
  - {name: S1, rect: [0.6, 13.7, 3.4, 19.9], up: +y, rise: 0.17, tread: 0.28, floor_landing: 1.4}
  - {name: S2, rect: [32.6, 3.6, 35.4, 9.8], up: -y, rise: 0.17, tread: 0.28, floor_landing: 1.4, floors: [2, 3, 4]}
elevators:
  - {name: E0, center: [12.0, 14.55], car: [1.6, 1.4], door: south, speed: 1.0, acceleration: 1.0, door_time: 2.5, initial_floor: 4}
  - {name: E1, center: [24.0, 8.95], car: [1.6, 1.4], door: north, speed: 1.5, acceleration: 1.0, door_time: 2.5, floors: [1, 2, 3], initial_floor: 1}
