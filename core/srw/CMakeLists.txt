# Module vti_srw: not built yet (see ARCHITECTURE.md for its owner and contract).
