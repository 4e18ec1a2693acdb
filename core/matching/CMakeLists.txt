# Module vti_matching: not built yet (see ARCHITECTURE.md for its owner and contract).
