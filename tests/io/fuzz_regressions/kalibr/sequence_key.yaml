? [cam0, cam1]
: 1
cam0:
  camera_model: pinhole
