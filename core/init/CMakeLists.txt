# Module vti_init: not built yet (see ARCHITECTURE.md for its owner and contract).
