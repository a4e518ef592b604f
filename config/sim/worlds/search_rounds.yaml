# World truth for the whole-stack search rostest (test/rostest/sim_search_rounds.test, docs/executive.md): the
# demo building where the first answer is not enough.  Coordinates: metres in the osmag frame of the map.
map: ../../../maps/demo_building.osm

# start in the 1F corridor, west of the kitchen door, facing east
robot: {x: 8.0, y: 10.0, yaw: 0.0, level: "1"}

map_objects: true

add:
  # never mapped, in the corridor right ahead of the start: seen on the way to the first response node
  - {id: backpack, label: backpack, x: 11.8, y: 10.1, z: 0.3, size: [0.35, 0.25, 0.45]}
  # never mapped, in the far corner of the robotics lab, which no retrieval round of the test (two rounds: 3
  # rooms, then 2) names: the sweep finds it, from one of the views that cover the lab (not from its centre,
  # 4.7 m away)
  - {id: umbrella, label: umbrella, x: 30.8, y: 3.0, z: 0.6, size: [0.12, 0.12, 0.9]}

move:
  # moved from the kitchen counter (16.7, 14.4) to the lounge table: the first answer (kitchen, pantry, ...)
  # misses it; a later round finds it, and the second search goes straight to the moved node
  - {label: kettle, room: kitchen, x: 20.5, y: 14.5, z: 0.8}

remove:
  # mapped, but gone: a small room budget ends that search
  - {label: vacuum cleaner, room: storage room}

obstacles: []
