# Module vti_frontend: not built yet (see ARCHITECTURE.md for its owner and contract).
