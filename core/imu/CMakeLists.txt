# Module vti_imu: not built yet (see ARCHITECTURE.md for its owner and contract).
