# World truth of the simulated demo building (docs/simulator.md, "World files").
# The map says where things were when it was made; this file says where they are now.  Every object node of the
# map stands where the map puts it, except what `remove` and `move` change; `add` puts objects that were never
# mapped.  Coordinates: metres in the osmag frame of the map; z = height of the object's centre above the floor.
map: ../../../maps/demo_building.osm

# start in the 1F corridor, west of the kitchen door, facing east
robot: {x: 8.0, y: 10.0, yaw: 0.0, level: "1"}

map_objects: true

# never mapped (the paper's open-vocabulary case): the retriever has to reason about where they would be
add:
  # on the kitchen counter beside the kettle, seen from the kitchen's first viewpoint
  - {id: measuring_cup, label: measuring cup, x: 16.75, y: 15.0, z: 1.0, size: [0.10, 0.10, 0.12]}
  # on the lounge sofa
  - {id: pillow, label: pillow, x: 23.3, y: 14.9, z: 0.6, size: [0.45, 0.30, 0.15]}
  # a mug on the desk of office 101
  - {id: mug_101, label: mug, x: 19.4, y: 2.8, z: 0.8}

# mapped, but no longer where the map says (the paper's "the object has moved" case)
move:
  # the kettle went from the kitchen counter (16.7, 14.4) to the pantry, out of sight from the kitchen
  - {label: kettle, room: kitchen, x: 11.5, y: 17.4, z: 0.95}

# mapped, but gone: a search for it ends NOT_FOUND after every response node
remove:
  - {label: vacuum cleaner, room: storage room}

# full-height boxes: walls for the laser, the camera and collisions (none by default; e.g. a trolley:
#   - {x: 20.0, y: 10.0, size: [0.6, 0.6]})
obstacles: []
