# A scanned cloud with no walls given (a PLY/PCD map, or a cloud: YAML without obstacles:) stands in
# for its own walls (dron_path.world.occupancy): the voxels holding points are solid, the free voxels
# connected to the start pose are the room, and a line of sight is blocked by a solid voxel.
# A cloud YAML may set any of these under occupancy:.
voxel: 0.1           # [m] the side of a voxel
seal: 1              # [voxels] each solid voxel grows by this much, so that a sparse or noisy scan has no
                     #     holes a line of sight or the room's free space passes through
target_margin: 0.5   # [m] a line of sight stops this short of its target, so that the target's own sealed
                     #     surface (seal + 1 voxels deep, seen up to the sonar's 45 deg incidence) does not hide it
