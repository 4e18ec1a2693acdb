# Module vti_backend: not built yet (see ARCHITECTURE.md for its owner and contract).
