# The "planar configuration" of section 2: the 6-dof arm is locked so that it behaves as a planar
# manipulator, joints 1 and 5 being the only controlled ones (docs/conventions.md).
#
# With joints 2 and 3 at zero the upper arm and the forearm are horizontal, along x1; with the wrist
# roll (joint 4) at -pi/2 the joint-5 axis (y4) turns to the downward vertical, and with joint 6 at
# zero the camera's y_c axis points up. servoqp checks these facts when it loads the model and
# refuses a configuration that breaks them.

# URDF file, relative to this file.
urdf: servoqp_mobile_manipulator.urdf

# Locked joints and their values, rad.
locked_joints:
  arm_joint_2: 0.0
  arm_joint_3: 0.0
  arm_joint_4: -1.5707963267948966   # -pi/2
  arm_joint_6: 0.0

# The two controlled joints of the paper, and the elbow that splits d1 and d2 (figure 2).
joints:
  q1: arm_joint_1
  q5: arm_joint_5
  elbow: arm_joint_3

# The base's outline in the base frame F_M (x forward, y left), m, for collision checks:
# the chassis (x from -0.20 to 0.40 m), the laser on its front (to 0.42 m), the wheels (y = +-0.285 m).
footprint:
  - [-0.20, -0.29]
  - [0.42, -0.29]
  - [0.42, 0.29]
  - [-0.20, 0.29]

# Frames the sensors and the tasks use.
frames:
  base: base_link
  camera: camera_optical_frame
  laser: laser_frame
