# The anchoring marker on the robot for `handover-studio anchor detect|check`
# (mr_bridge/include/hs/mr/anchor.hpp lists every key). Print marker `id` of `dictionary` with a
# white quiet zone, measure the side of its black square, fix it to `link` and enter its pose there:
# the marker frame has its origin at the centre of the black square, x to the right and y up as
# printed, z out of its face. The pose below is an example: a 10 cm marker on Floka's chest, facing
# forward (+x of torso_upper).
dictionary: DICT_4X4_50
id: 0
size: 0.1
link: torso_upper
position: [0.2, 0, 0.1]
rpy: [1.5707963267948966, 0, 1.5707963267948966]
