# Zones of the doorway scenarios (configs/scenarios/doorway.yaml, doorway_flow.yaml): the wall is
# at y = 3 with the door around x = 3, under the ceiling camera, which sees a
# person's centroid over x 1.9..4.1, y 2.2..3.8. A is the exterior side (y < 3), B the interior
# (seed 003 section 2.4.4): a trajectory that starts in A and ends in B is an entrance. The zones
# cover where tracks appear and vanish at the edges of the view, and stay apart at the door.
# Metres, world frame; polygons of at least 3 points.
a: [[1.9, 2.2], [4.1, 2.2], [4.1, 2.8], [1.9, 2.8]]
b: [[1.9, 3.2], [4.1, 3.2], [4.1, 3.8], [1.9, 3.8]]
