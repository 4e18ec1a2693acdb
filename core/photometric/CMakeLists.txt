# Module vti_photometric: not built yet (see ARCHITECTURE.md for its owner and contract).
