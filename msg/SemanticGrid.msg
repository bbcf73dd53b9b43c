# The fused semantic map as a class distribution per room (semantic_places/SemanticFusion, topic `semantic_grid`,
# latched): the room of every cell and, per room, the full-frame pignistic probability BetP of each fusion class
# (Dempster-Shafer, FrameMass::fromBinary() of the room's per-class states). The SemanticLocalization nodelet with
# ~semantic_source fusion turns it into its semantic grid (core/fused_semantic_grid.h).
std_msgs/Header header   # frame_id: the map frame; stamp: when the fused state was taken
float64 resolution       # m per cell
uint32 width             # cells
uint32 height            # cells
float64 origin_x         # m, map-frame position of the lower-left corner of cell (0, 0); the origin is not rotated
float64 origin_y         # m
string[] classes         # the fusion's classes, the column order of probabilities
uint32 segmentation_id   # changes whenever room_ids change (a new segmentation)
uint16[] room_ids        # width * height, row 0 at the bottom (nav_msgs/OccupancyGrid order); 0 = no room, else r
                         # = row r - 1 of probabilities and entry r - 1 of observed
float32[] probabilities  # rooms * classes, row-major: BetP per class of each room (each row sums to 1)
uint8[] observed         # per room: 1 when the room has evidence; 0 = never observed (its row says nothing)
