# Module vti_estimator: not built yet (see ARCHITECTURE.md for its owner and contract).
