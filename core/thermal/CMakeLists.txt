# Module vti_thermal: not built yet (see ARCHITECTURE.md for its owner and contract).
