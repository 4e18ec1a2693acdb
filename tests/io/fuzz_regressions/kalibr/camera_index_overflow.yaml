cam99999999999:
  camera_model: pinhole
